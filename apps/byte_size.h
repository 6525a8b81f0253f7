// Sizes on the command line (--max-memory): "4G", "512MiB", "1.5g", "1000000".
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace inkgrid {

/// A byte count: a number with an optional binary suffix K, M, G or T (also KiB/KB, ...; all
/// powers of 1024). nullopt for anything else, for zero and beyond 2^63.
std::optional<std::uint64_t> parse_byte_size(std::string_view text);

} // namespace inkgrid
