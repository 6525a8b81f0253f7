// Files the programs write: checked before the work that fills them, and written through a
// temporary file beside them that is renamed into place, so that a failed write never leaves a
// broken file over a good one. Files written together (an image and its AOVs) replace what was
// there all together or not at all.
#pragma once

#include "io/input_error.h"

#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace inkgrid {

/// A file that could not be written once the work was done (a full disk, a lost permission):
/// not the input's fault, so the CLI exits with status 1 on it rather than 2.
class WriteError : public InputError {
  public:
    WriteError(const std::filesystem::path& path, const std::string& reason)
        : InputError(path.string(), "", "cannot write: " + reason) {}
};

/// The file that writing `path` replaces: `path` itself, or, where it is a symbolic link, the
/// file it leads to (through further links; it need not exist yet). A link given as an output
/// stays a link, as the shell's `>` and cp keep it. Throws InputError on a loop of links, and on
/// another user's link in a shared folder with the sticky bit, as the kernel refuses to follow
/// one (fs.protected_symlinks).
std::filesystem::path link_target(const std::filesystem::path& path);

/// Throws InputError unless `path` names a file (not a folder) in a folder that exists and is
/// writable, and that this process may replace (for a symbolic link: the file it leads to,
/// link_target()). Call before a long computation whose result
/// goes there.
void check_writable_file(const std::filesystem::path& path);

/// A name for the temporary file that becomes `path`: hidden, in the same folder (so that the
/// rename stays on one file system), and distinct per process.
std::filesystem::path temporary_beside(const std::filesystem::path& path);

/// Files that replace what is at their paths together: add() writes each one's bytes to its
/// temporary file, commit() moves them all into place. If any write or move fails, what was at
/// every path is left as it was (a file replaced before the failure is put back, unless the
/// file system can neither swap two files nor make a hard link), no temporary file remains, and
/// WriteError names the file that failed. A path that is a symbolic link has
/// the file it leads to replaced (link_target()).
class FileBatch {
  public:
    /// How commit() replaces an existing file.
    enum class Swap {
        /// Swapped with the new one (RENAME_EXCHANGE) where the file system can, which leaves
        /// the old file under the temporary name until every file is in place; elsewhere kept
        /// under a hard link beside it (".NAME.oldPID") and renamed over.
        where_possible,
        /// Always as where the file system cannot swap: for tests of that path.
        never,
    };
    explicit FileBatch(Swap swap = Swap::where_possible) : swap_(swap) {}
    FileBatch(const FileBatch&) = delete;
    FileBatch& operator=(const FileBatch&) = delete;
    /// Removes the temporary files of a batch that was not committed.
    ~FileBatch();

    void add(const std::filesystem::path& path, std::span<const unsigned char> bytes);
    /// For a file whose writer must open it itself: `write` writes the temporary file it is
    /// given and returns why it could not, or an empty string.
    void add(const std::filesystem::path& path,
             const std::function<std::string(const std::filesystem::path& temporary)>& write);
    void commit();

  private:
    struct Entry {
        std::filesystem::path path;      ///< as given, for messages
        std::filesystem::path target;    ///< what is replaced: link_target(path)
        std::filesystem::path temporary; ///< beside the target
        std::filesystem::path kept;      ///< the replaced file's hard link, where it cannot swap
    };
    void discard() noexcept;
    Swap swap_;
    std::vector<Entry> entries_;
};

/// Writes `text` to `path` atomically (temporary file, then rename). Throws WriteError naming
/// `path` on any failure, and leaves what was there before untouched.
void write_text_file(const std::filesystem::path& path, std::string_view text);

/// Writes all of `bytes` to the open descriptor `fd` (standard output, a pipe), through short
/// writes. Throws WriteError naming `name` with the system's reason ("Broken pipe" when the
/// reader has gone, if SIGPIPE is ignored).
void write_all(int fd, std::span<const unsigned char> bytes, const std::string& name);

/// Removes the temporary files of every batch not yet committed. Safe in a signal handler: for a
/// program that is about to be killed, so that it leaves no hidden file behind.
void remove_pending_temporaries() noexcept;

} // namespace inkgrid
