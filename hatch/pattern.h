// Drawing patterns: Boolean functions of the three slab decisions (Hall, section 2.3).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace inkgrid::hatch {

/// One of the 256 drawing patterns: the result column of the truth table over (b_u, b_v, b_w).
/// Bit i holds the entry for index i = 4 b_u + 2 b_v + b_w.
struct Pattern {
    std::uint8_t table = 0xff;

    /// The table entry for one combination of slab decisions.
    constexpr bool on(bool bu, bool bv, bool bw) const {
        return (table >> (4 * int(bu) + 2 * int(bv) + int(bw))) & 1u;
    }
    /// True for 00000000 and 11111111, which ignore the grid.
    constexpr bool constant() const { return table == 0x00 || table == 0xff; }
    friend constexpr bool operator==(Pattern, Pattern) = default;
};

/// A pattern with a name users can type instead of its eight characters.
struct NamedPattern {
    std::string_view name;
    std::string_view column; ///< the 8-character result column, first character for i = 0
    std::string_view description;
};

/// The named patterns, in the order the CLI and the docs list them.
std::span<const NamedPattern> named_patterns();

/// Parses an 8-character column of '0'/'1' (first character for b_u b_v b_w = 000) or a name
/// from named_patterns(). Returns nothing for anything else.
std::optional<Pattern> parse_pattern(std::string_view text);

/// The 8-character result column of a pattern.
std::string to_column(Pattern pattern);

/// True when turning any b from 0 to 1 never turns the pattern off (the nesting invariant holds).
bool is_monotone(Pattern pattern);

} // namespace inkgrid::hatch
