// inkgrid-bench as a user runs it: its refusals come before any measuring, and its JSON is
// written whole or not at all.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "run_inkgrid.h"
#include "scratch_dir.h"

using Catch::Matchers::Contains;
using inkgrid::test::run_program;

namespace {
const inkgrid::test::ScratchDir scratch("inkgrid-test-bench");

inkgrid::test::Run bench(const std::string& args, int timeout_seconds) {
    return run_program(INKGRID_BENCH_EXE, args, timeout_seconds);
}
} // namespace

TEST_CASE("bench: --only that matches nothing is an error naming the workloads", "[bench][error]") {
    const auto run = bench("--only no-such-workload", 20);
    CHECK(run.status == 2);
    CHECK_THAT(run.err, Contains("--only: no workload matches"));
    CHECK_THAT(run.err, Contains("kitchen 1spp"));
    CHECK_THAT(run.err, Contains("bunny 4MP"));
    const auto quick = bench("--quick --only \"kitchen 4spp\"", 20);
    CHECK(quick.status == 2);
    CHECK_THAT(quick.err, Contains("no workload of --quick matches"));
}

TEST_CASE("bench: an unwritable --json is refused before measuring", "[bench][error]") {
    // A timeout far below a measured workload's time: the refusal must come first.
    const auto missing = scratch.path() / "no-folder" / "out.json";
    const auto run = bench("--json '" + missing.string() + "'", 20);
    CHECK(run.status == 2);
    CHECK_THAT(run.err, Contains(missing.string() + ": cannot write: folder"));
    CHECK_THAT(run.err, Contains("does not exist"));
    CHECK_THAT(run.err, !Contains("workload"));
    const auto folder = bench("--json '" + scratch.path().string() + "'", 20);
    CHECK(folder.status == 2);
    CHECK_THAT(folder.err, Contains("it is a folder, not a file name"));
}

TEST_CASE("bench: --json holds every measured workload's figures", "[bench]") {
    const auto path = scratch.path() / "bench.json";
    std::ofstream(path) << "stale";
    const auto run = bench("--quick --only \"kitchen 1spp\" --warmup 0 --frames 1 --json '" +
                               path.string() + "'",
                           120);
    REQUIRE(run.status == 0);
    CHECK_THAT(run.err, Contains("kitchen 1spp"));
    std::ifstream in(path);
    const nlohmann::json doc = nlohmann::json::parse(in);
    CHECK(doc.at("threads") == 2);
    CHECK(doc.at("warmup_rounds") == 0);
    CHECK(doc.at("measured_rounds") == 1);
    CHECK(doc.at("sweeps").empty());
    CHECK(doc.at("methods_in_turn").is_null());
    const nlohmann::json& rows = doc.at("workloads");
    REQUIRE(rows.is_array());
    REQUIRE(rows.size() == 1);
    const nlohmann::json& row = rows[0];
    CHECK(row.at("workload") == "kitchen 1spp");
    CHECK(row.at("width") == 640);
    CHECK(row.at("primary_rays") == 640 * 480);
    CHECK(row.at("shadow_rays").get<long long>() > 0);
    CHECK(row.at("render_seconds").at("median").get<double>() > 0.0);
    const double ratio = row.at("ratio_to_fastest_raw").get<double>();
    CHECK(ratio > 0.0);
    CHECK(ratio < 1.5);
    // One measured round: its speed-up is the median, the least and the greatest, and it is the
    // round's one-thread time over its two-thread time; the same for the unshaded control.
    const auto check_speedup = [&](const char* key, double one_thread, double two_threads) {
        INFO(key);
        const nlohmann::json& rounds = row.at(key);
        const double speedup = rounds.at("median").get<double>();
        CHECK(speedup == Approx(one_thread / two_threads).epsilon(1e-12));
        CHECK(rounds.at("min").get<double>() == speedup);
        CHECK(rounds.at("max").get<double>() == speedup);
    };
    const double shaded_1 = row.at("render_seconds_1_thread").at("median").get<double>();
    const double shaded_2 = row.at("render_seconds").at("median").get<double>();
    CHECK(row.at("speedup_1_to_2_threads").get<double>() == Approx(shaded_1 / shaded_2));
    check_speedup("speedup_1_to_2_threads_rounds", shaded_1, shaded_2);
    const double unshaded_1 = row.at("unshaded_frame_seconds_1_thread").get<double>();
    const double unshaded_2 = row.at("unshaded_frame_seconds").get<double>();
    CHECK(unshaded_1 > 0.0);
    CHECK(unshaded_2 > 0.0);
    check_speedup("unshaded_speedup_1_to_2_threads_rounds", unshaded_1, unshaded_2);
    for (const auto& entry : std::filesystem::directory_iterator(scratch.path()))
        CHECK_THAT(entry.path().filename().string(), !Contains(".tmp"));
}

TEST_CASE("bench: --scene measures the user's scene files as written, and nothing else",
          "[bench]") {
    const std::filesystem::path source = INKGRID_SOURCE_DIR;
    const auto path = scratch.path() / "scenes.json";
    const auto suzanne = source / "assets/scenes/suzanne.json";
    // A file name in Latin-1, which the JSON names with U+FFFD for its stray byte.
    const auto latin = scratch.path() / "caf\xe9.json";
    std::ofstream(latin)
        << R"({"image": {"width": 64, "height": 48}, "objects": [{"type": "sphere"}]})";
    // --quick with scenes: the few rounds of --quick, the user's scenes alone.
    const auto run = bench("--quick --scene '" + suzanne.string() + "' --scene '" + latin.string() +
                               "' --json '" + path.string() + "'",
                           120);
    REQUIRE(run.status == 0);
    CHECK_THAT(run.err, Contains("suzanne.json"));
    CHECK_THAT(run.err, !Contains("kitchen 1spp"));
    std::ifstream in(path);
    const nlohmann::json doc = nlohmann::json::parse(in);
    CHECK(doc.at("sweeps").empty());
    CHECK(doc.at("methods_in_turn").is_null());
    CHECK(doc.at("warmup_rounds") == 1);
    CHECK(doc.at("measured_rounds") == 2);
    const nlohmann::json& rows = doc.at("workloads");
    REQUIRE(rows.size() == 2);
    CHECK(rows[1].at("workload") == "caf\uFFFD.json");
    const nlohmann::json& row = rows[0];
    CHECK(row.at("workload") == "suzanne.json");
    // The size and samples the file gives: 640x480 at 4 spp.
    CHECK(row.at("width") == 640);
    CHECK(row.at("height") == 480);
    CHECK(row.at("spp") == 4);
    CHECK(row.at("primary_rays") == 640 * 480 * 4);
    const double ratio = row.at("ratio_to_fastest_raw").get<double>();
    CHECK(ratio > 0.0);
    CHECK(ratio < 1.5);
}

TEST_CASE("bench: a --scene that does not load is refused before measuring", "[bench][error]") {
    const auto missing = scratch.path() / "no-such-scene.json";
    const auto gone = bench("--scene '" + missing.string() + "'", 20);
    CHECK(gone.status == 2);
    CHECK_THAT(gone.err, Contains(missing.string() + ": no such file"));
    CHECK_THAT(gone.err, !Contains("workload"));
    const auto broken = scratch.path() / "broken.json";
    std::ofstream(broken) << "{\"camera\": 3";
    const auto bad = bench("--scene '" + broken.string() + "'", 20);
    CHECK(bad.status == 2);
    CHECK_THAT(bad.err, Contains(broken.string() + ": line "));
    CHECK_THAT(bad.err, Contains("malformed JSON"));
    CHECK_THAT(bad.err, !Contains("workload"));
    // A texture found cut short as it is decoded, in the second of two scenes: the first is not
    // measured either.
    const std::filesystem::path source = INKGRID_SOURCE_DIR;
    const auto truncated = source / "tests/bad/tex-truncated-sat.json";
    const auto good = source / "assets/scenes/suzanne.json";
    const auto texture =
        bench("--scene '" + good.string() + "' --scene '" + truncated.string() + "'", 20);
    CHECK(texture.status == 2);
    CHECK_THAT(texture.err, Contains(truncated.string() +
                                     ": /materials/m/diffuse_texture: material \"m\": texture ") &&
                                Contains("truncated.png: cannot decode the pixels"));
    CHECK_THAT(texture.err, !Contains("suzanne") && !Contains("ratio"));
    // With --quick too; nor does a bad option pass.
    const auto quick = bench("--quick --scene '" + broken.string() + "'", 20);
    CHECK(quick.status == 2);
    CHECK_THAT(quick.err, Contains("malformed JSON"));
    const auto frames = bench("--frames 0", 20);
    CHECK(frames.status == 2);
    CHECK_THAT(frames.err, Contains("--frames"));
}

TEST_CASE("bench: with --threads 1 no speed-up is given, neither 0 nor a number", "[bench]") {
    const auto path = scratch.path() / "one-thread.json";
    const auto run =
        bench("--quick --only \"bunny 1spp\" --threads 1 --warmup 0 --frames 1 --json '" +
                  path.string() + "'",
              120);
    REQUIRE(run.status == 0);
    std::ifstream in(path);
    const nlohmann::json rows = nlohmann::json::parse(in).at("workloads");
    REQUIRE(rows.size() == 1);
    const nlohmann::json& row = rows[0];
    CHECK(row.at("render_seconds").at("median").get<double>() > 0.0);
    for (const char* key : {"speedup_1_to_2_threads", "speedup_1_to_2_threads_rounds",
                            "unshaded_speedup_1_to_2_threads_rounds", "render_seconds_1_thread",
                            "unshaded_frame_seconds_1_thread"}) {
        INFO(key);
        CHECK(row.at(key).is_null());
    }
    // The table's row ends with the unshaded time and a "-" for its speed-up.
    const std::size_t at = run.err.find("bunny 1spp");
    REQUIRE(at != std::string::npos);
    const std::string line = run.err.substr(at, run.err.find('\n', at) - at);
    CHECK_THAT(line, Catch::Matchers::EndsWith(" -"));
}

TEST_CASE("bench: a resolution sweep is printed and in the JSON, its spread from its figures",
          "[bench]") {
    const auto path = scratch.path() / "sweep.json";
    const auto run = bench("--only \"bunny 0.25MP\" \"bunny 1MP\" --warmup 0 --frames 1 --json '" +
                               path.string() + "'",
                           120);
    REQUIRE(run.status == 0);
    std::ifstream in(path);
    const nlohmann::json doc = nlohmann::json::parse(in);
    const nlohmann::json& rows = doc.at("workloads");
    REQUIRE(rows.size() == 2);
    REQUIRE(doc.at("sweeps").size() == 1);
    const nlohmann::json& sweep = doc.at("sweeps")[0];
    CHECK(sweep.at("scene") == "bunny");
    CHECK(sweep.at("workloads") == nlohmann::json({"bunny 0.25MP", "bunny 1MP"}));
    for (std::size_t i = 0; i < 2; ++i) {
        const double pixels =
            rows[i].at("width").get<double>() * rows[i].at("height").get<double>();
        CHECK(sweep.at("megapixels")[i].get<double>() == Approx(pixels * 1e-6));
    }
    // Each size is measured over about the same time of a round: 512^2 has a quarter of
    // 1024^2's pixels, so four frames a round against one.
    CHECK(sweep.at("frames_per_round") == nlohmann::json({4, 1}));
    // How far apart: the greatest time per megapixel over the least, less one, in percent.
    const auto check_spread = [&](const char* times, const char* apart) {
        INFO(times);
        const auto per_mp = sweep.at(times).get<std::vector<double>>();
        REQUIRE(per_mp.size() == 2);
        CHECK(per_mp[0] > 0.0);
        CHECK(per_mp[1] > 0.0);
        const double high = std::max(per_mp[0], per_mp[1]), low = std::min(per_mp[0], per_mp[1]);
        CHECK(sweep.at(apart).get<double>() == Approx(100.0 * (high / low - 1.0)));
        return per_mp;
    };
    const auto render = check_spread("render_ms_per_megapixel", "render_apart_percent");
    check_spread("raw_ms_per_megapixel", "raw_apart_percent");
    // The table's sweep line prints the same figures.
    std::ostringstream line;
    line << std::fixed << std::setprecision(1) << "sweep bunny         " << render[0] << ", "
         << render[1] << " ms per megapixel";
    CHECK_THAT(run.err, Contains(line.str()));
    CHECK_THAT(run.err, Contains("sizes in turn, 4/1 frames a round"));
}

TEST_CASE("bench: method rows are compared again in turn, each against the first", "[bench]") {
    const auto path = scratch.path() / "methods.json";
    const auto run = bench("--only \"method coverage\" \"method no outline\" --warmup 0 --frames 1 "
                           "--json '" +
                               path.string() + "'",
                           120);
    REQUIRE(run.status == 0);
    std::ifstream in(path);
    const nlohmann::json methods = nlohmann::json::parse(in).at("methods_in_turn");
    CHECK(methods.at("reference") == "method coverage");
    CHECK(methods.at("workloads") == nlohmann::json({"method coverage", "method no outline"}));
    const auto seconds = methods.at("render_seconds").get<std::vector<double>>();
    const auto relative = methods.at("vs_reference").get<std::vector<double>>();
    REQUIRE(seconds.size() == 2);
    REQUIRE(relative.size() == 2);
    CHECK(seconds[0] > 0.0);
    CHECK(seconds[1] > 0.0);
    CHECK(relative[0] == 1.0);
    CHECK(relative[1] == Approx(seconds[1] / seconds[0]));
    // The table prints the same figures, a line per method.
    std::ostringstream line;
    line << std::fixed << std::setprecision(1) << "method no outline    " << std::setw(9)
         << seconds[1] * 1e3 << " " << std::setprecision(2) << std::setw(13) << relative[1];
    CHECK_THAT(run.err, Contains(line.str()));
}
