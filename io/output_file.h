// Files the programs write: checked before the work that fills them, and written through a
// temporary file beside them that is renamed into place, so that a failed write never leaves a
// broken file over a good one.
#pragma once

#include <filesystem>
#include <string_view>

namespace inkgrid {

/// Throws InputError unless `path` names a file (not a folder) in a folder that exists and is
/// writable. Call before a long computation whose result goes there.
void check_writable_file(const std::filesystem::path& path);

/// A name for the temporary file that becomes `path`: hidden, in the same folder (so that the
/// rename stays on one file system), and distinct per process.
std::filesystem::path temporary_beside(const std::filesystem::path& path);

/// Renames the finished temporary file `temporary` to `path`; on failure removes it and throws
/// InputError naming `path`.
void move_into_place(const std::filesystem::path& temporary, const std::filesystem::path& path);

/// Writes `text` to `path` atomically (temporary file, then rename). Throws InputError naming
/// `path` on any failure, and leaves what was there before untouched.
void write_text_file(const std::filesystem::path& path, std::string_view text);

} // namespace inkgrid
