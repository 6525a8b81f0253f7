// The 8-bit sRGB encoder against the curve it rounds, computed in double precision.
#include "io/srgb8.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include <catch2/catch.hpp>

using namespace inkgrid;

namespace {
/// What the encoder must give for v in [0, 1]: the IEC curve in double precision, rounded as
/// OpenImageIO rounds a float it stores as 8 bits.
int reference_code(float v) {
    return int(std::floor(255.0 * linear_to_srgb(v) + 0.5));
}
} // namespace

TEST_CASE("sRGB encoding: the curve itself", "[srgb]") {
    CHECK(linear_to_srgb(0.0) == 0.0);
    CHECK(linear_to_srgb(1.0) == Approx(1.0).margin(1e-12));
    CHECK(linear_to_srgb(0.0031308) == Approx(0.0404500).margin(1e-6));
    CHECK(linear_to_srgb(0.5) == Approx(0.7353569).margin(1e-6));
    CHECK(reference_code(0.5f) == 188); // linear mid-grey is sRGB 188, not 128
}

TEST_CASE("sRGB encoding is exact at every code boundary", "[srgb]") {
    const Srgb8Encoder& encode = srgb8_encoder();
    for (int code = 1; code <= 255; ++code) {
        INFO("code " << code);
        const float first = encode.threshold(code);
        const float before = std::nextafter(first, 0.0f);
        // The boundary is where the double-precision curve puts it...
        REQUIRE(reference_code(first) == code);
        REQUIRE(reference_code(before) == code - 1);
        // ...and the encoder splits there too.
        CHECK(int(encode(first)) == code);
        CHECK(int(encode(before)) == code - 1);
    }
}

TEST_CASE("sRGB encoding matches the curve across the floats of [0, 1]", "[srgb]") {
    const Srgb8Encoder& encode = srgb8_encoder();
    // Every 4099th float from 0 to 1, a quarter of a million values, across all exponents.
    long wrong = 0, tried = 0;
    for (std::uint32_t bits = 0; bits <= std::bit_cast<std::uint32_t>(1.0f); bits += 4099) {
        const float v = std::bit_cast<float>(bits);
        wrong += int(encode(v)) != reference_code(v);
        ++tried;
    }
    CHECK(tried > 250000);
    CHECK(wrong == 0);
}

TEST_CASE("sRGB encoding clamps, and gives 0 for NaN", "[srgb]") {
    const Srgb8Encoder& encode = srgb8_encoder();
    const float inf = std::numeric_limits<float>::infinity();
    CHECK(int(encode(0.0f)) == 0);
    CHECK(int(encode(-0.0f)) == 0);
    CHECK(int(encode(-0.5f)) == 0);
    CHECK(int(encode(-inf)) == 0);
    CHECK(int(encode(std::numeric_limits<float>::quiet_NaN())) == 0);
    CHECK(int(encode(std::numeric_limits<float>::denorm_min())) == 0);
    CHECK(int(encode(1.0f)) == 255);
    CHECK(int(encode(std::nextafter(1.0f, 0.0f))) == 255);
    CHECK(int(encode(1.5f)) == 255);
    CHECK(int(encode(1e30f)) == 255);
    CHECK(int(encode(inf)) == 255);
}

TEST_CASE("sRGB encoding of a span", "[srgb]") {
    const Srgb8Encoder& encode = srgb8_encoder();
    const std::vector<float> linear = {0.0f, 0.5f, 1.0f, 0.2f, 2.0f};
    std::vector<std::uint8_t> codes(linear.size());
    encode.encode(linear, codes);
    for (std::size_t i = 0; i < linear.size(); ++i) CHECK(codes[i] == encode(linear[i]));
    std::vector<std::uint8_t> short_codes(2);
    CHECK_THROWS_AS(encode.encode(linear, short_codes), std::invalid_argument);
}
