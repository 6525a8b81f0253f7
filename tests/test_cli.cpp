// The inkgrid command as a user runs it: exit codes, one-line messages, files written or not.
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include <sys/wait.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <catch2/catch.hpp>

#include "run_inkgrid.h"

using Catch::Matchers::Contains;
using Catch::Matchers::Matches;

namespace {

const std::filesystem::path kSource = INKGRID_SOURCE_DIR;

using inkgrid::test::Run;

Run run(const std::string& args) {
    const Run r = inkgrid::test::run_inkgrid(args);
    REQUIRE(r.started);
    return r;
}

std::filesystem::path scratch(const std::string& name) {
    const auto dir = std::filesystem::temp_directory_path() / "inkgrid-test-cli";
    std::filesystem::create_directories(dir);
    return dir / name;
}

std::filesystem::path write_file(const std::string& name, const std::string& text) {
    const auto path = scratch(name);
    std::ofstream(path) << text;
    return path;
}

std::string read_file(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

std::size_t line_count(const std::string& s) {
    std::size_t n = 0;
    for (char c : s) n += c == '\n';
    return n;
}

} // namespace

TEST_CASE("inkgrid --version and --help", "[cli]") {
    const Run version = run("--version");
    CHECK(version.status == 0);
    CHECK_THAT(version.err, Contains("inkgrid 0."));
    const Run help = run("render --help");
    CHECK(help.status == 0);
    CHECK_THAT(help.err, Contains("--spp") && Contains("--aov") && Contains("crosshatch"));
    CHECK(run("").status == 2); // a subcommand is required
}

TEST_CASE("render the built-in scene with AOVs and a summary line", "[cli]") {
    const auto out = scratch("default.png"), ink = scratch("ink.png"), depth = scratch("depth.exr");
    std::filesystem::remove(out);
    const Run r = run("render -o " + out.string() +
                      " --width 96 --spp 1 --threads 2 --quiet --aov ink=" + ink.string() +
                      " --aov depth=" + depth.string());
    INFO(r.err);
    CHECK(r.status == 0);
    CHECK(std::filesystem::exists(out));
    CHECK(std::filesystem::exists(ink));
    CHECK(std::filesystem::exists(depth));
    // --width alone keeps the 4:3 aspect; the summary is the one line printed with --quiet.
    CHECK_THAT(r.err,
               Matches("96x72, 1 spp, 2 threads: [0-9.]+ s, [0-9.]+ M rays, [0-9.]+ Mrays/s; "
                       "wrote " +
                       out.string() + " and 2 AOV images\n"));
}

TEST_CASE("a --threads beyond what runs at once warns, and the summary gives the threads used",
          "[cli]") {
    const auto out = scratch("many-threads.png");
    std::filesystem::remove(out);
    const Run r = run("render -o " + out.string() + " --width 32 --spp 1 --threads 1000 -q");
    INFO(r.err);
    CHECK(r.status == 0);
    CHECK(std::filesystem::exists(out));
    CHECK_THAT(r.err, Matches("inkgrid: warning: --threads 1000: this machine runs ([0-9]+) at "
                              "once, so the render uses \\1\n"
                              "32x24, 1 spp, \\1 threads?: [0-9.]+ s, [^\n]+\n"));
    CHECK_THAT(r.err, !Contains("TBB"));
}

TEST_CASE("progress on a pipe: a line per quarter passed after the first second, then the "
          "summary",
          "[cli]") {
    const auto out = scratch("progress.png");
    // About 2 s at 2 threads on the machine of docs/benchmarks.md.
    const Run slow = run("render -o " + out.string() + " --spp 128 --threads 2");
    INFO(slow.err);
    CHECK(slow.status == 0);
    const std::string line = "rendering (25|50|75)%, elapsed [0-9.]+ s, ETA [0-9.]+ s\n";
    CHECK_THAT(slow.err, Matches("(" + line + "){0,3}640x480, 128 spp, 2 threads: .*\n"));
    // A render that lasts well past its first second has passed a quarter by then (a machine
    // fast enough to finish sooner prints the summary alone, which the pattern allows).
    const std::size_t took = slow.err.find("2 threads: ");
    REQUIRE(took != std::string::npos);
    if (std::stod(slow.err.substr(took + 11)) > 1.5) CHECK_THAT(slow.err, Contains("rendering "));
    // Each quarter at most once, in order.
    std::size_t at = 0;
    int last = 0;
    while ((at = slow.err.find("rendering ", at)) != std::string::npos) {
        const int percent = std::stoi(slow.err.substr(at + 10));
        CHECK(percent > last);
        last = percent;
        ++at;
    }
    // A render shorter than a second prints the summary alone, quiet or not.
    const Run fast = run("render -o " + out.string() + " --width 96 --spp 1");
    INFO(fast.err);
    CHECK(fast.status == 0);
    CHECK(line_count(fast.err) == 1);
}

TEST_CASE("render a scene file with a pattern override", "[cli]") {
    const auto out = scratch("example.png");
    const Run r = run((kSource / "assets/scenes/example.json").string() + " -o " + out.string() +
                      " --width 80 --spp 1 --pattern halftone -q");
    CHECK(r.status == 2); // "render" is missing: the scene is not a subcommand
    const Run ok = run("render " + (kSource / "assets/scenes/example.json").string() + " -o " +
                       out.string() + " --width 80 --spp 1 --pattern halftone -q");
    INFO(ok.err);
    CHECK(ok.status == 0);
    CHECK(std::filesystem::exists(out));
}

TEST_CASE("a scene after an option that may repeat is the scene, not another value", "[cli]") {
    const auto out = scratch("after-aov.png"), ink = scratch("after-aov-ink.exr");
    std::filesystem::remove(out);
    const std::string example = (kSource / "assets/scenes/example.json").string();
    const Run r = run("render --aov ink=" + ink.string() + " " + example + " -o " + out.string() +
                      " --width 80 --spp 1 -q");
    INFO(r.err);
    CHECK(r.status == 0);
    CHECK(std::filesystem::exists(out));
    CHECK(std::filesystem::exists(ink));
    const std::string bunny = (kSource / "assets/models/bunny.obj").string();
    const Run v =
        run("render --view 10,20 " + bunny + " -o " + out.string() + " --width 80 --spp 1 -q");
    INFO(v.err);
    CHECK(v.status == 0);
    CHECK_THAT(v.err, Contains("80x60, 1 spp"));
}

TEST_CASE("the kitchen's outlines, and --no-outlines", "[cli][outline]") {
    // Each run writes its own file: OpenImageIO caches images by name.
    const auto ink_of = [](const std::string& extra, const std::string& name) {
        const auto out = scratch("outlined.png"), outline = scratch(name);
        std::filesystem::remove(outline);
        const Run r = run("render -o " + out.string() +
                          " --width 128 --spp 1 -q --aov outline=" + outline.string() + extra);
        INFO(r.err);
        REQUIRE(r.status == 0);
        const OIIO::ImageBuf image(outline.string());
        const auto stats = OIIO::ImageBufAlgo::computePixelStats(image);
        REQUIRE(stats.avg.size() == 1);
        return stats.avg[0];
    };
    CHECK(ink_of("", "outline-on.exr") > 0.005f); // the built-in scene draws outlines
    CHECK(ink_of(" --no-outlines", "outline-off.exr") == 0.0f);
}

TEST_CASE("bad input: exit status 2, one line naming the file and the problem, no output",
          "[cli][error]") {
    struct Case {
        std::string scene_text; ///< empty: use `args` alone
        std::string args;
        std::string message;
    };
    const auto obj_nan = write_file("nan.obj", "v 0 0 0\nv 1 0 0\nv 0 1 nan\nf 1 2 3\n");
    const auto obj_bad = write_file("broken.obj", "v 0 0 0\nv 1 0 0\nf 1 2 7\n");
    const std::string bunny = (kSource / "assets/models/bunny.obj").string();
    const auto twice = scratch("twice.png");
    const std::vector<Case> cases = {
        {"{ \"objects\": [ ", "", "malformed JSON"},
        {R"({"objects": [], "lights": [{"type": "point", "positon": [0, 1, 0]}]})", "",
         "/lights/0: missing required field \"position\" (unknown key \"positon\" is a typo for "
         "it?)"},
        {R"({"objects": [{"type": "sphere", "radius": "big"}]})", "",
         "/objects/0/radius: expected a number, got a string"},
        {R"({"objects": [{"type": "sphere", "radius": -2}]})", "", "/objects/0/radius"},
        {R"({"objects": [{"type": "mesh", "file": "missing.obj"}]})", "",
         "missing.obj: no such file"},
        {R"({"objects": [{"type": "mesh", "file": "nan.obj"}]})", "",
         "nan.obj: line 3: vertex coordinate \"nan\" is not finite"},
        {"", "render --view 30,20", "--view: applies to a model file (.obj) only"},
        {"", "render --no-floor", "--no-floor: applies to a model file (.obj) only"},
        {"", "render --orthographic", "--orthographic: applies to a model file (.obj) only"},
        {"", "render " + obj_bad.string() + " --view 30,-10",
         "--view: 30,-10: a negative elevation puts the camera under the floor"},
        {"", "render " + obj_bad.string() + " --view 30",
         "--view: 30: expected AZIMUTH,ELEVATION in degrees, such as 30,20"},
        {"", "render " + obj_bad.string() + " --view 0,90",
         "--view: 0,90: the elevation must be from -89 to 89 degrees"},
        {"", "render " + obj_bad.string() + " --up w",
         "--up: w: unknown up axis \"w\" (expected y, z, x, -y, -z or -x)"},
        {"", "render --save-scene s.json",
         "--save-scene: applies to a model file (.obj) only: it writes the scene inkgrid makes"},
        {"", "render " + bunny + " --save-scene -", "--save-scene: -: expected a file name"},
        {"", "render " + bunny + " --save-scene /no/such/folder/s.json",
         "folder /no/such/folder does not exist"},
        {"", "render " + bunny + " -o " + twice.string() + " --save-scene " + twice.string(),
         "named for two outputs, the image (-o) and --save-scene: give each its own file"},
        {R"({"objects": [{"type": "mesh", "file": "broken.obj"}]})", "",
         "broken.obj: line 3: face refers to vertex 7"},
        {R"({"objects": [], "image": {"width": 99999999}})", "", "/image/width"},
        {"", "render /no/such/scene.json", "/no/such/scene.json: no such file"},
        {"", "render --pattern 0101", "--pattern: 0101: not a pattern"},
        {"", "render --aov shiny=x.png", "--aov: shiny=x.png: expected NAME=FILE"},
        {"", "render --spp 0", "--spp"},
        {"", "render --width 100000", "--width"},
        {"", "render --bogus", "--bogus"},
        {"", "rendr", "rendr: not a command: give render or patterns"},
        {"", "scene.json",
         "scene.json: not a command: give render or patterns ('inkgrid render "
         "scene.json' renders a scene file)"},
        {"", "render -o out.webpx", "unsupported image format"},
        {"", "render -o /no/such/folder/out.png", "folder /no/such/folder does not exist"},
        // A model given alone is checked as a scene's mesh is.
        {"", "render " + obj_bad.string(), "broken.obj: line 3: face refers to vertex 7"},
        {"", "render " + obj_nan.string(),
         "nan.obj: line 3: vertex coordinate \"nan\" is not finite"},
    };
    for (std::size_t i = 0; i < cases.size(); ++i) {
        const Case& c = cases[i];
        const auto out = scratch("error-" + std::to_string(i) + ".png");
        std::filesystem::remove(out);
        std::string args = c.args;
        if (!c.scene_text.empty()) {
            const auto scene = write_file("error-" + std::to_string(i) + ".json", c.scene_text);
            args = "render " + scene.string() + " -o " + out.string();
        }
        const Run r = run(args + " --quiet");
        INFO("inkgrid " << args << "\n" << r.err);
        CHECK(r.status == 2);
        CHECK_THAT(r.err, Contains(c.message));
        CHECK_THAT(r.err, Contains("inkgrid: "));
        CHECK_FALSE(std::filesystem::exists(out));
        if (!c.scene_text.empty()) {
            CHECK(line_count(r.err) == 1);
            CHECK_THAT(r.err, Contains("error-" + std::to_string(i) + ".json") || Contains(".obj"));
        }
    }
}

TEST_CASE("render MODEL.obj renders the model alone, framed on a floor", "[cli][model]") {
    const auto out = scratch("model.png");
    std::filesystem::remove(out);
    const Run r = run("render " + (kSource / "assets/models/bunny.obj").string() + " -o " +
                      out.string() + " --width 80 --spp 1 -q");
    INFO(r.err);
    CHECK(r.status == 0);
    CHECK_THAT(r.err, Matches("80x60, 1 spp, [^\n]+; wrote [^\n]+model.png\n"));
    const OIIO::ImageBuf image(out.string());
    CHECK(image.spec().width == 80);
    // Something dark is drawn (outlines, hatching), not only the paper (0.97 in sRGB).
    const auto stats = OIIO::ImageBufAlgo::computePixelStats(image);
    REQUIRE(stats.min.size() == 3);
    CHECK(stats.min[0] < 0.6f);
    // Without the floor, and transparent: a cut-out, clear around the model, opaque in it.
    const auto cut = scratch("cut-out.png");
    const Run c = run("render " + (kSource / "assets/models/bunny.obj").string() + " -o " +
                      cut.string() + " --width 80 --spp 1 -q --no-floor --transparent");
    INFO(c.err);
    CHECK(c.status == 0);
    const auto alpha = OIIO::ImageBufAlgo::computePixelStats(OIIO::ImageBuf(cut.string()));
    REQUIRE(alpha.min.size() == 4);
    CHECK(alpha.min[3] == 0.0f);
    CHECK(alpha.max[3] == 1.0f);
}

TEST_CASE("a model's --save-scene writes its scene, which renders to the same file",
          "[cli][model]") {
    const auto drawn = scratch("saved-model.png"), again = scratch("saved-again.png");
    const auto scene = scratch("saved-model.json");
    std::filesystem::remove(scene);
    const std::string options = " --width 90 --spp 1 --view 120,30 --pattern lines-uv -q";
    const Run r = run("render " + (kSource / "assets/models/suzanne.obj").string() + options +
                      " -o " + drawn.string() + " --save-scene " + scene.string());
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK_THAT(r.err, Matches("90x68, 1 spp, [^\n]+; wrote [^\n]+saved-model.png, and the "
                              "scene [^\n]+saved-model.json\n"));
    const Run s = run("render " + scene.string() + " -q -o " + again.string());
    INFO(s.err);
    REQUIRE(s.status == 0);
    CHECK_THAT(s.err, Matches("90x68, 1 spp, [^\n]+; wrote [^\n]+saved-again.png\n"));
    const auto bytes = [](const std::filesystem::path& path) {
        std::ifstream in(path, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), {});
    };
    CHECK(bytes(drawn).size() > 1000);
    CHECK(bytes(drawn) == bytes(again)); // PNG writes the same pixels the same way
    // A scene to edit: what the command line changed is in it.
    const std::string text = bytes(scene);
    CHECK_THAT(text, Contains(R"("width": 90)"));
    CHECK_THAT(text, Contains(R"("pattern": "00111111")"));
    CHECK_THAT(text, Contains(R"("fit": true)"));
}

TEST_CASE("a model file's --view given more than once draws a sheet, its panels side by side",
          "[cli][model]") {
    const std::string bunny = (kSource / "assets/models/bunny.obj").string();
    const auto single = scratch("sheet-single.png"), sheet = scratch("sheet.png");
    const auto depth = scratch("sheet-depth.exr");
    REQUIRE(run("render " + bunny + " --view 30,20 --width 80 --spp 1 -q -o " + single.string())
                .status == 0);
    // Two views the same: the same framing as alone, so each panel is the single render.
    const Run r = run("render " + bunny + " --view 30,20 --view 30,20 --width 80 --spp 1 -q -o " +
                      sheet.string() + " --aov depth=" + depth.string());
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK_THAT(r.err, Matches("160x60 \\(2 views of 80x60\\), 1 spp, [^\n]+; wrote [^\n]+sheet.png "
                              "and 1 AOV image\n"));
    const OIIO::ImageBuf one(single.string()), both(sheet.string()), far(depth.string());
    REQUIRE(both.spec().width == 160);
    REQUIRE(both.spec().height == 60);
    CHECK(far.spec().width == 160);
    for (const int x0 : {0, 80}) {
        const auto panel = OIIO::ImageBufAlgo::cut(both, OIIO::ROI(x0, x0 + 80, 0, 60));
        const auto diff = OIIO::ImageBufAlgo::compare(panel, one, 0.0f, 0.0f);
        CHECK(diff.nfail == 0);
        CHECK(diff.maxerror == 0.0);
    }
    // What a sheet cannot be.
    const Run saved = run("render " + bunny + " --view 0,0 --view 90,0 -q -o " + sheet.string() +
                          " --save-scene " + scratch("sheet.json").string());
    CHECK(saved.status == 2);
    CHECK_THAT(saved.err, Contains("--save-scene: takes one --view: a scene file has one camera, "
                                   "and this sheet has 2"));
    const Run wide =
        run("render " + bunny + " --view 0,0 --view 90,0 --width 9000 -q -o " + sheet.string());
    CHECK(wide.status == 2);
    CHECK_THAT(
        wide.err,
        Contains("--view: 2 views of 9000 pixels make a sheet wider than 16384: lower --width"));
}

TEST_CASE("the parser's messages for common option mistakes are plain", "[cli][error]") {
    const struct {
        std::string args, message;
    } cases[] = {
        {"render -q --spp", "inkgrid: --spp: needs a value\n"},
        {"render --spp 0", "inkgrid: --spp: 0: expected a whole number from 1 to 4096\n"},
        {"render -o a.png -o b.png", "inkgrid: --output: given 2 times: give it once\n"},
        {"render --missing-texture grey",
         "inkgrid: --missing-texture: grey: expected error or magenta\n"},
        {"render --bogus=3 --other", "inkgrid: --bogus: unknown option\n"},
        {"render a.json b.json c.json", "inkgrid: b.json: one argument too many\n"},
        {"", "inkgrid: give a command: render or patterns\n"},
        {"render --width", "inkgrid: --width: needs a value\n"},
    };
    for (const auto& c : cases) {
        const Run r = run(c.args);
        INFO(c.args << "\n" << r.err);
        CHECK(r.status == 2);
        CHECK(r.err.starts_with(c.message));
        CHECK_THAT(r.err, Contains("for usage."));
    }
}

TEST_CASE("a model file's pattern draws the model and leaves the floor its lines", "[cli][model]") {
    const std::string bunny = (kSource / "assets/models/bunny.obj").string();
    const auto mask = scratch("pattern-mask.png"), ink = scratch("pattern-ink.exr");
    // The model's pixels: the same camera without the floor, transparent around the model.
    REQUIRE(run("render " + bunny + " --width 80 --spp 1 -q --no-floor --transparent -o " +
                mask.string())
                .status == 0);
    const Run r = run("render " + bunny + " --width 80 --spp 1 -q --pattern phong -o " +
                      scratch("pattern.png").string() + " --aov ink=" + ink.string());
    INFO(r.err);
    REQUIRE(r.status == 0);
    const OIIO::ImageBuf coverage(mask.string()), drawn(ink.string());
    int model = 0, model_inked = 0, floor = 0, floor_inked = 0;
    for (int y = 0; y < 60; ++y)
        for (int x = 0; x < 80; ++x) {
            float a[4], i[1];
            coverage.getpixel(x, y, a, 4);
            drawn.getpixel(x, y, i, 1);
            if (a[3] == 1.0f) model++, model_inked += i[0] == 1.0f;
            if (a[3] == 0.0f && y > 40) floor++, floor_inked += i[0] == 1.0f; // under the horizon
        }
    CHECK(model > 200);
    CHECK(model_inked == model); // "phong": every sample in the lit colour
    CHECK(floor > 1000);
    CHECK(floor_inked < floor / 2); // the floor's lines, with paper between them
}

TEST_CASE("a scene read from standard input renders as from its file", "[cli]") {
    const auto dir = scratch("stdin");
    std::filesystem::create_directories(dir);
    write_file("stdin/tri.obj", "v -1 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const auto scene = write_file("stdin/scene.json", R"({"objects": [{"type": "sphere"},
        {"type": "mesh", "file": "tri.obj"}]})");
    const auto from_file = dir / "from-file.png", piped = dir / "piped.png";
    REQUIRE(run("render " + scene.string() + " --width 48 --spp 1 -q -o " + from_file.string())
                .status == 0);
    // Relative paths in it are relative to the current folder: here the scene's own.
    const Run r =
        inkgrid::test::run_program("cd " + dir.string() + " && cat scene.json | " + INKGRID_EXE,
                                   "render - --width 48 --spp 1 -q -o piped.png");
    INFO(r.err);
    CHECK(r.status == 0);
    CHECK(read_file(piped) == read_file(from_file));
    const Run bad = inkgrid::test::run_program("echo '{\"objects\": [' | " INKGRID_EXE,
                                               "render - -q -o " + (dir / "bad.png").string());
    INFO(bad.err);
    CHECK(bad.status == 2);
    CHECK_THAT(bad.err, Contains("inkgrid: <stdin>: line 2, column 1: malformed JSON"));
    CHECK(line_count(bad.err) == 1);
    CHECK_FALSE(std::filesystem::exists(dir / "bad.png"));
    std::filesystem::remove_all(dir);
}

TEST_CASE("render --transparent writes RGBA without the background, and JPEG is refused",
          "[cli][transparent]") {
    const auto dir = scratch("transparent");
    std::filesystem::create_directories(dir);
    const auto scene = write_file("transparent/scene.json", R"({
        "background": [0.2, 0.5, 0.9], "outline": { "width": 2, "units": "pixels" },
        "objects": [{"type": "sphere"}]})");
    const std::string render = "render " + scene.string() + " --width 64 -q ";
    const auto opaque = dir / "opaque.exr", rgba = dir / "rgba.exr", alpha = dir / "alpha.exr";
    REQUIRE(run(render + "-o " + opaque.string()).status == 0);
    // Asking for the alpha AOV as well renders it once, for both.
    const Run r =
        run(render + "--transparent -o " + rgba.string() + " --aov alpha=" + alpha.string());
    INFO(r.err);
    REQUIRE(r.status == 0);
    const OIIO::ImageBuf image(opaque.string()), transparent(rgba.string()), mask(alpha.string());
    REQUIRE(transparent.spec().nchannels == 4);
    REQUIRE(transparent.spec().channel_name(3) == "A");
    // Over the scene's background it is the opaque render (to half-float precision), and its
    // alpha is the AOV's.
    OIIO::ImageBuf sky(
        OIIO::ImageSpec(image.spec().width, image.spec().height, 4, OIIO::TypeDesc::FLOAT));
    OIIO::ImageBufAlgo::fill(sky, {0.2f, 0.5f, 0.9f, 1.0f});
    const OIIO::ImageBuf over = OIIO::ImageBufAlgo::over(transparent, sky);
    const auto colour = OIIO::ImageBufAlgo::compare(
        OIIO::ImageBufAlgo::channels(over, 3, {0, 1, 2}), image, 2e-3f, 2e-3f);
    CHECK(colour.maxerror < 2e-3);
    const auto coverage = OIIO::ImageBufAlgo::compare(
        OIIO::ImageBufAlgo::channels(transparent, 1, {3}), mask, 1e-3f, 1e-3f);
    CHECK(coverage.maxerror < 1e-3);
    float corner[4];
    transparent.getpixel(0, 0, corner);
    CHECK(corner[3] == 0.0f);
    CHECK(corner[2] == 0.0f); // the sky's blue is gone

    // PNG and TIFF have the alpha channel too; JPEG cannot, and nothing is rendered.
    for (const char* name : {"rgba.png", "rgba.tif"}) {
        const Run ok = run(render + "--transparent -o " + (dir / name).string());
        INFO(ok.err);
        CHECK(ok.status == 0);
        CHECK(OIIO::ImageBuf((dir / name).string()).spec().nchannels == 4);
    }
    const auto jpg = dir / "rgba.jpg";
    const Run refused = run(render + "--transparent -o " + jpg.string());
    CHECK(refused.status == 2);
    CHECK(refused.err == "inkgrid: " + jpg.string() +
                             ": JPEG has no alpha channel: write a transparent image as .png, "
                             ".tif or .exr\n");
    CHECK_FALSE(std::filesystem::exists(jpg));
    std::filesystem::remove_all(dir);
}

TEST_CASE("render -o - writes the image to standard output for a pipe", "[cli][stdout]") {
    const auto dir = scratch("stdout");
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const std::string render = std::string(INKGRID_EXE) + " render --width 64 --spp 1 -q ";
    const auto shell = [&](const std::string& command) {
        const int raw = std::system(("cd " + dir.string() + " && " + command).c_str());
        return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    };
    // Byte for byte the PNG the same render writes to a file; the summary names <stdout>.
    REQUIRE(shell(render + "-o file.png") == 0);
    CHECK(shell(render + "-o - 2> err.txt | cat > piped.png") == 0);
    CHECK(read_file(dir / "piped.png") == read_file(dir / "file.png"));
    CHECK_THAT(read_file(dir / "err.txt"), Matches("64x48, [^\n]+; wrote <stdout>\n"));
    // --format picks another; the AOVs still go to their files.
    CHECK(shell(render + "-o - --format exr --aov depth=d.exr > piped.exr 2> err.txt") == 0);
    const OIIO::ImageBuf exr((dir / "piped.exr").string());
    CHECK(exr.spec().width == 64);
    CHECK(std::string(exr.file_format_name()) == "openexr");
    CHECK(std::filesystem::exists(dir / "d.exr"));
    // A reader that stops early (the PNG, some 400 KB, is more than the pipe holds): one line,
    // status 1.
    CHECK(shell("{ " + std::string(INKGRID_EXE) +
                " render --width 1024 --spp 1 -q -o - 2> err.txt; echo $? > status.txt; } | "
                "head -c 10 > /dev/null") == 0);
    CHECK(read_file(dir / "status.txt") == "1\n");
    CHECK(read_file(dir / "err.txt") == "inkgrid: <stdout>: cannot write: Broken pipe\n");
    // Refused before rendering: TIFF, JPEG with alpha, an AOV to standard output, --format with
    // a file, and a terminal.
    const std::vector<std::pair<std::string, std::string>> refused = {
        {"-o - --format tif", "inkgrid: <stdout>: TIFF cannot be written to standard output"},
        {"-o - --format jpg --transparent", "inkgrid: <stdout> (jpg): JPEG has no alpha channel"},
        {"-o - --format gif", "inkgrid: <stdout>: unsupported image format \"gif\""},
        {"-o - --aov depth=-", "inkgrid: --aov: depth=-: only the image (-o -) can go to "
                               "standard output"},
        {"-o x.png --format jpg",
         "inkgrid: --format: jpg: applies to -o - only: a file's format follows its extension"},
    };
    for (const auto& [args, message] : refused) {
        INFO(args);
        CHECK(shell(render + args + " > out.bin 2> err.txt") == 2);
        CHECK_THAT(read_file(dir / "err.txt"), Contains(message));
        CHECK(line_count(read_file(dir / "err.txt")) == 1);
        CHECK(std::filesystem::file_size(dir / "out.bin") == 0);
    }
    CHECK(shell(render + "-o - >&- 2> err.txt") == 2);
    CHECK(read_file(dir / "err.txt") ==
          "inkgrid: <stdout>: is closed: send the image to a pipe or a file\n");
    if (shell("command -v script > /dev/null") == 0) {
        CHECK(shell("script -qec '" + render + "-o -' /dev/null > tty.txt") == 2);
        CHECK_THAT(read_file(dir / "tty.txt"), Contains("<stdout>: is a terminal"));
    }
    std::filesystem::remove_all(dir);
}

TEST_CASE("render --texture-memory sets the textures' budget", "[cli][texture]") {
    const auto dir = scratch("texture-memory");
    std::filesystem::create_directories(dir);
    // 600 x 600 RGB: about 3.7 MB of MIP levels, 1.3 MB of two levels in float while they are
    // built, and 1 MB of the file's bytes, rounded up.
    OIIO::ImageBuf texture(OIIO::ImageSpec(600, 600, 3, OIIO::TypeDesc::UINT8));
    OIIO::ImageBufAlgo::fill(texture, {0.2f, 0.6f, 0.3f});
    REQUIRE(texture.write((dir / "green.png").string()));
    const auto scene = write_file("texture-memory/scene.json", R"({
        "materials": { "m": { "diffuse_texture": "green.png" } },
        "objects": [{"type": "sphere", "material": "m"}]})");
    const std::string render =
        "render " + scene.string() + " --width 32 --spp 1 -q -o " + (dir / "out.png").string();
    const Run small = run(render + " --texture-memory 4M");
    CHECK(small.status == 2);
    CHECK_THAT(small.err, Contains("green.png: 600 x 600 x 3 channels needs 7 MB, more than the "
                                   "texture budget of 4 MB (inkgrid render --texture-memory "
                                   "raises it)"));
    CHECK(line_count(small.err) == 1);
    const Run enough = run(render + " --texture-memory 16M");
    INFO(enough.err);
    CHECK(enough.status == 0);
    const Run bad = run(render + " --texture-memory 100K");
    CHECK(bad.status == 2);
    CHECK_THAT(bad.err, Contains("--texture-memory: 100K: expected a size from 1M to 8E"));
    std::filesystem::remove_all(dir);
}

TEST_CASE("the far-from-origin warning follows --pattern, and -o - keeps the AOVs it fails with",
          "[cli][stdout]") {
    const auto far = write_file("far.json", R"({
        "styles": { "s": { "pattern": "crosshatch", "gap": 0.1, "width": 0.04 } },
        "default_style": "s", "camera": { "position": [1e6, 1, 4], "look_at": [1e6, 0.5, 0] },
        "objects": [{"name": "ball", "type": "sphere", "center": [1e6, 0.5, 0]}]})");
    const std::string render =
        "render " + far.string() + " --width 32 --spp 1 -q -o " + scratch("far.png").string();
    const Run lined = run(render);
    CHECK(lined.status == 0);
    CHECK_THAT(lined.err, Contains("inkgrid: warning: " + far.string() +
                                   ": object \"ball\" reaches 1e+06 units from the origin"));
    const Run flat = run(render + " --pattern flat");
    CHECK(flat.status == 0);
    CHECK_THAT(flat.err, !Contains("warning"));

    // A failed write to standard output replaces no file (a full disk: /dev/full).
    if (!std::filesystem::exists("/dev/full")) return;
    const auto aov = scratch("kept-ink.png");
    std::ofstream(aov) << "old";
    const int raw = std::system((std::string(INKGRID_EXE) + " render --width 32 --spp 1 -q -o - " +
                                 "--aov ink=" + aov.string() + " > /dev/full 2> /dev/null")
                                    .c_str());
    CHECK(WEXITSTATUS(raw) == 1);
    CHECK(read_file(aov) == "old");
}

TEST_CASE("two images named for one file are refused before rendering", "[cli][error]") {
    const auto dir = scratch("clash");
    std::filesystem::create_directories(dir);
    const auto linked = scratch("clash-link");
    std::filesystem::remove(linked);
    std::filesystem::create_directory_symlink(dir, linked);
    const auto one = dir / "one.png", other = dir / "other.png";
    struct Case {
        std::string args, message;
    };
    const std::vector<Case> cases = {
        {"-o " + one.string() + " --aov ink=" + one.string(),
         one.string() + ": named for two images, the image (-o) and --aov ink"},
        {"-o " + other.string() + " --aov ink=" + one.string() +
             " --aov depth=" + (dir / "." / "one.png").string(),
         "named for two images, --aov ink and --aov depth"},
        {"-o " + (linked / "one.png").string() + " --aov normal=" + one.string(),
         "named for two images, the image (-o) and --aov normal"},
    };
    for (const Case& c : cases) {
        std::filesystem::remove(one);
        std::filesystem::remove(other);
        const Run r = run("render --width 32 --spp 1 -q " + c.args);
        INFO("inkgrid render " << c.args << "\n" << r.err);
        CHECK(r.status == 2);
        CHECK_THAT(r.err, Contains("inkgrid: ") && Contains(c.message) &&
                              Contains("give each its own file"));
        CHECK(line_count(r.err) == 1);
        CHECK_FALSE(std::filesystem::exists(one));
        CHECK_FALSE(std::filesystem::exists(other));
    }
    // A symbolic link is written through, as the shell's > writes through it: a link to a file
    // another image goes to clashes with it, and a link given alone stays a link.
    std::filesystem::remove(one);
    std::filesystem::remove(other);
    std::filesystem::create_symlink("other.png", dir / "to-other.png");
    const Run clash = run("render --width 32 --spp 1 -q -o " + (dir / "to-other.png").string() +
                          " --aov depth=" + other.string());
    CHECK(clash.status == 2);
    CHECK_THAT(clash.err, Contains("named for two images, the image (-o) and --aov depth"));
    // One AOV into two files is two images: no clash.
    const Run twice =
        run("render --width 32 --spp 1 -q -o " + (dir / "to-other.png").string() +
            " --aov depth=" + one.string() + " --aov depth=" + (dir / "two.png").string());
    INFO(twice.err);
    CHECK(twice.status == 0);
    CHECK(std::filesystem::exists(one));
    CHECK(std::filesystem::is_regular_file(std::filesystem::symlink_status(other)));
    CHECK(std::filesystem::is_symlink(dir / "to-other.png"));
    CHECK(std::filesystem::read_symlink(dir / "to-other.png") == "other.png");
    // A loop of links is refused, naming the path given.
    std::filesystem::create_symlink("loop-b.png", dir / "loop-a.png");
    std::filesystem::create_symlink("loop-a.png", dir / "loop-b.png");
    const Run loop = run("render --width 32 --spp 1 -q -o " + (dir / "loop-a.png").string());
    CHECK(loop.status == 2);
    CHECK_THAT(loop.err, Contains("loop-a.png: cannot write: Too many levels of symbolic links"));
    std::filesystem::remove_all(dir);
    std::filesystem::remove(linked);
}

TEST_CASE("an unwritable output leaves the good file that was there", "[cli][error]") {
    const auto dir = scratch("readonly");
    std::filesystem::create_directories(dir);
    const auto good = dir / "good.png";
    REQUIRE(run("render -o " + good.string() + " --width 32 --spp 1 -q").status == 0);
    const auto size = std::filesystem::file_size(good);
    // A scene that fails to load must not touch the output.
    const auto bad = write_file("fails.json", R"({"objects": [{"type": "cone"}]})");
    CHECK(run("render " + bad.string() + " -o " + good.string()).status == 2);
    CHECK(std::filesystem::file_size(good) == size);
}

TEST_CASE("a write that fails after the render keeps every file that was there, exit 1",
          "[cli][error]") {
    const auto dir = scratch("full");
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const auto beauty = dir / "b.jpg", depth = dir / "d.exr";
    const std::string outputs = " -o " + beauty.string() + " --aov depth=" + depth.string();
    REQUIRE(run("render --width 32 --spp 1 -q" + outputs).status == 0);
    const std::string old_beauty = read_file(beauty), old_depth = read_file(depth);
    // A file size limit stands in for a full disk: at 320x240 the JPEG (about 40 KB) fits under
    // it and the depth EXR (about 300 KB) does not. (200 blocks: 100 KB in dash, 200 KB in bash.)
    const Run r = inkgrid::test::run_program("trap '' XFSZ; ulimit -f 200; " INKGRID_EXE,
                                             "render --width 320 --spp 1 -q" + outputs);
    INFO(r.err);
    CHECK(r.status == 1);
    CHECK_THAT(r.err, Contains("inkgrid: " + depth.string() + ": cannot write: File too large"));
    CHECK(line_count(r.err) == 1);
    CHECK(read_file(beauty) == old_beauty);
    CHECK(read_file(depth) == old_depth);
    for (const auto& entry : std::filesystem::directory_iterator(dir))
        CHECK_THAT(entry.path().filename().string(), !Contains(".tmp"));
    std::filesystem::remove_all(dir);
}

TEST_CASE("inkgrid patterns writes the 16x16 chart; bad options exit 2", "[cli][patterns]") {
    const auto out = scratch("chart.png");
    std::filesystem::remove(out);
    const Run ok = run("patterns -o " + out.string() + " --cell 48 --threads 2 -q");
    INFO(ok.err);
    REQUIRE(ok.status == 0);
    REQUIRE(std::filesystem::exists(out));
    for (const std::string& bad :
         {std::string("patterns --cell 5 -o ") + scratch("c1.png").string(),
          "patterns -o " + scratch("c2.webpx").string(),
          std::string("patterns -o /no/such/folder/chart.png")}) {
        const Run r = run(bad);
        INFO("inkgrid " << bad << "\n" << r.err);
        CHECK(r.status == 2);
        CHECK_THAT(r.err, Contains("inkgrid: "));
    }
    CHECK_FALSE(std::filesystem::exists(scratch("c1.png")));
}
