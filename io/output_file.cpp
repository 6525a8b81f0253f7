#include "io/output_file.h"

#include <array>
#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <string>
#include <system_error>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace inkgrid {

namespace {

std::string reason_of(int error) {
    return std::strerror(error);
}

// The temporary files not yet committed, for remove_pending_temporaries(), which may run in a
// signal handler: fixed slots that need no allocation and no lock. A slot's state goes from free
// to filling (its name being copied in) to ready; the handler removes only the ready ones.
constexpr int kFree = 0, kFilling = 1, kReady = 2;
struct PendingSlot {
    std::atomic<int> state{kFree};
    char name[PATH_MAX]{};
};
static_assert(std::atomic<int>::is_always_lock_free);
std::array<PendingSlot, 16> g_pending;

/// Records `temporary` as pending; a batch with more files than slots leaves the rest unrecorded,
/// which only means a kill could leave them behind.
void note_pending(const std::filesystem::path& temporary) {
    const std::string& name = temporary.native();
    if (name.size() >= PATH_MAX) return;
    for (PendingSlot& slot : g_pending) {
        int expected = kFree;
        if (!slot.state.compare_exchange_strong(expected, kFilling)) continue;
        std::memcpy(slot.name, name.c_str(), name.size() + 1);
        slot.state.store(kReady);
        return;
    }
}

void forget_pending(const std::filesystem::path& temporary) {
    for (PendingSlot& slot : g_pending)
        if (slot.state.load() == kReady && temporary.native() == slot.name) {
            slot.state.store(kFree);
            return;
        }
}

/// Removes `temporary` and forgets it.
void remove_temporary(const std::filesystem::path& temporary) noexcept {
    ::unlink(temporary.c_str());
    forget_pending(temporary);
}

/// ".NAME.SUFFIXPID" beside `path`.
std::filesystem::path hidden_beside(const std::filesystem::path& path, const char* suffix) {
    // Built with append: GCC 12 warns falsely (-Wrestrict) on "." + std::string.
    std::string name(".");
    name.append(path.filename().string()).append(suffix).append(std::to_string(::getpid()));
    return path.parent_path() / name;
}

/// Writes all of `bytes` to `fd`, through short writes and interruptions; 0 or errno.
int write_all_bytes(int fd, std::span<const unsigned char> bytes) {
    for (std::size_t done = 0; done < bytes.size();) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n > 0)
            done += std::size_t(n);
        else if (n < 0 && errno != EINTR)
            return errno;
        else if (n == 0)
            return EIO;
    }
    return 0;
}

/// Writes all of `bytes` to a new file `temporary`; on failure removes it and returns errno.
int write_whole_file(const std::filesystem::path& temporary, std::span<const unsigned char> bytes) {
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0) return errno;
    int error = write_all_bytes(fd, bytes);
    // Some file systems (network ones, quotas) report a failed write only when it is closed.
    if (::close(fd) != 0 && !error) error = errno;
    if (error) ::unlink(temporary.c_str());
    return error;
}

} // namespace

std::filesystem::path link_target(const std::filesystem::path& path) {
    std::filesystem::path target = path;
    // As many links as the kernel follows in one path (MAXSYMLINKS).
    for (int links = 0; links <= 40; ++links) {
        struct stat there {};
        if (::lstat(target.c_str(), &there) != 0 || !S_ISLNK(there.st_mode)) return target;
        // The kernel's rule for links in a shared folder (fs.protected_symlinks), which reading
        // the link by hand would bypass: in a world-writable folder with the sticky bit (/tmp),
        // another user's link is followed only if the folder is theirs.
        const std::filesystem::path folder =
            target.parent_path().empty() ? "." : target.parent_path();
        struct stat folder_stat {};
        if (::stat(folder.c_str(), &folder_stat) == 0 && (folder_stat.st_mode & S_ISVTX) &&
            (folder_stat.st_mode & S_IWOTH) && there.st_uid != ::geteuid() &&
            there.st_uid != folder_stat.st_uid)
            throw InputError(path.string(), "",
                             "cannot write: " + target.string() +
                                 " is another user's symbolic link in a shared folder, which is "
                                 "not followed");
        std::error_code ec;
        const std::filesystem::path next = std::filesystem::read_symlink(target, ec);
        if (ec) throw InputError(path.string(), "", "cannot write: " + ec.message());
        target = next.is_absolute() ? next : target.parent_path() / next;
    }
    throw InputError(path.string(), "", "cannot write: " + reason_of(ELOOP));
}

void check_writable_file(const std::filesystem::path& given) {
    std::error_code ec;
    if (given.empty()) throw InputError("(empty file name)", "", "cannot write: no file name");
    const std::filesystem::path path = link_target(given);
    if (std::filesystem::is_directory(path, ec))
        throw InputError(given.string(), "", "cannot write: it is a folder, not a file name");
    const std::filesystem::path folder = path.parent_path().empty() ? "." : path.parent_path();
    struct stat folder_stat {};
    if (::stat(folder.c_str(), &folder_stat) != 0)
        throw InputError(given.string(), "",
                         errno == ENOTDIR
                             ? "cannot write: a part of " + folder.string() + " is not a folder"
                             : "cannot write: folder " + folder.string() + " does not exist");
    if (!S_ISDIR(folder_stat.st_mode))
        throw InputError(given.string(), "",
                         "cannot write: " + folder.string() + " is a file, not a folder");
    if (::access(folder.c_str(), W_OK) != 0)
        throw InputError(given.string(), "",
                         "cannot write: folder " + folder.string() + " is not writable");
    // In a folder with the sticky bit (/tmp, say) only a file's owner may replace it.
    struct stat file_stat {};
    const uid_t me = ::geteuid();
    if ((folder_stat.st_mode & S_ISVTX) && me != 0 && folder_stat.st_uid != me &&
        ::lstat(path.c_str(), &file_stat) == 0 && file_stat.st_uid != me)
        throw InputError(given.string(), "",
                         "cannot write: the file belongs to another user, and folder " +
                             folder.string() + " lets only a file's owner replace it");
}

std::filesystem::path temporary_beside(const std::filesystem::path& path) {
    return hidden_beside(path, ".tmp");
}

FileBatch::~FileBatch() {
    discard();
}

void FileBatch::discard() noexcept {
    for (const Entry& entry : entries_) remove_temporary(entry.temporary);
    entries_.clear();
}

void FileBatch::add(const std::filesystem::path& path, std::span<const unsigned char> bytes) {
    add(path, [bytes](const std::filesystem::path& temporary) {
        const int error = write_whole_file(temporary, bytes);
        return error ? reason_of(error) : std::string();
    });
}

void FileBatch::add(
    const std::filesystem::path& path,
    const std::function<std::string(const std::filesystem::path& temporary)>& write) {
    const std::filesystem::path target = link_target(path);
    const std::filesystem::path temporary = temporary_beside(target);
    note_pending(temporary);
    const std::string error = write(temporary);
    if (!error.empty()) {
        remove_temporary(temporary);
        discard();
        throw WriteError(path, error);
    }
    // Where the file system cannot swap, the file replaced is kept under this name meanwhile.
    entries_.push_back({path, target, temporary, hidden_beside(target, ".old")});
}

void FileBatch::commit() {
    // Each file is swapped with what was at its path (RENAME_EXCHANGE), so that until all are in
    // place the files they replace are still there, under the temporary names, to be put back.
    // A file system that cannot swap (NFS, FAT, many FUSE ones) gets a hard link to the file a
    // move replaces instead, under a second hidden name, made before the move.
    enum class Done { swapped, created, kept, replaced };
    std::vector<Done> done;
    const auto undo = [&] {
        for (std::size_t i = done.size(); i-- > 0;) {
            const Entry& e = entries_[i];
            if (done[i] == Done::swapped)
                ::renameat2(AT_FDCWD, e.temporary.c_str(), AT_FDCWD, e.target.c_str(),
                            RENAME_EXCHANGE);
            else if (done[i] == Done::created)
                ::unlink(e.target.c_str());
            else if (done[i] == Done::kept && ::rename(e.kept.c_str(), e.target.c_str()) == 0)
                forget_pending(e.kept);
            // Done::replaced: no hard link could be made, and the old file is gone.
        }
    };
    for (const Entry& e : entries_) {
        struct stat there {};
        const bool exists = ::lstat(e.target.c_str(), &there) == 0;
        int error = 0;
        if (exists && S_ISDIR(there.st_mode)) {
            error = EISDIR;
        } else if (exists && swap_ == Swap::where_possible &&
                   ::renameat2(AT_FDCWD, e.temporary.c_str(), AT_FDCWD, e.target.c_str(),
                               RENAME_EXCHANGE) == 0) {
            done.push_back(Done::swapped);
        } else if (exists && swap_ == Swap::where_possible && errno != EINVAL && errno != ENOSYS &&
                   errno != ENOENT) {
            error = errno;
        } else {
            bool kept = false;
            if (exists) {
                note_pending(e.kept);
                kept = ::link(e.target.c_str(), e.kept.c_str()) == 0;
                if (!kept) forget_pending(e.kept);
            }
            if (::rename(e.temporary.c_str(), e.target.c_str()) == 0) {
                done.push_back(!exists ? Done::created : kept ? Done::kept : Done::replaced);
            } else {
                error = errno;
                if (kept) remove_temporary(e.kept);
            }
        }
        if (error) {
            undo();
            const std::filesystem::path failed = e.path;
            discard();
            throw WriteError(failed, reason_of(error));
        }
    }
    // What was replaced is now under the temporary names, or the kept ones.
    for (std::size_t i = 0; i < entries_.size(); ++i) {
        const Entry& e = entries_[i];
        if (done[i] == Done::swapped)
            remove_temporary(e.temporary);
        else
            forget_pending(e.temporary);
        if (done[i] == Done::kept) remove_temporary(e.kept);
    }
    entries_.clear();
}

void write_text_file(const std::filesystem::path& path, std::string_view text) {
    FileBatch batch;
    batch.add(path, std::span(reinterpret_cast<const unsigned char*>(text.data()), text.size()));
    batch.commit();
}

void remove_pending_temporaries() noexcept {
    for (PendingSlot& slot : g_pending)
        if (slot.state.load() == kReady) ::unlink(slot.name);
}

void write_all(int fd, std::span<const unsigned char> bytes, const std::string& name) {
    if (const int error = write_all_bytes(fd, bytes)) throw WriteError(name, reason_of(error));
}

} // namespace inkgrid
