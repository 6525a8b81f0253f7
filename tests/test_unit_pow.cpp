// The specular term's power function against std::pow in double precision, over the whole range
// of exponents a material may have (0 to 1e6) and bases from subnormal to 1.
#include "renderer/fast_log2.h"
#include "renderer/unit_pow.h"

#include <cmath>
#include <limits>
#include <vector>

#include <catch2/catch.hpp>

using namespace inkgrid;

namespace {

/// Bases spread evenly in log2 from 2^-149 to 1, with the ends and the neighbours of 1 included.
std::vector<float> bases() {
    std::vector<float> x = {0.0f,
                            std::numeric_limits<float>::denorm_min(),
                            std::numeric_limits<float>::min(),
                            1.0f,
                            std::nextafter(1.0f, 0.0f),
                            0.5f,
                            std::sqrt(0.5f)};
    for (int i = 0; i <= 4000; ++i) x.push_back(float(std::exp2(-149.0 * i / 4000.0)));
    for (int i = 1; i <= 2000; ++i) x.push_back(1.0f - float(i) * 1e-4f); // near the highlight
    return x;
}

} // namespace

TEST_CASE("unit_pow matches std::pow to 4e-6 relative wherever the result is above 1e-6",
          "[phong]") {
    const std::vector<float> exponents = {0.0f,  0.01f,  0.5f,    1.0f, 2.5f, 12.0f,
                                          30.0f, 128.0f, 1000.0f, 1e4f, 1e5f, 1e6f};
    int checked = 0;
    double worst = 0.0;
    for (float n : exponents)
        for (float x : bases()) {
            const double exact = std::pow(double(x), double(n));
            const double got = unit_pow(x, n);
            INFO("x = " << x << ", n = " << n << ": " << got << " against " << exact);
            REQUIRE(std::isfinite(got));
            REQUIRE(got >= 0.0);
            if (exact > 1e-6) {
                const double relative = std::abs(got - exact) / exact;
                worst = std::max(worst, relative);
                REQUIRE(relative < 4e-6);
                ++checked;
            } else {
                REQUIRE(got < 1.01e-6); // small stays small: no blow-up at the range's ends
            }
        }
    INFO("worst relative error " << worst);
    CHECK(checked > 20000);
}

TEST_CASE("unit_pow keeps std::pow's exact cases", "[phong]") {
    for (float n : {0.0f, 0.5f, 1.0f, 30.0f, 1e6f}) CHECK(unit_pow(1.0f, n) == 1.0f);
    for (float x : {0.0f, 1e-40f, 0.25f, 1.0f}) CHECK(unit_pow(x, 0.0f) == 1.0f);
    for (float n : {0.01f, 1.0f, 30.0f}) CHECK(unit_pow(0.0f, n) == 0.0f);
    CHECK(unit_pow(0.5f, 1.0f) == 0.5f);
    CHECK(unit_pow(0.25f, 0.5f) == 0.5f);
    CHECK(unit_pow(0.5f, 200.0f) == 0.0f); // 2^-200 is below the normal range
}

TEST_CASE("unit_pow stays in [0, 1] outside its domain", "[phong]") {
    // x a rounding above 1 is what a reflection vector of unit length can give.
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    for (float x : {std::nextafter(1.0f, 2.0f), 1.5f, 1e30f, inf, nan})
        for (float n : {0.0f, 1.0f, 30.0f, 1e6f, nan}) {
            const float got = unit_pow(x, n);
            INFO("x = " << x << ", n = " << n << ": " << got);
            CHECK(got >= 0.0f);
            CHECK(got <= 1.0f);
        }
    CHECK(unit_pow(std::nextafter(1.0f, 2.0f), 30.0f) == 1.0f);
}

TEST_CASE("log2_positive is within 3e-7 of log2, beyond its own rounding, and exact at powers "
          "of two",
          "[phong]") {
    double worst = 0.0;
    for (int i = 0; i <= 20000; ++i) {
        // From the smallest subnormal to the largest float, evenly in log2.
        const float x = float(std::exp2(-149.0 + (128.0 + 149.0) * i / 20000.0));
        if (!(x > 0.0f) || !std::isfinite(x)) continue;
        const double error = std::abs(double(log2_positive(x)) - std::log2(double(x)));
        worst = std::max(worst, error);
        // Rounding the result to float alone costs up to half a unit in its last place.
        REQUIRE(error < 3e-7 + 0x1p-24 * std::abs(std::log2(double(x))));
    }
    INFO("worst absolute error " << worst);
    for (int e = -149; e <= 127; ++e) CHECK(log2_positive(std::ldexp(1.0f, e)) == float(e));
    CHECK(log2_positive(0.0f) == -151.0f);
}
