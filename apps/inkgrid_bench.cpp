// inkgrid-bench: how fast, how big, how it grows. Renders each workload, traces exactly the same
// rays through Embree with no shading (16-ray packets, their 8-ray halves and one ray at a time),
// and reports the renderer's throughput as a fraction of the fastest raw figure. See
// docs/benchmarks.md.
#include "apps/bench_workloads.h"
#include "apps/command_line.h"
#include "io/input_error.h"
#include "io/obj_loader.h"
#include "io/output_file.h"
#include "io/printable_text.h"
#include "io/scene_loader.h"
#include "renderer/render.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <malloc.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

namespace {

using namespace inkgrid;
using clock_type = std::chrono::steady_clock;

double seconds_since(clock_type::time_point start) {
    return std::chrono::duration<double>(clock_type::now() - start).count();
}

/// Resident memory from /proc/self/status, in bytes: "VmRSS" now or "VmHWM" (peak).
long long status_bytes(const char* field) {
    std::ifstream status("/proc/self/status");
    std::string line;
    const std::string prefix = std::string(field) + ":";
    while (std::getline(status, line))
        if (line.rfind(prefix, 0) == 0) return std::stoll(line.substr(prefix.size())) * 1024;
    return 0;
}

/// Resets the peak (VmHWM) to the current resident size, so each workload gets its own peak.
void reset_peak_memory() {
    std::ofstream("/proc/self/clear_refs") << "5";
}

/// The median, least and greatest of a set of measurements (frame times, speed-ups).
struct Timing {
    double median = 0, min = 0, max = 0;
};

Timing summarise(std::vector<double> t) {
    std::sort(t.begin(), t.end());
    return {t[t.size() / 2], t.front(), t.back()};
}

struct Workload {
    std::string name;
    std::function<Scene()> load; ///< timed as "load"
};

struct Result {
    std::string name;
    int width = 0, height = 0, spp = 0;
    long long triangles = 0;
    double load_s = 0, build_s = 0;
    Timing render; ///< at the highest thread count
    Timing render_1thread;
    long long primary = 0, shadow = 0, probe = 0;
    double mrays = 0, raw16_mrays = 0, raw8_mrays = 0, raw1_mrays = 0;
    double unshaded_s = 0; ///< frame time with ray set-up and tracing but no shading
    double unshaded_1thread_s = 0;
    Timing speedup; ///< over the rounds, each round's own one-thread / N-thread time
    /// The same for the unshaded frame: the machine's own speed-up on the same rays and set-up,
    /// measured in the same rounds, against which the renderer's can be judged.
    Timing unshaded_speedup;
    bool has_speedup = false; ///< false with --threads 1, which has nothing to scale to
    long long peak_bytes = 0, bytes_per_triangle = 0, load_peak_bytes = 0;
};

/// Every ray one frame traces: primary, shadow and outline probe.
double rays_per_frame(const Result& r) {
    return double(r.primary + r.shadow + r.probe);
}

long long triangle_count(const Scene& scene) {
    long long n = 0;
    for (const Object& o : scene.objects)
        n += o.kind == ShapeKind::sphere ? 1 : (long long)o.mesh.triangles.size();
    return n;
}

/// One configuration a workload is measured in, and the times of its measured frames.
struct Measurement {
    const Scene* scene = nullptr;
    const PreparedScene* prepared = nullptr;
    RenderOptions options;
    /// Frames of this configuration in each round, back to back; the round records their mean.
    /// A resolution sweep gives its small sizes more, so that each size is measured over about
    /// the same stretch of every round, and a slow spell of the machine weighs on all alike.
    int repeat = 1;
    std::vector<double> frame, trace; ///< per round: whole frame; inside Embree's calls only
    RenderStats stats;                ///< of the last frame
};

/// Renders one frame of every configuration in turn, `warmup` rounds unrecorded and then
/// `frames` recorded. Taking turns frame by frame means that a machine whose speed drifts
/// (other tenants, clock changes) slows every configuration alike, so the ratios between them
/// (the headline ratio, the thread speed-up) hold even when the times themselves move.
/// Each frame draws into the images of the frame before it of the same scene, as a program that
/// renders frame after frame would: otherwise the allocator's state, which the workloads before
/// leave behind, decides whether a frame's 12 to 48 MB must be mapped and cleared afresh, and the
/// same workload measured twice in one run read up to a fifth apart.
void measure_in_turns(std::vector<Measurement>& configurations, int warmup, int frames) {
    std::map<const Scene*, RenderResult> last_frame;
    for (int round = 0; round < warmup + frames; ++round)
        for (Measurement& m : configurations) {
            double frame = 0, trace = 0;
            for (int i = 0; i < m.repeat; ++i) {
                RenderResult& last = last_frame[m.scene];
                last = render(*m.scene, *m.prepared, m.options, std::move(last));
                m.stats = last.stats;
                frame += m.stats.render_seconds, trace += m.stats.trace_seconds;
            }
            if (round < warmup) continue;
            m.frame.push_back(frame / m.repeat);
            m.trace.push_back(trace / m.repeat);
        }
}

Result run(const Workload& w, int threads, int warmup, int frames) {
    Result r;
    r.name = w.name;
    const long long baseline = status_bytes("VmRSS");
    reset_peak_memory();
    auto start = clock_type::now();
    const Scene scene = w.load();
    r.load_s = seconds_since(start);
    // The loader's transient memory (parsers, hash maps) is reported apart from what the scene
    // costs to hold and render: the peak is reset once the scene is loaded.
    r.load_peak_bytes = status_bytes("VmHWM") - baseline;
    ::malloc_trim(0); // hand the loader's freed memory back, so it does not count as the scene's
    reset_peak_memory();
    start = clock_type::now();
    const PreparedScene embree(scene, threads);
    r.load_s += embree.texture_seconds(); // reading the textures is part of loading the scene
    r.build_s = embree.build_seconds();
    r.width = scene.image.width, r.height = scene.image.height, r.spp = scene.image.spp;
    r.triangles = triangle_count(scene);

    // The renderer as users run it, and right after it, for the speed-up, the same on one
    // thread (with --threads 1, a second measurement of the same); then the limit: the same rays,
    // timed inside Embree's calls only (no ray set-up, no shading), in 16-ray packets, in their
    // 8-ray halves and one at a time. The unshaded frame calls Embree as the renderer does,
    // untimed inside (the counter's reads around every call would add about a tenth to it), on
    // both thread counts: the speed-up's control.
    enum {
        kShaded,
        kOneThread,
        kRaw1,
        kRaw8,
        kRaw16,
        kUnshaded,
        kUnshadedOneThread,
        kConfigurations
    };
    std::vector<Measurement> m(kConfigurations);
    for (Measurement& each : m) each.scene = &scene, each.prepared = &embree;
    m[kShaded].options.threads = threads;
    m[kOneThread].options.threads = 1;
    for (int raw : {kRaw16, kRaw8, kRaw1}) {
        m[raw].options = m[kShaded].options;
        m[raw].options.shade = false;
    }
    m[kRaw16].options.packet_call = PacketCall::sixteen;
    m[kRaw8].options.packet_call = PacketCall::eight;
    m[kRaw1].options.packet_call = PacketCall::single;
    const int native = embree.native_packet_call() == PacketCall::eight ? kRaw8 : kRaw16;
    m[kUnshaded].options = m[native].options;
    m[kUnshaded].options.time_trace = false;
    m[kUnshadedOneThread].options = m[kUnshaded].options;
    m[kUnshadedOneThread].options.threads = 1;
    measure_in_turns(m, warmup, frames);

    r.render = summarise(m[kShaded].frame);
    const RenderStats& stats = m[kShaded].stats;
    r.primary = stats.primary_rays, r.shadow = stats.shadow_rays, r.probe = stats.probe_rays;
    // Outline probes are rays too; the unshaded frames trace every one of them, as the shaded
    // frame does (a test holds the counts equal).
    const double rays = rays_per_frame(r);
    r.mrays = rays / r.render.median * 1e-6;
    const auto raw_mrays = [&](int raw) { return rays / summarise(m[raw].trace).median * 1e-6; };
    r.raw16_mrays = raw_mrays(kRaw16);
    r.raw8_mrays = raw_mrays(kRaw8);
    r.raw1_mrays = raw_mrays(kRaw1);
    r.unshaded_s = summarise(m[kUnshaded].frame).median;
    if (threads > 1) {
        r.render_1thread = summarise(m[kOneThread].frame);
        r.unshaded_1thread_s = summarise(m[kUnshadedOneThread].frame).median;
        // The median of each round's own ratio: the two frames of a round ran close together.
        const auto speedup = [&](int one_thread, int many) {
            std::vector<double> speedups;
            for (std::size_t i = 0; i < m[many].frame.size(); ++i)
                speedups.push_back(m[one_thread].frame[i] / m[many].frame[i]);
            return summarise(speedups);
        };
        r.has_speedup = true;
        r.speedup = speedup(kOneThread, kShaded);
        r.unshaded_speedup = speedup(kUnshadedOneThread, kUnshaded);
    }
    // Allocator noise can leave a small scene below the baseline: that reads as 0.
    r.peak_bytes = std::max(0LL, status_bytes("VmHWM") - baseline);
    r.bytes_per_triangle = r.triangles > 1000 ? r.peak_bytes / r.triangles : 0;
    return r;
}

/// The fastest of the raw figures: the limit the ratio is taken against.
double fastest_raw(const Result& r) {
    return std::max({r.raw16_mrays, r.raw8_mrays, r.raw1_mrays});
}

/// The Embree call that gave the fastest raw figure.
PacketCall fastest_call(const Result& r) {
    const double fastest = fastest_raw(r);
    return fastest == r.raw16_mrays  ? PacketCall::sixteen
           : fastest == r.raw8_mrays ? PacketCall::eight
                                     : PacketCall::single;
}

void print_header() {
    std::printf(
        "%-20s %9s %4s %9s %7s %7s %22s %20s %8s %8s %8s %8s %6s %6s %8s %6s %8s %11s %9s\n",
        "workload", "size", "spp", "triangles", "load s", "build s", "render ms med [min-max]",
        "M rays prim/shad/prb", "Mrays/s", "raw16", "raw8", "raw1", "ratio", "1->2", "peak MB",
        "B/tri", "load MB", "unshaded ms", "unsh 1->2");
}

/// A speed-up for the table: "-" where none was measured.
std::string speedup_text(const Result& r, const Timing& speedup) {
    if (!r.has_speedup) return "-";
    char text[16];
    std::snprintf(text, sizeof text, "%.2f", speedup.median);
    return text;
}

void print_row(const Result& r) {
    char size[32], timing[48], rays[64];
    std::snprintf(size, sizeof size, "%dx%d", r.width, r.height);
    std::snprintf(timing, sizeof timing, "%.1f [%.1f-%.1f]", r.render.median * 1e3,
                  r.render.min * 1e3, r.render.max * 1e3);
    std::snprintf(rays, sizeof rays, "%.2f/%.2f/%.2f", double(r.primary) * 1e-6,
                  double(r.shadow) * 1e-6, double(r.probe) * 1e-6);
    std::printf("%-20s %9s %4d %9lld %7.3f %7.3f %22s %20s %8.1f %8.1f %8.1f %8.1f %6.2f %6s "
                "%8.1f %6lld %8.1f %11.1f %9s\n",
                r.name.c_str(), size, r.spp, r.triangles, r.load_s, r.build_s, timing, rays,
                r.mrays, r.raw16_mrays, r.raw8_mrays, r.raw1_mrays, r.mrays / fastest_raw(r),
                speedup_text(r, r.speedup).c_str(), double(r.peak_bytes) / 1048576.0,
                r.bytes_per_triangle, double(r.load_peak_bytes) / 1048576.0, r.unshaded_s * 1e3,
                speedup_text(r, r.unshaded_speedup).c_str());
    std::fflush(stdout);
}

/// The resolution sweeps among `rows`: those named "<scene> <n>MP", by scene, as indices.
std::vector<std::pair<std::string, std::vector<std::size_t>>>
find_sweeps(const std::vector<Result>& rows) {
    std::vector<std::pair<std::string, std::vector<std::size_t>>> sweeps;
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const std::string& name = rows[i].name;
        const std::size_t at = name.rfind(' ');
        if (at == std::string::npos || !name.ends_with("MP")) continue;
        const std::string scene = name.substr(0, at);
        auto it = std::find_if(sweeps.begin(), sweeps.end(),
                               [&](const auto& sweep) { return sweep.first == scene; });
        if (it == sweeps.end()) it = sweeps.insert(sweeps.end(), {scene, {}});
        it->second.push_back(i);
    }
    return sweeps;
}

/// How far apart a sweep's times per megapixel are: the greatest over the least, less one, in
/// percent.
double apart_percent(const std::vector<double>& per_mp) {
    const auto [low, high] = std::minmax_element(per_mp.begin(), per_mp.end());
    return 100.0 * (*high / *low - 1.0);
}

/// Each size's time per megapixel, and how far apart the sizes are, as a printed line.
std::string spread(const std::vector<double>& per_mp) {
    std::string text;
    for (const double ms : per_mp) {
        char figure[32];
        std::snprintf(figure, sizeof figure, "%s%.1f", text.empty() ? "" : ", ", ms);
        text += figure;
    }
    char apart[64];
    std::snprintf(apart, sizeof apart, " ms per megapixel: %.1f %% apart", apart_percent(per_mp));
    return text + apart;
}

/// Workloads loaded and prepared again, to be measured in turns after the rows, and a
/// Measurement of the renderer on `threads` for each, in their order.
struct Reloaded {
    std::vector<Scene> scenes;
    std::vector<std::unique_ptr<PreparedScene>> prepared;
    std::vector<Measurement> shaded;
};

Reloaded reload(const std::vector<const Workload*>& workloads, int threads) {
    Reloaded r;
    r.scenes.reserve(workloads.size()); // the measurements point into it
    for (const Workload* w : workloads) {
        r.scenes.push_back(w->load());
        r.prepared.push_back(std::make_unique<PreparedScene>(r.scenes.back(), threads));
        Measurement shaded;
        shaded.scene = &r.scenes.back(), shaded.prepared = r.prepared.back().get();
        shaded.options.threads = threads;
        r.shaded.push_back(shaded);
    }
    return r;
}

/// A resolution sweep's test of linear growth, measured again after the rows: the render time
/// per megapixel at each size and, beside it, the limit's own time for the same rays.
struct Sweep {
    std::string scene;
    std::vector<std::string> workloads; ///< one per size, smallest first
    std::vector<double> megapixels;
    std::vector<int> frames_per_round; ///< Measurement::repeat of each size
    std::vector<double> render_ms_per_mp, raw_ms_per_mp;
};

/// Measures the sweep of the workloads `sizes` (indices into `workloads` and their `rows`). The
/// sizes are measured all in turns (each size, then the next round), since the rows were
/// measured one after another, minutes apart on a shared machine. Each size renders as many
/// frames a round as fit in the largest size's pixels (16 at 0.25 MP, 4 at 1 MP, 1 at 4 MP), so
/// that every size takes about the same share of a round: with a frame each, a slow spell of a
/// tenth of a second can cover a whole small frame but a sliver of a large one. The raw limit is
/// taken in the way Embree was fastest for each row: when Embree alone is not linear in the
/// pixel count, no renderer built on it can be.
Sweep measure_sweep(const std::string& scene_name, const std::vector<std::size_t>& sizes,
                    const std::vector<const Workload*>& workloads, const std::vector<Result>& rows,
                    int threads, int warmup, int frames) {
    std::vector<const Workload*> chosen;
    for (const std::size_t size : sizes) chosen.push_back(workloads[size]);
    const Reloaded loaded = reload(chosen, threads);
    const std::vector<Scene>& scenes = loaded.scenes;
    const auto pixels = [&](std::size_t i) {
        return double(scenes[i].image.width) * double(scenes[i].image.height);
    };
    double most_pixels = 0;
    for (std::size_t i = 0; i < sizes.size(); ++i) most_pixels = std::max(most_pixels, pixels(i));
    std::vector<Measurement> m;
    for (std::size_t i = 0; i < sizes.size(); ++i) {
        Measurement shaded = loaded.shaded[i];
        shaded.repeat = std::max(1, int(std::lround(most_pixels / pixels(i))));
        Measurement raw = shaded; // the same frames a round
        raw.options.shade = false;
        raw.options.packet_call = fastest_call(rows[sizes[i]]);
        m.push_back(shaded);
        m.push_back(raw);
    }
    measure_in_turns(m, warmup, frames);
    Sweep sweep{scene_name, {}, {}, {}, {}, {}};
    for (std::size_t i = 0; i < sizes.size(); ++i) {
        const double megapixels = pixels(i) * 1e-6;
        sweep.workloads.push_back(chosen[i]->name);
        sweep.megapixels.push_back(megapixels);
        sweep.frames_per_round.push_back(m[2 * i].repeat);
        sweep.render_ms_per_mp.push_back(summarise(m[2 * i].frame).median * 1e3 / megapixels);
        sweep.raw_ms_per_mp.push_back(summarise(m[2 * i + 1].trace).median * 1e3 / megapixels);
    }
    return sweep;
}

void print_sweep(const Sweep& sweep) {
    std::string frames;
    for (const int f : sweep.frames_per_round)
        frames += (frames.empty() ? "" : "/") + std::to_string(f);
    std::printf("sweep %-13s %s (linear: within 10 %%; sizes in turn, %s frames a round)\n",
                sweep.scene.c_str(), spread(sweep.render_ms_per_mp).c_str(), frames.c_str());
    std::printf("      %-13s %s inside Embree (the raw limit)\n", "",
                spread(sweep.raw_ms_per_mp).c_str());
    std::fflush(stdout);
}

nlohmann::json to_json(const Sweep& sweep) {
    return {{"scene", sweep.scene},
            {"workloads", sweep.workloads},
            {"megapixels", sweep.megapixels},
            {"frames_per_round", sweep.frames_per_round},
            {"render_ms_per_megapixel", sweep.render_ms_per_mp},
            {"raw_ms_per_megapixel", sweep.raw_ms_per_mp},
            {"render_apart_percent", apart_percent(sweep.render_ms_per_mp)},
            {"raw_apart_percent", apart_percent(sweep.raw_ms_per_mp)}};
}

/// The method rows are named this and the method: the kitchen with one method changed.
constexpr std::string_view kMethodPrefix = "method ";

bool is_method(const Workload& w) {
    return w.name.starts_with(kMethodPrefix);
}

/// The method rows, measured again after the rows, all in turns: each was measured a minute or
/// more after the one before it, and on a shared machine only frames taken in turn compare. The
/// first is the reference the others are judged against.
struct MethodComparison {
    std::vector<std::string> workloads;
    std::vector<double> render_seconds; ///< median frame time, the renderer on the main threads
    std::vector<double> vs_reference;   ///< render_seconds over the first's
};

MethodComparison measure_methods(const std::vector<const Workload*>& methods, int threads,
                                 int warmup, int frames) {
    Reloaded loaded = reload(methods, threads);
    measure_in_turns(loaded.shaded, warmup, frames);
    MethodComparison comparison;
    for (std::size_t i = 0; i < methods.size(); ++i) {
        comparison.workloads.push_back(methods[i]->name);
        comparison.render_seconds.push_back(summarise(loaded.shaded[i].frame).median);
        comparison.vs_reference.push_back(comparison.render_seconds[i] /
                                          comparison.render_seconds.front());
    }
    return comparison;
}

void print_methods(const MethodComparison& c) {
    const std::string reference = c.workloads.front().substr(kMethodPrefix.size());
    std::printf("%-20s %9s %13s\n", "methods in turn", "render ms", ("vs. " + reference).c_str());
    for (std::size_t i = 0; i < c.workloads.size(); ++i)
        std::printf("%-20s %9.1f %13.2f\n", c.workloads[i].c_str(), c.render_seconds[i] * 1e3,
                    c.vs_reference[i]);
    std::fflush(stdout);
}

nlohmann::json to_json(const MethodComparison& c) {
    return {{"reference", c.workloads.front()},
            {"workloads", c.workloads},
            {"render_seconds", c.render_seconds},
            {"vs_reference", c.vs_reference}};
}

nlohmann::json to_json(const Result& r) {
    const auto timing = [](const Timing& t) {
        return nlohmann::json{{"median", t.median}, {"min", t.min}, {"max", t.max}};
    };
    // With --threads 1 nothing was scaled: the one-thread figures and speed-ups are null rather
    // than 0.
    const auto if_scaled = [&](nlohmann::json value) {
        return r.has_speedup ? value : nlohmann::json(nullptr);
    };
    return {{"workload", r.name},
            {"width", r.width},
            {"height", r.height},
            {"spp", r.spp},
            {"triangles", r.triangles},
            {"load_seconds", r.load_s},
            {"bvh_build_seconds", r.build_s},
            {"render_seconds", timing(r.render)},
            {"render_seconds_1_thread", if_scaled(timing(r.render_1thread))},
            {"primary_rays", r.primary},
            {"shadow_rays", r.shadow},
            {"outline_probe_rays", r.probe},
            {"mrays_per_second", r.mrays},
            {"raw_packet16_mrays_per_second", r.raw16_mrays},
            {"raw_packet8_mrays_per_second", r.raw8_mrays},
            {"raw_single_mrays_per_second", r.raw1_mrays},
            {"unshaded_frame_seconds", r.unshaded_s},
            {"unshaded_frame_seconds_1_thread", if_scaled(r.unshaded_1thread_s)},
            {"ratio_to_fastest_raw", r.mrays / fastest_raw(r)},
            {"speedup_1_to_2_threads", if_scaled(r.speedup.median)},
            // The rounds' spread: on a shared machine it shows how far to trust the median.
            {"speedup_1_to_2_threads_rounds", if_scaled(timing(r.speedup))},
            // The control: the unshaded frame's speed-up in the same rounds. A machine that
            // withholds its second core slows both alike; shading that scales worse than
            // tracing shows as a gap between the two.
            {"unshaded_speedup_1_to_2_threads_rounds", if_scaled(timing(r.unshaded_speedup))},
            {"peak_resident_bytes", r.peak_bytes},
            {"load_peak_resident_bytes", r.load_peak_bytes},
            {"bytes_per_triangle", r.bytes_per_triangle}};
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"inkgrid-bench: renderer throughput against raw Embree, scaling, memory"};
    bool quick = false;
    std::string json_path;
    int threads = 2, warmup = 1, frames = 5;
    std::vector<std::string> only, scene_files;
    app.add_flag("--quick", quick,
                 "Three built-in workloads, 1 warm-up and 2 measured rounds, in under 30 "
                 "seconds; with --scene, the same few rounds of those scenes");
    app.add_option("--json", json_path, "Also write the results as JSON to this file");
    app.add_option("--threads", threads, "Threads for the main figures (default 2)")
        ->check(CLI::Range(1, 1024));
    app.add_option("--warmup", warmup,
                   "Warm-up rounds, unrecorded, rendered as the measured rounds are")
        ->check(CLI::Range(0, 100));
    app.add_option("--frames", frames,
                   "Measured rounds, each configuration in turn (a frame each; in a resolution "
                   "sweep, more for the smaller sizes); the table gives median, min, max")
        ->check(CLI::Range(1, 1000));
    app.add_option("--only", only,
                   "Run only workloads whose name contains this text (repeatable: any of them)");
    app.add_option("--scene", scene_files,
                   "Measure these scene files, each as 'inkgrid render' draws it, instead of the "
                   "built-in workloads (repeatable)");
    if (const auto status = parse_command_line(app, argc, argv, "inkgrid-bench",
                                               "Run 'inkgrid-bench --help' for usage."))
        return *status;
    if (quick) warmup = std::min(warmup, 1), frames = std::min(frames, 2);
    // The figures are labelled with the threads they ran on, not those asked for.
    threads = threads_to_use("inkgrid-bench", threads, "the figures are for");
    try {
        // Before minutes of measuring, not after.
        if (!json_path.empty()) check_writable_file(json_path);
    } catch (const InputError& e) {
        std::fprintf(stderr, "inkgrid-bench: %s\n", e.what());
        return kExitBadInput;
    }

    const std::filesystem::path scenes = default_scene_dir();
    // The bunny on a floor quad, one point light: the scene tools/povray-compare.sh converts.
    const std::filesystem::path bunny = scenes / "bench-bunny.json";
    const auto bunny_scene = [bunny](int w, int h, int spp) {
        return [bunny, w, h, spp] {
            Scene s = load_scene(bunny).scene;
            s.image.width = w, s.image.height = h, s.image.spp = spp;
            return s;
        };
    };
    const std::filesystem::path scratch = std::filesystem::temp_directory_path() / "inkgrid-bench";
    std::filesystem::create_directories(scratch);

    const auto kitchen = [](int w, int h, int spp) {
        return [w, h, spp] {
            Scene s = load_default_scene().scene;
            s.image.width = w, s.image.height = h, s.image.spp = spp;
            return s;
        };
    };
    // The sweep renders the default scene as it is written, whose outlines are 2 pixels wide at
    // 480 lines and widen with the image (3.6 and 7.2 pixels at 1 and 4 MP): the same picture at
    // every size. Two more sweeps show what its figure is made of. The "2px" rows keep the lines
    // 2 pixels wide, thinner in the picture as it grows, so that the lines' share of the pixels
    // falls as the square root of their number. The "plain" rows draw neither textures nor
    // outlines, the two costs that follow the picture's detail rather than its pixel count.
    const auto kitchen_sweep = [](int w, int h, void (*change)(Scene&)) {
        return [w, h, change] {
            Scene s = load_default_scene().scene;
            s.image.width = w, s.image.height = h, s.image.spp = 1;
            change(s);
            return s;
        };
    };
    const auto as_written = [](Scene&) {};
    const auto two_pixel_lines = [](Scene& s) {
        for (Style& style : s.styles) style.outline.width_relative = false;
    };
    const auto plain = [](Scene& s) {
        for (Material& m : s.materials) m.diffuse_texture = kNoTexture;
        for (Style& style : s.styles) style.outline.enabled = false;
    };
    const auto mesh_from_obj = [&](int levels, const char* name) {
        const auto path = scratch / name;
        if (!std::filesystem::exists(path))
            bench::write_obj(bench::make_displaced_sphere(levels), path);
        return [path] { return bench::make_mesh_scene(load_obj(path).mesh, 1024, 1024, 1); };
    };

    std::vector<Workload> workloads = {
        {"kitchen 1spp", kitchen(640, 480, 1)},
        {"kitchen 4spp", kitchen(640, 480, 4)},
        {"bunny 1spp", bunny_scene(1024, 1024, 1)},
        {"bunny 4spp", bunny_scene(1024, 1024, 4)},
        {"mesh 82k (obj)", mesh_from_obj(6, "sphere-82k.obj")},
        {"mesh 1.3M (obj)", mesh_from_obj(8, "sphere-1m.obj")},
        {"mesh 5.2M (memory)",
         [] { return bench::make_mesh_scene(bench::make_displaced_sphere(9), 1024, 1024, 1); }},
        {"kitchen 0.25MP", kitchen_sweep(577, 433, as_written)},
        {"kitchen 1MP", kitchen_sweep(1155, 866, as_written)},
        {"kitchen 4MP", kitchen_sweep(2309, 1732, as_written)},
        {"kitchen 2px 0.25MP", kitchen_sweep(577, 433, two_pixel_lines)},
        {"kitchen 2px 1MP", kitchen_sweep(1155, 866, two_pixel_lines)},
        {"kitchen 2px 4MP", kitchen_sweep(2309, 1732, two_pixel_lines)},
        {"kitchen plain 0.25MP", kitchen_sweep(577, 433, plain)},
        {"kitchen plain 1MP", kitchen_sweep(1155, 866, plain)},
        {"kitchen plain 4MP", kitchen_sweep(2309, 1732, plain)},
        // A sweep of another scene: no textures or outlines, but Embree itself is not linear.
        {"bunny 0.25MP", bunny_scene(512, 512, 1)},
        {"bunny 1MP", bunny_scene(1024, 1024, 1)},
        {"bunny 4MP", bunny_scene(2048, 2048, 1)},
    };
    // The cost of each anti-aliasing, tone, texture and outline method on the kitchen at 1 MP,
    // 4 spp.
    const auto kitchen_with = [](std::function<void(Scene&)> change) {
        return [change] {
            Scene s = load_default_scene().scene;
            s.image.width = 1155, s.image.height = 866, s.image.spp = 4;
            change(s);
            return s;
        };
    };
    const auto each_style = [](auto f) {
        return [f](Scene& s) {
            for (Style& style : s.styles) f(style);
        };
    };
    const std::vector<Workload> methods = {
        {"method coverage", kitchen_with([](Scene&) {})},
        {"method paper",
         kitchen_with(each_style([](Style& st) { st.hatch.antialias = hatch::Antialias::paper; }))},
        {"method none",
         kitchen_with(each_style([](Style& st) { st.hatch.antialias = hatch::Antialias::none; }))},
        {"method smooth",
         kitchen_with(each_style([](Style& st) { st.hatch.tone = hatch::Tone::smooth; }))},
        {"method px widths", kitchen_with(each_style([](Style& st) {
             st.width_in_pixels = true;
             st.hatch.width = 1.0f;
         }))},
        {"method no outline", kitchen_with([](Scene& s) {
             for (Style& st : s.styles) st.outline.enabled = false;
         })},
        {"method phong",
         kitchen_with(each_style([](Style& st) { st.hatch.pattern = hatch::Pattern{0xff}; }))},
        {"method tex oiio", kitchen_with([](Scene& s) {
             for (Texture& t : s.textures) t.filter = TextureFilter::oiio;
         })},
        {"method tex sat", kitchen_with([](Scene& s) {
             for (Texture& t : s.textures) t.filter = TextureFilter::sat;
         })},
        {"method no tex", kitchen_with([](Scene& s) {
             for (Material& m : s.materials) m.diffuse_texture = kNoTexture;
         })},
    };
    workloads.insert(workloads.end(), methods.begin(), methods.end());
    if (quick)
        workloads = {{"kitchen 1spp", kitchen(640, 480, 1)},
                     {"bunny 1spp", bunny_scene(512, 512, 1)},
                     {"mesh 82k (obj)", mesh_from_obj(6, "sphere-82k.obj")}};
    // A user's own scenes, each a row named by its file's name; no sweeps or method rows among
    // them. A scene that does not load, or whose textures turn out unreadable as they are
    // decoded, is refused before anything is measured.
    if (!scene_files.empty()) {
        workloads.clear();
        for (const std::string& file : scene_files) {
            try {
                const Scene scene = load_scene(file).scene;
                const PreparedScene prepared(scene, threads);
            } catch (const InputError& e) {
                std::fprintf(stderr, "inkgrid-bench: %s\n", e.what());
                return kExitBadInput;
            } catch (const TextureFileError& e) {
                std::fprintf(stderr, "inkgrid-bench: %s\n", printable(e.what()).c_str());
                return kExitBadInput;
            }
            workloads.push_back({std::filesystem::path(file).filename().string(),
                                 [file] { return load_scene(file).scene; }});
        }
    }
    const bool built_in = scene_files.empty();

    const auto chosen = [&](const Workload& w) {
        const auto named = [&](const std::string& text) {
            return w.name.find(text) != std::string::npos;
        };
        return only.empty() || std::any_of(only.begin(), only.end(), named);
    };
    if (std::none_of(workloads.begin(), workloads.end(), chosen)) {
        std::string names;
        for (const Workload& w : workloads) names += (names.empty() ? "" : ", ") + w.name;
        std::fprintf(stderr,
                     "inkgrid-bench: --only: no workload%s matches; the workloads are: %s\n",
                     quick && built_in ? " of --quick" : "", names.c_str());
        return kExitBadInput;
    }

    std::printf(
        "inkgrid-bench: %d threads, %d warm-up + %d measured frames per figure, configurations in "
        "turn; ratio = renderer "
        "Mrays/s / fastest raw Embree Mrays/s on the same rays\n",
        threads, warmup, frames);
    print_header();
    nlohmann::json rows = nlohmann::json::array(), sweeps = nlohmann::json::array();
    std::vector<const Workload*> ran;
    std::vector<Result> results;
    try {
        for (const Workload& w : workloads) {
            if (!chosen(w)) continue;
            const Result r = run(w, threads, warmup, frames);
            print_row(r);
            rows.push_back(to_json(r));
            ran.push_back(&w);
            results.push_back(r);
        }
        for (const auto& [name, sizes] : find_sweeps(results)) {
            if (sizes.size() < 2 || !built_in) continue;
            const Sweep sweep = measure_sweep(name, sizes, ran, results, threads, warmup, frames);
            print_sweep(sweep);
            sweeps.push_back(to_json(sweep));
        }
        std::vector<const Workload*> method_rows;
        std::copy_if(ran.begin(), ran.end(), std::back_inserter(method_rows),
                     [&](const Workload* w) { return built_in && is_method(*w); });
        nlohmann::json methods = nullptr;
        if (method_rows.size() >= 2) {
            const MethodComparison comparison =
                measure_methods(method_rows, threads, warmup, frames);
            print_methods(comparison);
            methods = to_json(comparison);
        }
        const nlohmann::json out = {{"threads", threads},        {"warmup_rounds", warmup},
                                    {"measured_rounds", frames}, {"workloads", rows},
                                    {"sweeps", sweeps},          {"methods_in_turn", methods}};
        // A scene's file name need not be UTF-8, which JSON must: its stray bytes become U+FFFD.
        if (!json_path.empty())
            write_text_file(json_path,
                            out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) +
                                "\n");
    } catch (const std::exception& e) {
        std::fprintf(stderr, "inkgrid-bench: %s\n", e.what());
        return 1;
    }
    return 0;
}
