#include "io/output_file.h"

#include "io/input_error.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>
#include <system_error>

#include <unistd.h>

namespace inkgrid {

void check_writable_file(const std::filesystem::path& path) {
    std::error_code ec;
    if (path.empty()) throw InputError("(empty file name)", "", "cannot write: no file name");
    if (std::filesystem::is_directory(path, ec))
        throw InputError(path.string(), "", "cannot write: it is a folder, not a file name");
    const std::filesystem::path folder = path.parent_path().empty() ? "." : path.parent_path();
    if (!std::filesystem::is_directory(folder, ec))
        throw InputError(path.string(), "",
                         "cannot write: folder " + folder.string() + " does not exist");
    if (::access(folder.c_str(), W_OK) != 0)
        throw InputError(path.string(), "",
                         "cannot write: folder " + folder.string() + " is not writable");
}

std::filesystem::path temporary_beside(const std::filesystem::path& path) {
    // Built with append: GCC 12 warns falsely (-Wrestrict) on "." + std::string.
    std::string name(".");
    name.append(path.filename().string()).append(".tmp").append(std::to_string(::getpid()));
    return path.parent_path() / name;
}

void move_into_place(const std::filesystem::path& temporary, const std::filesystem::path& path) {
    std::error_code ec;
    std::filesystem::rename(temporary, path, ec);
    if (!ec) return;
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw InputError(path.string(), "", "cannot write: " + ec.message());
}

void write_text_file(const std::filesystem::path& path, std::string_view text) {
    const std::filesystem::path temporary = temporary_beside(path);
    {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        if (out) out.write(text.data(), std::streamsize(text.size()));
        if (out) out.close();
        if (!out) {
            const std::string reason = errno != 0 ? std::strerror(errno) : "write failed";
            std::error_code ignored;
            std::filesystem::remove(temporary, ignored);
            throw InputError(path.string(), "", "cannot write: " + reason);
        }
    }
    move_into_place(temporary, path);
}

} // namespace inkgrid
