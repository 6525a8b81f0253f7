// User text in messages: whatever bytes a file holds, an error stays one readable line.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace inkgrid {

/// `text` with control characters (newlines included) and bytes that are not UTF-8 written as
/// \xNN, so that it prints as one line on any terminal. Valid UTF-8 is kept as it is.
std::string printable(std::string_view text);

/// `text` in double quotes, printable, cut to `max_bytes` with "..." (a 1 MB key or token must
/// not become a 1 MB message).
std::string quote(std::string_view text, std::size_t max_bytes = 64);

} // namespace inkgrid
