// The pattern table: all 256 patterns against an independent Boolean evaluation.
#include "hatch/hatch.h"
#include "hatch/pattern.h"

#include <catch2/catch.hpp>

using namespace inkgrid::hatch;

namespace {
/// The Boolean value of a pattern's column text at (bu, bv, bw), read straight off the text.
bool column_says(const std::string& column, bool bu, bool bv, bool bw) {
    return column[4 * bu + 2 * bv + bw] == '1';
}
} // namespace

TEST_CASE("every one of the 256 patterns round-trips through its column text", "[pattern]") {
    for (int table = 0; table < 256; ++table) {
        const Pattern p{std::uint8_t(table)};
        const std::string column = to_column(p);
        REQUIRE(column.size() == 8);
        const auto parsed = parse_pattern(column);
        REQUIRE(parsed);
        CHECK(*parsed == p);
    }
}

TEST_CASE("the table lookup, the multilinear coverage and the hard slab test agree with the column",
          "[pattern]") {
    // Grid points chosen so each slab set is on (on a plane) or off (half a gap away).
    const HatchParams base{Pattern{}, 1.0f, 0.1f, 0.0f, Antialias::none};
    for (int table = 0; table < 256; ++table) {
        const Pattern p{std::uint8_t(table)};
        const std::string column = to_column(p);
        HatchParams params = base;
        params.pattern = p;
        for (int i = 0; i < 8; ++i) {
            const bool bu = i & 4, bv = i & 2, bw = i & 1;
            const bool expected = column_says(column, bu, bv, bw);
            CHECK(p.on(bu, bv, bw) == expected);
            CHECK(pattern_coverage(p, glm::vec3(bu, bv, bw)) == (expected ? 1.0f : 0.0f));
            SlabSample sample;
            sample.grid = glm::vec3(bu ? 3.0f : 3.5f, bv ? -2.0f : -2.5f, bw ? 0.02f : 0.5f);
            CHECK(ink(params, 0.3f, sample) == (expected ? 1.0f : 0.0f));
        }
    }
}

TEST_CASE("named patterns are the Boolean expressions the report gives", "[pattern]") {
    const auto check = [](const char* name, auto expression) {
        const auto p = parse_pattern(name);
        REQUIRE(p);
        for (int i = 0; i < 8; ++i) {
            const bool bu = i & 4, bv = i & 2, bw = i & 1;
            INFO(name << " at " << bu << bv << bw);
            CHECK(p->on(bu, bv, bw) == expression(bu, bv, bw));
        }
    };
    check("phong", [](bool, bool, bool) { return true; });
    check("flat", [](bool, bool, bool) { return false; });
    check("crosshatch", [](bool u, bool v, bool w) { return u || v || w; });
    check("halftone", [](bool u, bool v, bool w) { return (u && v) || (v && w) || (w && u); });
    check("lines-u", [](bool u, bool, bool) { return u; });
    check("lines-v", [](bool, bool v, bool) { return v; });
    check("lines-w", [](bool, bool, bool w) { return w; });
    check("lines-uv", [](bool u, bool v, bool) { return u || v; });
    check("lines-uw", [](bool u, bool, bool w) { return u || w; });
    check("lines-vw", [](bool, bool v, bool w) { return v || w; });
    // The report's columns for its own examples.
    CHECK(to_column(*parse_pattern("crosshatch")) == "01111111");
    CHECK(to_column(*parse_pattern("halftone")) == "00010111");
    CHECK(to_column(*parse_pattern("lines-u")) == "00001111");
    CHECK(to_column(*parse_pattern("lines-v")) == "00110011");
    CHECK(to_column(*parse_pattern("lines-uv")) == "00111111");
}

TEST_CASE("malformed pattern text is rejected", "[pattern]") {
    for (const char* bad : {"", "0101111", "010111111", "0101111x", "01011 11", "cross", "PHONG"})
        CHECK_FALSE(parse_pattern(bad));
}

TEST_CASE("monotone patterns are recognised", "[pattern]") {
    CHECK(is_monotone(*parse_pattern("crosshatch")));
    CHECK(is_monotone(*parse_pattern("halftone")));
    CHECK(is_monotone(*parse_pattern("01011111")));
    CHECK(is_monotone(*parse_pattern("phong")));
    CHECK_FALSE(is_monotone(*parse_pattern("10000000")));
    CHECK_FALSE(is_monotone(*parse_pattern("01101001"))); // parity
    int monotone = 0;
    for (int t = 0; t < 256; ++t) monotone += is_monotone(Pattern{std::uint8_t(t)});
    CHECK(monotone == 20); // the Dedekind number M(3)
}
