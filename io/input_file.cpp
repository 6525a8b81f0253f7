#include "io/input_file.h"

#include "io/input_error.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <limits>
#include <system_error>

#include <unistd.h>

namespace inkgrid {

std::optional<std::string> input_file_problem(const std::filesystem::path& path,
                                              std::uintmax_t max_bytes) {
    // A path from JSON may hold a NUL, after which the operating system would see another name.
    if (path.native().find('\0') != std::string::npos) return "the path contains a NUL character";
    if (path.empty()) return "the path is empty";
    // The error_code overloads: the throwing ones turn a symbolic-link loop or a permission
    // problem into an exception that is not an InputError.
    std::error_code ec;
    const std::filesystem::file_status status = std::filesystem::status(path, ec);
    if (status.type() == std::filesystem::file_type::not_found) return "no such file";
    if (ec) return "cannot open: " + ec.message();
    switch (status.type()) {
    case std::filesystem::file_type::regular:
        break;
    case std::filesystem::file_type::directory:
        return "a folder, not a file";
    default:
        return "not a regular file (a device, FIFO or socket)";
    }
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (ec) return "cannot open: " + ec.message();
    if (size > max_bytes)
        return "too large: " + std::to_string(size) + " bytes (at most " +
               std::to_string(max_bytes) + ")";
    return std::nullopt;
}

std::string read_input_file(const std::filesystem::path& path, std::uintmax_t max_bytes) {
    const std::string file = path.string();
    if (const auto problem = input_file_problem(path, max_bytes))
        throw InputError(file, "", *problem);
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(file, "", "cannot open: " + std::string(std::strerror(errno)));
    // Read at most one byte past the limit: a file can grow after its size was checked, and
    // some (in /proc) say they are empty and are not.
    // The string is sized once from the size just checked (a 50 MB OBJ appended 64 KB at a time
    // was copied and faulted in again at every doubling), then grows only if the file did.
    // A byte past the limit tells a file too large.
    const std::uintmax_t limit =
        max_bytes < std::numeric_limits<std::uintmax_t>::max() ? max_bytes + 1 : max_bytes;
    std::error_code ec;
    const std::uintmax_t expected = std::filesystem::file_size(path, ec);
    std::string text(ec ? 0 : std::min(expected + 1, limit), '\0');
    std::size_t size = 0;
    while (true) {
        if (size == text.size())
            text.resize(std::min<std::uintmax_t>(std::max<std::size_t>(2 * size, 1 << 16), limit));
        in.read(text.data() + size, std::streamsize(text.size() - size));
        size += std::size_t(in.gcount());
        if (size > max_bytes)
            throw InputError(file, "",
                             "too large: more than " + std::to_string(max_bytes) + " bytes");
        if (!in) break;
    }
    if (in.bad()) throw InputError(file, "", "cannot read the file");
    text.resize(size);
    return text;
}

std::string lower_extension(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

std::string read_standard_input(std::uintmax_t max_bytes) {
    std::string text;
    char buffer[1 << 16];
    for (;;) {
        const ssize_t n = ::read(STDIN_FILENO, buffer, sizeof buffer);
        if (n == 0) return text;
        if (n < 0) {
            if (errno == EINTR) continue;
            throw InputError(kStandardInputName, "",
                             "cannot read: " + std::string(std::strerror(errno)));
        }
        text.append(buffer, std::size_t(n));
        if (text.size() > max_bytes)
            throw InputError(kStandardInputName, "",
                             "too large: more than " + std::to_string(max_bytes) + " bytes");
    }
}

} // namespace inkgrid
