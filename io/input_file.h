// Files named by the user or by a scene: checked to be plain files of a sane size before they
// are opened, so that a folder, a device (/dev/zero never ends), a FIFO (blocks forever) or a
// symbolic-link loop gives a message instead of a hang or an exception.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace inkgrid {

/// What is wrong with `path` as an input file ("no such file", "a folder, not a file", ...), or
/// nothing when it is a regular file of at most `max_bytes` bytes.
std::optional<std::string> input_file_problem(const std::filesystem::path& path,
                                              std::uintmax_t max_bytes);

/// The whole file as bytes. Throws InputError naming `path` when input_file_problem() finds
/// something or the read fails.
std::string read_input_file(const std::filesystem::path& path, std::uintmax_t max_bytes);

/// The extension of `path` in lower case, with its dot (".png"), or empty: what the readers and
/// writers choose a format by.
std::string lower_extension(const std::filesystem::path& path);

/// The name standard input goes by in messages.
inline constexpr const char* kStandardInputName = "<stdin>";

/// All of standard input, to its end. Throws InputError naming kStandardInputName when it holds
/// more than `max_bytes` bytes (read no further than one past) or cannot be read.
std::string read_standard_input(std::uintmax_t max_bytes);

} // namespace inkgrid
