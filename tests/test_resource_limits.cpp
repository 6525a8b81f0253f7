// The memory budget and cancellation, in-process: what the CLI's --max-memory and signal
// handling rest on.
#include "render_helpers.h"
#include "renderer/cancelled.h"
#include "renderer/memory_budget.h"
#include "renderer/render.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include <catch2/catch.hpp>

using namespace inkgrid;

namespace {

/// A scene whose BVH is a few tens of MiB: a grid mesh of 2 x n x n triangles.
Scene grid_scene(int n) {
    Scene scene = test::small_kitchen(32, 24, 1);
    Object grid;
    Mesh& mesh = grid.mesh;
    for (int y = 0; y <= n; ++y)
        for (int x = 0; x <= n; ++x)
            mesh.positions.push_back({float(x) / float(n) - 0.5f,
                                      0.01f * float((x * 7 + y * 3) % 5),
                                      float(y) / float(n) - 0.5f});
    const auto at = [n](int x, int y) { return unsigned(y * (n + 1) + x); };
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            mesh.triangles.push_back({at(x, y), at(x + 1, y), at(x + 1, y + 1)});
            mesh.triangles.push_back({at(x, y), at(x + 1, y + 1), at(x, y + 1)});
        }
    scene.objects.push_back(grid);
    return scene;
}

} // namespace

TEST_CASE("a memory budget counts, refuses beyond its limit and tracks its peak", "[memory]") {
    MemoryBudget budget(1000);
    CHECK(budget.try_reserve(600));
    CHECK_FALSE(budget.try_reserve(500));
    CHECK(budget.used() == 600);
    CHECK_THROWS_AS(budget.reserve(401, "a test"), MemoryLimitError);
    budget.release(600);
    {
        const MemoryReservation held(&budget, 1000, "a test");
        CHECK(budget.used() == 1000);
    }
    CHECK(budget.used() == 0);
    CHECK(budget.peak() == 1000);
    MemoryBudget unlimited;
    CHECK(unlimited.try_reserve(std::uint64_t(1) << 62));
    CHECK(default_memory_limit() > 0);
    CHECK(default_memory_limit() <= physical_memory());
}

TEST_CASE("the BVH estimate is below what Embree takes, and Embree is held to the budget",
          "[memory]") {
    const Scene scene = grid_scene(300); // 180,000 triangles
    const std::uint64_t estimate = bvh_bytes_estimate(scene);
    std::uint64_t peak = 0;
    {
        MemoryBudget counting; // no limit: measures
        const PreparedScene prepared(scene, 2, &counting);
        peak = counting.peak();
    }
    INFO("estimate " << format_bytes(estimate) << ", Embree's peak " << format_bytes(peak));
    // Refusing early must never refuse a build that fits, and the estimate must still be
    // worth making.
    CHECK(estimate < peak);
    CHECK(estimate > peak / 4);

    // Below the estimate: refused before building.
    MemoryBudget tiny(estimate / 2);
    CHECK_THROWS_AS(PreparedScene(scene, 2, &tiny), MemoryLimitError);
    CHECK(tiny.used() == 0);
    // Between the estimate and the peak: Embree's own allocation is refused during the build,
    // and everything it took is given back.
    MemoryBudget tight((estimate + peak) / 2);
    CHECK_THROWS_AS(PreparedScene(scene, 2, &tight), MemoryLimitError);
    CHECK(tight.used() == 0);
}

TEST_CASE("the image buffers are counted against the budget", "[memory]") {
    Scene scene = test::small_kitchen(256, 192, 1);
    MemoryBudget counting;
    { const PreparedScene prepared(scene, 2, &counting); }
    MemoryBudget budget(counting.peak() + frame_bytes(scene, {Aov::depth}) + (64u << 10));
    RenderOptions options;
    options.threads = 2;
    options.memory = &budget;
    options.aovs = {Aov::depth};
    CHECK_NOTHROW(render(scene, options));
    CHECK(budget.used() == 0);
    options.aovs = {Aov::depth, Aov::normal, Aov::phong, Aov::surface};
    CHECK_THROWS_AS(render(scene, options), MemoryLimitError);
}

TEST_CASE("a cancelled render stops within a block and says it is incomplete", "[cancel]") {
    const Scene scene = test::small_kitchen(512, 384, 256); // about 10 s at 2 threads
    const PreparedScene prepared(scene, 2);
    std::atomic<bool> cancel{false};
    RenderProgress progress;
    RenderOptions options;
    options.threads = 2;
    options.cancel = &cancel;
    options.progress = &progress;
    options.tile_size = 16; // 384 tiles: the count below compares them one by one
    std::thread stopper([&] {
        while (progress.tiles_done.load() < 3)
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        cancel = true;
    });
    const auto start = std::chrono::steady_clock::now();
    const RenderResult result = render(scene, prepared, options);
    stopper.join();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    CHECK_FALSE(result.complete);
    CHECK(seconds < 5.0);
    CHECK(progress.tiles_done < progress.tiles_total);
    // The finished tiles are drawn and the others black: as many drawn as were counted done.
    // (Every pixel is written: sanitizer builds start the image as NaN.)
    CHECK(std::all_of(result.beauty.pixels.begin(), result.beauty.pixels.end(),
                      [](float v) { return std::isfinite(v); }));
    int drawn = 0;
    for (int ty = 0; ty < 384; ty += 16)
        for (int tx = 0; tx < 512; tx += 16) {
            float sum = 0.0f;
            for (int y = ty; y < ty + 16; ++y)
                for (int x = tx; x < tx + 16; ++x)
                    for (int c = 0; c < 3; ++c) sum += result.beauty.at(x, y)[c];
            drawn += sum > 0.0f;
        }
    CHECK(drawn == progress.tiles_done);
    CHECK(drawn >= 3);

    // Cancelled before the BVH is built: nothing to show.
    CHECK_THROWS_AS(PreparedScene(scene, 2, nullptr, &cancel), RenderCancelled);
    cancel = false;
    CHECK(render(test::small_kitchen(32, 24, 1), options).complete);
}
