// Stratified pixel samples: each sample in its own stratum, the strata's centres where unjittered
// samples fall, and the products that stand in for divisions exact where the grid allows.
#include "renderer/sampling.h"

#include <cmath>
#include <cstdint>

#include <catch2/catch.hpp>

using namespace inkgrid;

TEST_CASE("every sample falls in its own stratum, jittered about the stratum's centre",
          "[sampling]") {
    for (int spp : {1, 2, 3, 4, 6, 8, 9, 16}) {
        const glm::ivec2 strata = stratum_grid(spp);
        REQUIRE(strata.x * strata.y == spp);
        for (int s = 0; s < spp; ++s)
            for (int x = 0; x < 5; ++x)
                for (int y = 0; y < 5; ++y) {
                    const PixelSample sample = sample_offset(strata, s, x, y, 7u, true);
                    const int a = s % strata.x, b = s / strata.x;
                    INFO("spp " << spp << ", sample " << s << ", pixel " << x << ", " << y);
                    // Inside stratum (a, b) of the pixel, up to a rounding at its far edges.
                    CHECK(sample.offset.x >= float(a) / float(strata.x));
                    CHECK(sample.offset.x <= float(a + 1) / float(strata.x));
                    CHECK(sample.offset.y >= float(b) / float(strata.y));
                    CHECK(sample.offset.y <= float(b + 1) / float(strata.y));
                    CHECK(std::abs(sample.jitter.x) <= 0.5f);
                    CHECK(std::abs(sample.jitter.y) <= 0.5f);
                    // The offset is the stratum's centre moved by the jitter, in strata.
                    const glm::vec2 centre = stratum_centre(strata, s) + glm::vec2(0.5f);
                    CHECK(sample.offset.x ==
                          Approx(centre.x + sample.jitter.x / float(strata.x)).margin(1e-6));
                    CHECK(sample.offset.y ==
                          Approx(centre.y + sample.jitter.y / float(strata.y)).margin(1e-6));
                }
    }
}

TEST_CASE("unjittered samples sit on their strata's centres", "[sampling]") {
    for (int spp : {1, 2, 3, 4, 6, 8, 9, 16}) {
        const glm::ivec2 strata = stratum_grid(spp);
        // Grids of a power of two a side take the reciprocal exactly, so the sample is exactly
        // the centre; the others are within a unit in the last place.
        const bool exact = (strata.x & (strata.x - 1)) == 0 && (strata.y & (strata.y - 1)) == 0;
        for (int s = 0; s < spp; ++s) {
            const PixelSample sample = sample_offset(strata, s, 3, 4, 7u, false);
            const glm::vec2 centre = stratum_centre(strata, s) + glm::vec2(0.5f);
            INFO("spp " << spp << ", sample " << s);
            CHECK(sample.jitter == glm::vec2(0.0f));
            if (exact) {
                CHECK(sample.offset == centre);
            } else {
                CHECK(sample.offset.x == Approx(centre.x).epsilon(2e-7));
                CHECK(sample.offset.y == Approx(centre.y).epsilon(2e-7));
            }
        }
    }
}
