#include "hatch/pattern.h"

#include <array>

namespace inkgrid::hatch {

namespace {
constexpr std::array<NamedPattern, 10> kNamed{{
    {"phong", "11111111", "always on the grid: the standard lighting model"},
    {"crosshatch", "01111111", "on any slab: b_u or b_v or b_w"},
    {"halftone", "00010111", "on any slab intersection: majority of b_u, b_v, b_w"},
    {"flat", "00000000", "never on the grid: the surface colour"},
    {"lines-u", "00001111", "the vw planes only (b_u)"},
    {"lines-v", "00110011", "the wu planes only (b_v)"},
    {"lines-w", "01010101", "the uv planes only (b_w)"},
    {"lines-uv", "00111111", "b_u or b_v"},
    {"lines-uw", "01011111", "b_u or b_w"},
    {"lines-vw", "01110111", "b_v or b_w"},
}};
} // namespace

std::span<const NamedPattern> named_patterns() {
    return kNamed;
}

std::optional<Pattern> parse_pattern(std::string_view text) {
    for (const NamedPattern& named : kNamed)
        if (text == named.name) text = named.column;
    if (text.size() != 8) return std::nullopt;
    std::uint8_t table = 0;
    for (int i = 0; i < 8; ++i) {
        if (text[i] != '0' && text[i] != '1') return std::nullopt;
        table |= std::uint8_t((text[i] - '0') << i);
    }
    return Pattern{table};
}

std::string to_column(Pattern pattern) {
    std::string column(8, '0');
    for (int i = 0; i < 8; ++i) column[i] = char('0' + ((pattern.table >> i) & 1));
    return column;
}

bool is_monotone(Pattern pattern) {
    for (int i = 0; i < 8; ++i)
        for (int bit = 1; bit < 8; bit <<= 1)
            if (!(i & bit) && ((pattern.table >> i) & 1) && !((pattern.table >> (i | bit)) & 1))
                return false;
    return true;
}

} // namespace inkgrid::hatch
