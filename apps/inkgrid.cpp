// The inkgrid command line: renders scene files (or the built-in kitchen) in comic-strip style.
#include "apps/byte_size.h"
#include "apps/command_line.h"
#include "apps/interrupt.h"
#include "apps/model_sheet.h"
#include "apps/pattern_chart.h"
#include "apps/progress.h"
#include "io/far_hatching.h"
#include "io/image_file.h"
#include "io/input_error.h"
#include "io/input_file.h"
#include "io/input_limits.h"
#include "io/model_scene.h"
#include "io/output_file.h"
#include "io/plain_number.h"
#include "io/printable_text.h"
#include "io/scene_loader.h"
#include "io/style_reader.h"
#include "renderer/cancelled.h"
#include "renderer/memory_budget.h"
#include "renderer/render.h"
#include "renderer/transparent.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

namespace {

using namespace inkgrid;

constexpr int kExitFailure = 1;
constexpr int kExitOutOfMemory = 3;

/// The line after an option error.
constexpr const char* kUsageHint = "Run 'inkgrid --help' or 'inkgrid SUBCOMMAND --help' for usage.";

/// What the user can change when the budget runs out, appended to its message.
constexpr const char* kMemoryAdvice =
    "raise --max-memory (default 3/4 of the memory, or of what ulimit -v leaves), or lower "
    "--width/--height, the --aov images or the meshes";
/// ... and when the system refused although the budget allowed it: --max-memory set too high
/// for the machine or its ulimit -v, or, at the default, what the budget does not count (thread
/// stacks, libraries) taking more of a tight ulimit -v than it leaves for them.
std::string system_memory_advice(bool budget_given) {
    return std::string("lower --width/--height, the --aov images or the meshes, or raise ulimit "
                       "-v") +
           (budget_given ? ", or leave --max-memory at its default so that inkgrid refuses "
                           "before allocating"
                         : "");
}

/// Whether `e` says the system refused to start a thread, as it does when a tight ulimit -v
/// leaves no room for the thread's stack: std::thread's EAGAIN, or TBB's message for a worker.
/// Tricky: TBB throws a plain std::runtime_error, known only by its text (which Embree quotes
/// in its own when a build fails so).
bool is_thread_refused(const std::exception& e) {
    if (const auto* system = dynamic_cast<const std::system_error*>(&e))
        return system->code() == std::errc::resource_unavailable_try_again;
    return std::string_view(e.what()).find("pthread_create has failed") != std::string_view::npos;
}

/// The signal that stopped a render: the conventional exit status 128 + signal.
struct Interrupted {
    int signal;
};

struct RenderArgs {
    std::string scene;
    std::string output = "inkgrid.png";
    int spp = 0, threads = 0, width = 0, height = 0;
    std::string pattern;
    std::vector<std::string> aovs;
    std::string missing_texture = "error";
    bool no_outlines = false;
    bool quiet = false;
    std::string max_memory; ///< empty: default_memory_limit()
    bool partial = false;
    bool transparent = false;
    std::string up;                 ///< empty: ModelView's default
    std::vector<std::string> views; ///< "AZIMUTH,ELEVATION" each; none: ModelView's default
    std::string smooth_angle;       ///< degrees, empty: ModelView's default
    std::string format;             ///< of the image on standard output (-o -); empty: png
    bool no_floor = false;
    bool orthographic = false;
    std::string texture_memory; ///< empty: limits::kDefaultTextureBudgetMB
    std::string save_scene;     ///< a model file's scene, written as a scene file; empty: none
};

struct AovOutput {
    Aov aov;
    std::filesystem::path path;
};

ImageKind kind_of(Aov aov) {
    switch (aov) {
    case Aov::normal:
        return ImageKind::normal;
    case Aov::depth:
        return ImageKind::depth;
    default:
        return aov_info(aov).is_color ? ImageKind::color : ImageKind::data;
    }
}

/// The output name that means standard output.
constexpr const char* kStandardOutputArg = "-";

/// Writes the render's images: the beauty (or `transparent`, its RGBA without the background) to
/// `output` and each AOV to its file. The files are replaced all together or not at all; an
/// image for standard output (-o -) goes there once they are written and before they are put
/// in place, so that a failed write there replaces none of them.
void write_outputs(const RenderArgs& args, const RenderResult& result, const Image* transparent,
                   const std::vector<AovOutput>& aovs) {
    const Image& image = transparent ? *transparent : result.beauty;
    const ImageKind kind = transparent ? ImageKind::color_alpha : ImageKind::color;
    const bool to_stdout = args.output == kStandardOutputArg;
    std::vector<ImageToWrite> files;
    if (!to_stdout) files.push_back({args.output, &image, kind});
    for (const AovOutput& a : aovs) files.push_back({a.path, result.aov(a.aov), kind_of(a.aov)});
    write_images(files, [&] {
        if (to_stdout)
            write_image_to_standard_output(args.format.empty() ? "png" : args.format, image, kind);
    });
}

std::string aov_name_list() {
    std::string names;
    for (const AovInfo& info : aov_infos())
        names += (names.empty() ? "" : ", ") + std::string(info.name);
    return names;
}

std::vector<AovOutput> parse_aov_args(const std::vector<std::string>& args) {
    std::vector<AovOutput> outputs;
    for (const std::string& arg : args) {
        const std::size_t eq = arg.find('=');
        const auto aov = eq == std::string::npos ? std::nullopt : parse_aov(arg.substr(0, eq));
        if (!aov || eq + 1 >= arg.size())
            throw InputError("--aov", arg,
                             "expected NAME=FILE with NAME one of " + aov_name_list());
        outputs.push_back({*aov, arg.substr(eq + 1)});
    }
    return outputs;
}

/// The file a path's image replaces, so that two spellings of it ("out.png", "./out.png",
/// through a linked folder, a symbolic link to it) compare equal: an image is written through a
/// link at the path (link_target()), into the file it leads to.
std::filesystem::path file_identity(const std::filesystem::path& path) {
    const std::filesystem::path absolute =
        std::filesystem::absolute(link_target(path)).lexically_normal();
    std::error_code error;
    const std::filesystem::path folder =
        std::filesystem::weakly_canonical(absolute.parent_path(), error);
    return error ? absolute : folder / absolute.filename();
}

/// Refuses two images written to one file: the second would silently replace the first. An
/// empty `output`: the image goes to standard output.
void check_outputs_distinct(const std::filesystem::path& output,
                            const std::vector<AovOutput>& aov_outputs,
                            const std::filesystem::path& scene_file) {
    std::vector<std::pair<std::filesystem::path, std::string>> seen;
    const auto add = [&](const std::filesystem::path& path, const std::string& what) {
        const std::filesystem::path identity = file_identity(path);
        for (const auto& [other, other_what] : seen)
            if (other == identity)
                throw InputError(path.string(), "",
                                 std::string("named for two ") +
                                     (path == scene_file ? "outputs, " : "images, ") + other_what +
                                     " and " + what + ": give each its own file");
        seen.emplace_back(identity, what);
    };
    if (!output.empty()) add(output, "the image (-o)");
    for (const AovOutput& a : aov_outputs)
        add(a.path, "--aov " + std::string(aov_info(a.aov).name));
    if (!scene_file.empty()) add(scene_file, "--save-scene");
}

/// Checks the outputs before rendering: each path, or standard output for -o -.
void check_outputs(const RenderArgs& args, const std::vector<AovOutput>& aovs) {
    const bool to_stdout = args.output == kStandardOutputArg;
    if (!args.format.empty() && !to_stdout)
        throw InputError("--format", args.format,
                         "applies to -o - only: a file's format follows its extension");
    if (to_stdout) {
        check_standard_output_format(args.format.empty() ? "png" : args.format, args.transparent);
        if (::fcntl(STDOUT_FILENO, F_GETFD) == -1)
            throw InputError(kStandardOutputName, "",
                             "is closed: send the image to a pipe or a file");
        if (::isatty(STDOUT_FILENO))
            throw InputError(kStandardOutputName, "",
                             "is a terminal: send the image to a pipe or a file (inkgrid render "
                             "-o - | ..., or > out.png)");
    } else {
        check_output_path(args.output, args.transparent);
    }
    for (const AovOutput& a : aovs) {
        if (a.path == kStandardOutputArg)
            throw InputError("--aov", std::string(aov_info(a.aov).name) + "=-",
                             "only the image (-o -) can go to standard output: give the AOV a "
                             "file");
        check_output_path(a.path);
    }
    if (!args.save_scene.empty()) {
        if (args.save_scene == kStandardOutputArg)
            throw InputError("--save-scene", "-", "expected a file name, such as scene.json");
        check_writable_file(args.save_scene);
    }
    check_outputs_distinct(to_stdout ? std::filesystem::path() : std::filesystem::path(args.output),
                           aovs, args.save_scene);
}

/// The command line's --up, --view, --no-floor, --orthographic and --smooth-angle, which only a
/// model file takes: a view for each --view, or the default view.
std::vector<ModelView> model_views(const RenderArgs& args, bool model) {
    if (!model && !args.save_scene.empty())
        throw InputError("--save-scene", "",
                         "applies to a model file (.obj) only: it writes the scene inkgrid makes "
                         "for the model, and a scene file is one already");
    if (!model && !args.smooth_angle.empty())
        throw InputError("--smooth-angle", "",
                         "applies to a model file (.obj) only: in a scene, give the mesh a "
                         "\"smooth_angle\"");
    if (!model && !(args.up.empty() && args.views.empty() && !args.no_floor && !args.orthographic))
        throw InputError(!args.up.empty()      ? "--up"
                         : !args.views.empty() ? "--view"
                         : args.no_floor       ? "--no-floor"
                                               : "--orthographic",
                         "",
                         "applies to a model file (.obj) only: a scene places its own camera and "
                         "objects");
    ModelView view;
    view.floor = !args.no_floor;
    view.orthographic = args.orthographic;
    if (!args.up.empty()) {
        view.up = args.up;
        if (const auto problem = model_view_problem(view))
            throw InputError("--up", args.up, *problem);
    }
    if (!args.smooth_angle.empty()) {
        const auto degrees = plain_number(args.smooth_angle);
        if (!degrees)
            throw InputError("--smooth-angle", args.smooth_angle,
                             "expected a number of degrees from 0 to 180, such as 60");
        view.smooth_angle_degrees = *degrees;
        if (const auto problem = model_view_problem(view))
            throw InputError("--smooth-angle", args.smooth_angle, *problem);
    }
    std::vector<ModelView> views;
    for (const std::string& text : args.views) {
        const std::size_t comma = text.find(',');
        const auto azimuth =
            comma == std::string::npos ? std::nullopt : plain_number(text.substr(0, comma));
        const auto elevation =
            comma == std::string::npos ? std::nullopt : plain_number(text.substr(comma + 1));
        if (!azimuth || !elevation)
            throw InputError("--view", text,
                             "expected AZIMUTH,ELEVATION in degrees, such as 30,20");
        views.push_back(view);
        views.back().azimuth_degrees = *azimuth, views.back().elevation_degrees = *elevation;
        if (const auto problem = model_view_problem(views.back()))
            throw InputError("--view", text, *problem);
    }
    if (views.empty()) views.push_back(view);
    if (views.size() > 1 && !args.save_scene.empty())
        throw InputError("--save-scene", "",
                         "takes one --view: a scene file has one camera, and this sheet has " +
                             std::to_string(views.size()));
    return views;
}

/// Applies the command line's overrides to a loaded scene. For a model file (`model`), --pattern
/// draws the model in it and leaves the floor its lines: the floor is the picture's setting, not
/// the subject.
void apply_overrides(Scene& scene, const RenderArgs& args, bool model) {
    ImageSettings& image = scene.image;
    const double aspect = double(image.width) / double(image.height);
    if (args.width > 0 && args.height > 0) {
        image.width = args.width, image.height = args.height;
    } else if (args.width > 0) { // one side given: keep the scene's aspect ratio
        image.width = args.width;
        image.height = std::max(1, int(std::lround(args.width / aspect)));
    } else if (args.height > 0) {
        image.height = args.height;
        image.width = std::max(1, int(std::lround(args.height * aspect)));
    }
    if (args.spp > 0) image.spp = args.spp;
    if (args.width > 0 || args.height > 0 || args.spp > 0)
        if (const auto problem = image_settings_problem(image)) {
            // Only the sample limit is the samples' doing.
            const bool samples = problem->find("spp") != std::string::npos;
            throw InputError("--width/--height/--spp", "",
                             *problem + (samples ? ": lower --spp, --width or --height"
                                                 : ": lower --width or --height"));
        }
    if (!args.pattern.empty()) {
        const auto pattern = hatch::parse_pattern(args.pattern);
        if (!pattern)
            throw InputError("--pattern", args.pattern,
                             "not a pattern: give 8 characters of 0 and 1 or one of " +
                                 pattern_name_list());
        if (model)
            scene.styles.at(scene.objects.front().style).hatch.pattern = *pattern;
        else
            for (Style& style : scene.styles) style.hatch.pattern = *pattern;
    }
    if (args.no_outlines)
        for (Style& style : scene.styles) style.outline.enabled = false;
}

/// What the render made and how fast; `views` > 1 for a model sheet.
std::string summary_line(const Scene& scene, const RenderStats& stats, std::size_t views) {
    const int threads = stats.threads;
    const double rays = double(stats.primary_rays + stats.shadow_rays + stats.probe_rays);
    const double seconds = stats.render_seconds;
    const std::string size =
        std::to_string(scene.image.width) + "x" + std::to_string(scene.image.height);
    const std::string picture = views == 1 ? size
                                           : std::to_string(scene.image.width * int(views)) + "x" +
                                                 std::to_string(scene.image.height) + " (" +
                                                 std::to_string(views) + " views of " + size + ")";
    char line[320];
    std::snprintf(line, sizeof line, "%s, %d spp, %d thread%s: %.2f s, %.2f M rays, %.1f Mrays/s",
                  picture.c_str(), scene.image.spp, threads, threads == 1 ? "" : "s", seconds,
                  rays * 1e-6, seconds > 0 ? rays * 1e-6 / seconds : 0.0);
    return line;
}

std::uint64_t memory_limit(const std::string& text) {
    if (text.empty()) return default_memory_limit();
    const auto bytes = parse_byte_size(text);
    if (!bytes)
        throw InputError("--max-memory", text,
                         "expected a size such as 2G, 512M or 1500000000 (bytes)");
    return *bytes;
}

/// --texture-memory in whole megabytes, as the loader counts its budget.
std::size_t texture_budget_mb(const std::string& text) {
    if (text.empty()) return limits::kDefaultTextureBudgetMB;
    const auto bytes = parse_byte_size(text);
    const std::uint64_t megabyte = std::uint64_t(1) << 20;
    if (!bytes || *bytes < megabyte)
        throw InputError("--texture-memory", text,
                         "expected a size from 1M to 8E, such as 4G or 512M");
    return std::size_t(*bytes / megabyte);
}

/// How messages name the scene the command line gives.
std::string scene_name(const RenderArgs& args) {
    return args.scene.empty()  ? kDefaultSceneName
           : args.scene == "-" ? kStandardInputName
                               : args.scene;
}

int run_render(const RenderArgs& args, const InterruptHandler& interrupt) {
    MemoryBudget memory(memory_limit(args.max_memory));
    LoadOptions load_options;
    load_options.texture_budget_mb = texture_budget_mb(args.texture_memory);
    load_options.missing_texture =
        args.missing_texture == "magenta" ? MissingTexture::magenta : MissingTexture::error;
    const bool model = !args.scene.empty() && args.scene != "-" && is_model_file(args.scene);
    const std::vector<ModelView> views = model_views(args, model);
    const ModelView& view = views.front();
    LoadedScene loaded = args.scene.empty()  ? load_default_scene(load_options)
                         : args.scene == "-" ? load_scene_from_standard_input(load_options)
                         : model             ? load_model_scene(args.scene, load_options, view)
                                             : load_scene(args.scene, load_options);
    if (interrupt.signal()) throw Interrupted{interrupt.signal()};
    for (const std::string& warning : loaded.warnings)
        std::fprintf(stderr, "inkgrid: warning: %s\n", warning.c_str());
    Scene& scene = loaded.scene;
    apply_overrides(scene, args, model);
    if (model) frame_model(scene, view); // for the picture's shape, if --width/--height changed it
    const bool sheet = views.size() > 1;
    if (sheet && std::size_t(scene.image.width) * views.size() > std::size_t(limits::kMaxImageSide))
        throw InputError("--view", "",
                         std::to_string(views.size()) + " views of " +
                             std::to_string(scene.image.width) +
                             " pixels make a sheet wider than " +
                             std::to_string(limits::kMaxImageSide) + ": lower --width");
    // After --pattern, which may leave no lines to break up; a model is moved to the origin.
    if (!model)
        if (const auto far = far_hatching_warning(scene))
            std::fprintf(stderr, "inkgrid: warning: %s: %s\n", printable(scene_name(args)).c_str(),
                         printable(*far).c_str());

    // What messages call the image's destination.
    const std::string output =
        args.output == kStandardOutputArg ? kStandardOutputName : args.output;
    const std::vector<AovOutput> aov_outputs = parse_aov_args(args.aovs);
    check_outputs(args, aov_outputs);
    // A reader that closes the pipe early makes the write fail with EPIPE, which is reported,
    // rather than kill the process before it can say so.
    if (args.output == kStandardOutputArg) std::signal(SIGPIPE, SIG_IGN);

    threads_to_use("inkgrid", args.threads, "the render uses");

    // Before the render, so that a render that fails or is stopped leaves the scene to edit.
    if (!args.save_scene.empty())
        write_text_file(args.save_scene,
                        model_scene_text(args.scene, view, scene, args.save_scene));

    // The meshes are loaded already; what they take counts against the budget all the same.
    const MemoryReservation meshes(&memory, scene_mesh_bytes(scene), "the scene's meshes");

    RenderProgress progress;
    RenderOptions options;
    options.threads = args.threads;
    options.progress = &progress;
    options.cancel = &interrupt.flag();
    options.memory = &memory;
    for (const AovOutput& a : aov_outputs) options.aovs.push_back(a.aov);
    // The transparent image is made from the beauty and the alpha AOV, rendered for it if the
    // user did not ask for it; it is reserved before rendering, so that it cannot fail after.
    if (args.transparent && std::ranges::find(options.aovs, Aov::alpha) == options.aovs.end())
        options.aovs.push_back(Aov::alpha);
    const std::size_t rgba_bytes = args.transparent
                                       ? std::size_t(scene.image.width) * views.size() *
                                             std::size_t(scene.image.height) * 4 * sizeof(float)
                                       : 0;
    MemoryReservation rgba_memory(&memory, rgba_bytes, "the transparent image");
    const MemoryReservation sheet_memory(
        &memory, sheet ? model_sheet_bytes(scene, views.size(), options) : 0, "the model sheet");

    ProgressPrinter printer(progress, args.quiet);
    RenderResult result;
    try {
        result = sheet ? render_model_sheet(scene, views, options,
                                            [&](std::size_t panel) {
                                                progress.tiles_done = 0;
                                                printer.begin_part(panel, views.size());
                                            })
                       : render(scene, options);
    } catch (const RenderCancelled&) {
        throw Interrupted{interrupt.signal()};
    }
    printer.stop();
    if (const std::size_t n = result.stats.dropped_triangles)
        std::fprintf(stderr,
                     "inkgrid: warning: Embree ignores %zu triangle%s (zero area in world space "
                     "after the objects' transforms, or out of range)\n",
                     n, n == 1 ? "" : "s");

    Image transparent;
    if (args.transparent)
        transparent = transparent_image(result.beauty, *result.aov(Aov::alpha), scene.background);
    const Image* rgba = args.transparent ? &transparent : nullptr;

    if (!result.complete) {
        // Without --partial nothing is written: a file under the output name would pass for a
        // finished render.
        if (args.partial) {
            write_outputs(args, result, rgba, aov_outputs);
            std::fprintf(stderr, "inkgrid: interrupted by %s: the finished tiles are in %s\n",
                         signal_name(interrupt.signal()), printable(output).c_str());
            return 128 + interrupt.signal();
        }
        throw Interrupted{interrupt.signal()};
    }

    write_outputs(args, result, rgba, aov_outputs);
    // Where the image went: from another folder, 'inkgrid.sh render' writes it to that one.
    const std::size_t n = aov_outputs.size();
    std::string also =
        n == 0 ? "" : " and " + std::to_string(n) + " AOV image" + (n == 1 ? "" : "s");
    if (!args.save_scene.empty()) also += ", and the scene " + printable(args.save_scene);
    std::fprintf(stderr, "%s; wrote %s%s\n",
                 summary_line(scene, result.stats, views.size()).c_str(), printable(output).c_str(),
                 also.c_str());
    return 0;
}

struct PatternsArgs {
    std::string output = "patterns.png";
    int threads = 0, cell = 96;
    bool quiet = false;
};

int run_patterns(const PatternsArgs& args, const InterruptHandler& interrupt) {
    const std::filesystem::path output = args.output;
    check_output_path(output);
    const int threads = threads_to_use("inkgrid", args.threads, "the render uses");

    RenderProgress progress;
    PatternChartOptions options;
    options.cell = args.cell;
    options.threads = args.threads;
    options.progress = &progress;
    options.cancel = &interrupt.flag();

    const auto start = std::chrono::steady_clock::now();
    ProgressPrinter printer(progress, args.quiet);
    Image chart;
    try {
        chart = render_pattern_chart(options);
    } catch (const RenderCancelled&) {
        throw Interrupted{interrupt.signal()};
    }
    printer.stop();
    write_image(output, chart, ImageKind::color);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr, "256 patterns in %dx%d cells, %dx%d, %d thread%s: %.2f s; wrote %s\n",
                 args.cell, int(std::lround(args.cell * 0.75)), chart.width, chart.height, threads,
                 threads == 1 ? "" : "s", seconds, printable(output.string()).c_str());
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"inkgrid: comic-strip rendering (after Peter Hall) with a procedural slab grid"};
    app.set_version_flag("--version", std::string("inkgrid ") + INKGRID_VERSION);
    app.require_subcommand(1);

    // An empty word is a script's unset variable, not a request for the default.
    const auto not_empty = [](std::string advice) {
        return CLI::Validator(
            [advice](std::string& value) { return value.empty() ? advice : std::string(); }, "");
    };

    RenderArgs args;
    CLI::App* render_cmd = app.add_subcommand(
        "render", "Render a scene file, a model (.obj) or the built-in kitchen to an image");
    render_cmd
        ->add_option("scene", args.scene,
                     "Scene JSON file, a model (.obj) to render alone, framed on a floor, or - "
                     "for a scene on standard input (default: the built-in kitchen scene)")
        ->check(not_empty("an empty file name: give a scene file, or none for the built-in "
                          "kitchen"));
    render_cmd
        ->add_option("-o,--output", args.output,
                     "Output image: .png, .jpg, .tif or .exr, or - for standard output")
        ->capture_default_str();
    render_cmd
        ->add_option("--format", args.format,
                     "Format of the image on standard output (-o -): png (default), jpg or exr")
        ->check(not_empty("an empty value: give png, jpg or exr, or leave the option out"));
    render_cmd->add_option("--spp", args.spp, "Samples per pixel (overrides the scene)")
        ->check(CLI::Range(1, limits::kMaxSpp));
    render_cmd->add_option("--threads", args.threads, "Render threads (default: all cores)")
        ->check(CLI::Range(1, 1024));
    render_cmd
        ->add_option("--width", args.width,
                     "Image width in pixels (keeps the aspect ratio if alone)")
        ->check(CLI::Range(1, limits::kMaxImageSide));
    render_cmd
        ->add_option("--height", args.height,
                     "Image height in pixels (keeps the aspect ratio if alone)")
        ->check(CLI::Range(1, limits::kMaxImageSide));
    render_cmd
        ->add_option("--pattern", args.pattern,
                     "Pattern for every object (for a model file, the model alone): 8 "
                     "characters of 0/1 or one of " +
                         pattern_name_list())
        ->check(not_empty("an empty value: give 8 characters of 0 and 1 or a pattern's name"));
    // One value an occurrence: a scene file after "--aov ink=FILE" is the scene, not an AOV.
    render_cmd
        ->add_option("--aov", args.aovs, "Extra image NAME=FILE, NAME one of " + aov_name_list())
        ->allow_extra_args(false);
    render_cmd
        ->add_option("--missing-texture", args.missing_texture,
                     "A texture file that does not exist: 'error' stops, 'magenta' warns and "
                     "draws its material magenta")
        ->check(CLI::IsMember({"error", "magenta"}))
        ->capture_default_str();
    render_cmd->add_flag("--no-outlines", args.no_outlines,
                         "Draw no ink outlines, whatever the scene says");
    render_cmd->add_flag("-q,--quiet", args.quiet, "No progress output (the summary line stays)");
    render_cmd
        ->add_option("--max-memory", args.max_memory,
                     "Memory the render may use, e.g. 2G or 512M (default: 3/4 of the "
                     "memory, " +
                         format_bytes(default_memory_limit()) + " here)")
        ->check(not_empty("an empty value: give a size such as 2G or 512M, or leave the option "
                          "out"));
    render_cmd
        ->add_option("--texture-memory", args.texture_memory,
                     "Memory the scene's textures may take, decoded with their MIP levels, e.g. "
                     "4G (default " +
                         std::to_string(limits::kDefaultTextureBudgetMB) + "M)")
        ->check(not_empty("an empty value: give a size such as 4G, or leave the option out"));
    render_cmd
        ->add_option("--up", args.up,
                     "A model's axis that points up: y (default), z, x, -y, -z or -x")
        ->check(not_empty("an empty value: give y, z, x, -y, -z or -x, or leave the option out"));
    render_cmd
        ->add_option("--view", args.views,
                     "Where the camera looks at a model from: AZIMUTH,ELEVATION in degrees, "
                     "round from its front towards the viewer's right (+x) and above it "
                     "(default 30,20); given more than once, a sheet of the views side by side, "
                     "at one scale")
        ->allow_extra_args(false)
        ->check(not_empty("an empty value: give AZIMUTH,ELEVATION such as 30,20, or leave the "
                          "option out"));
    render_cmd->add_flag("--no-floor", args.no_floor,
                         "Draw a model alone on the background, without the floor under it");
    render_cmd->add_flag("--orthographic", args.orthographic,
                         "See a model with parallel rays, as in a technical drawing");
    render_cmd
        ->add_option(
            "--smooth-angle", args.smooth_angle,
            "For a model without normals: facets meeting at more than this many "
            "degrees are shaded and inked as a crease, gentler edges smooth; 0 is faceted, "
            "180 smooth everywhere (default " +
                std::to_string(int(kDefaultSmoothAngle)) + ")")
        ->check(not_empty("an empty value: give a number of degrees such as 60, or leave the "
                          "option out"));
    render_cmd->add_flag("--transparent", args.transparent,
                         "Write the image with an alpha channel and without the scene's "
                         "background, for compositing (.png, .tif or .exr)");
    render_cmd
        ->add_option("--save-scene", args.save_scene,
                     "For a model file: also write the scene drawn as a scene file, to edit and "
                     "render again (the same image)")
        ->check(not_empty("an empty value: give a file name such as scene.json"));
    render_cmd->add_flag("--partial", args.partial,
                         "When interrupted (SIGINT, SIGTERM), write the finished tiles to the "
                         "output anyway (unfinished ones black, or transparent with "
                         "--transparent)");

    PatternsArgs patterns_args;
    CLI::App* patterns_cmd = app.add_subcommand(
        "patterns", "Render a small scene in all 256 patterns as a labelled 16x16 chart");
    patterns_cmd
        ->add_option("-o,--output", patterns_args.output, "Output image: .png, .jpg, .tif or .exr")
        ->capture_default_str();
    patterns_cmd
        ->add_option("--threads", patterns_args.threads, "Render threads (default: all cores)")
        ->check(CLI::Range(1, 1024));
    patterns_cmd
        ->add_option("--cell", patterns_args.cell,
                     "Width of one cell's picture in pixels (its height is 3/4 of it)")
        ->check(CLI::Range(kChartMinCell, kChartMaxCell))
        ->capture_default_str();
    patterns_cmd->add_flag("-q,--quiet", patterns_args.quiet,
                           "No progress output (the summary line stays)");

    // CLI11 would say only "A subcommand is required" to 'inkgrid scene.json' or a misspelling.
    if (argc > 1 && argv[1][0] != '-' && argv[1] != render_cmd->get_name() &&
        argv[1] != patterns_cmd->get_name()) {
        const InputError error(argv[1], "",
                               "not a command: give render or patterns ('inkgrid render " +
                                   std::string(argv[1]) + "' renders a scene file)");
        std::fprintf(stderr, "inkgrid: %s\n%s\n", error.what(), kUsageHint);
        return kExitBadInput;
    }
    if (const auto status = parse_command_line(app, argc, argv, "inkgrid", kUsageHint))
        return *status;

    const InterruptHandler interrupt;
    try {
        if (patterns_cmd->parsed()) return run_patterns(patterns_args, interrupt);
        return run_render(args, interrupt);
    } catch (const Interrupted& e) {
        std::fprintf(stderr, "inkgrid: interrupted by %s: no image written%s\n",
                     signal_name(e.signal),
                     patterns_cmd->parsed() ? ""
                     : args.partial         ? " (it came before the render had begun)"
                                            : " (--partial writes the finished tiles)");
        return 128 + e.signal;
    } catch (const WriteError& e) {
        std::fprintf(stderr, "inkgrid: %s\n", e.what());
        return kExitFailure;
    } catch (const InputError& e) {
        std::fprintf(stderr, "inkgrid: %s\n", e.what());
        return kExitBadInput;
    } catch (const TextureFileError& e) {
        std::fprintf(stderr, "inkgrid: %s\n", printable(e.what()).c_str());
        return kExitBadInput;
    } catch (const MemoryLimitError& e) {
        std::fprintf(stderr, "inkgrid: out of memory: %s: %s\n", e.what(),
                     e.by_system() ? system_memory_advice(!args.max_memory.empty()).c_str()
                                   : kMemoryAdvice);
        return kExitOutOfMemory;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "inkgrid: out of memory: the system refused an allocation: %s\n",
                     system_memory_advice(!args.max_memory.empty()).c_str());
        return kExitOutOfMemory;
    } catch (const std::exception& e) {
        if (is_thread_refused(e)) {
            std::fprintf(stderr, "inkgrid: out of memory: the system refused a thread (%s): %s\n",
                         e.what(), system_memory_advice(!args.max_memory.empty()).c_str());
            return kExitOutOfMemory;
        }
        std::fprintf(stderr, "inkgrid: error: %s\n", e.what());
        return kExitFailure;
    }
}
