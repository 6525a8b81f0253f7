// The bad-input corpus (tests/bad/cases.txt) through the real inkgrid binary: for every case the
// exit status, the message fragment, a message of one line, and no output file.
#include <algorithm>
#include <array>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include <sys/stat.h>
#include <sys/wait.h>

#include <catch2/catch.hpp>

#include "run_inkgrid.h"

using Catch::Matchers::Contains;

namespace {

const std::filesystem::path kBad = std::filesystem::path(INKGRID_SOURCE_DIR) / "tests/bad";

struct Case {
    int line = 0; ///< in cases.txt, for messages
    int status = 0;
    std::string args;
    std::string fragment;
};

std::string trim(const std::string& s) {
    const std::size_t begin = s.find_first_not_of(' ');
    const std::size_t end = s.find_last_not_of(' ');
    return begin == std::string::npos ? std::string() : s.substr(begin, end - begin + 1);
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
    for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
        s.replace(at, from.size(), to);
    return s;
}

/// The cases of the manifest, with {bad} and {gen} replaced.
std::vector<Case> read_cases(const std::filesystem::path& gen) {
    std::ifstream in(kBad / "cases.txt");
    REQUIRE(in);
    std::vector<Case> cases;
    int number = 0;
    for (std::string line; std::getline(in, line);) {
        ++number;
        if (line.empty() || line[0] == '#') continue;
        const std::size_t bar1 = line.find(" | ");
        const std::size_t bar2 = bar1 == std::string::npos ? bar1 : line.find(" | ", bar1 + 3);
        INFO("cases.txt line " << number << ": " << line);
        REQUIRE(bar2 != std::string::npos);
        Case c;
        c.line = number;
        c.status = std::stoi(line.substr(0, bar1));
        c.args = trim(line.substr(bar1 + 3, bar2 - bar1 - 3));
        c.fragment = line.substr(bar2 + 3);
        for (std::string* s : {&c.args, &c.fragment}) {
            *s = replace_all(*s, "{bad}", kBad.string());
            *s = replace_all(*s, "{gen}", gen.string());
        }
        cases.push_back(c);
    }
    return cases;
}

void write_file(const std::filesystem::path& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

/// The inputs too large for git, or that git cannot hold.
std::filesystem::path write_generated_inputs() {
    const auto gen = std::filesystem::temp_directory_path() / "inkgrid-test-bad" / "gen";
    std::filesystem::remove_all(gen);
    std::filesystem::create_directories(gen);
    // 200000 nested arrays: nlohmann-json parses them, then overflows the stack copying them.
    write_file(gen / "deep-array.json", std::string(200000, '[') + std::string(200000, ']'));
    // One face of 5000 corners: quadratic to triangulate by ear clipping.
    std::string face = "f";
    std::string vertices;
    for (int i = 1; i <= 5000; ++i) {
        // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "v " + std::string.
        vertices.append("v ").append(std::to_string(i % 71)).append(" ");
        vertices.append(std::to_string(i % 13)).append(" 0\n");
        face.append(" ").append(std::to_string(i));
    }
    write_file(gen / "huge-face.obj", vertices + face + "\n");
    write_file(gen / "huge-face.json",
               R"({"objects": [{"type": "mesh", "file": "huge-face.obj"}]})");
    // A symbolic link to itself, and a FIFO (reading one blocks until a writer comes: forever).
    std::filesystem::create_symlink("loop.obj", gen / "loop.obj");
    write_file(gen / "mesh-loop.json", R"({"objects": [{"type": "mesh", "file": "loop.obj"}]})");
    REQUIRE(::mkfifo((gen / "fifo.json").c_str(), 0600) == 0);
    return gen;
}

using inkgrid::test::Run;

// `timeout`: a case that hangs (a FIFO read, a quadratic loop) fails instead of stalling.
Run run(const std::string& args) {
    return inkgrid::test::run_inkgrid(args, 60);
}

/// Lines of the message that are not CLI11's usage hint after an option error.
std::vector<std::string> message_lines(const std::string& err) {
    std::vector<std::string> lines;
    std::size_t start = 0;
    while (start < err.size()) {
        std::size_t end = err.find('\n', start);
        if (end == std::string::npos) end = err.size();
        const std::string line = err.substr(start, end - start);
        if (line.rfind("Run 'inkgrid --help'", 0) != 0) lines.push_back(line);
        start = end + 1;
    }
    return lines;
}

} // namespace

TEST_CASE("bad-input corpus: exit status, one-line message naming the place, no output",
          "[cli][bad]") {
    const auto gen = write_generated_inputs();
    const std::vector<Case> cases = read_cases(gen);
    REQUIRE(cases.size() >= 40);
    const auto out_dir = std::filesystem::temp_directory_path() / "inkgrid-test-bad" / "out";
    std::filesystem::remove_all(out_dir);
    std::filesystem::create_directories(out_dir);
    const auto output_of = [&](const Case& c) {
        return out_dir / ("case-" + std::to_string(c.line) + ".png");
    };
    const auto command_of = [&](const Case& c) {
        return c.args.rfind("render", 0) == 0 ? c.args + " -o " + output_of(c).string() + " --quiet"
                                              : c.args;
    };

    // Each run is mostly the dynamic loader binding OpenImageIO's libraries: run them side by
    // side.
    const unsigned workers = std::max(2u, std::min(4u, std::thread::hardware_concurrency()));
    std::vector<Run> runs(cases.size());
    std::vector<std::future<void>> pool;
    std::atomic<std::size_t> next{0};
    for (unsigned w = 0; w < workers; ++w)
        pool.push_back(std::async(std::launch::async, [&] {
            for (std::size_t i = next++; i < cases.size(); i = next++)
                runs[i] = run(command_of(cases[i]));
        }));
    for (auto& f : pool) f.get();

    for (std::size_t i = 0; i < cases.size(); ++i) {
        const Case& c = cases[i];
        const Run& r = runs[i];
        INFO("cases.txt line " << c.line << ": inkgrid " << command_of(c) << "\n" << r.err);
        CHECK(r.status == c.status);
        CHECK_THAT(r.err, Contains(c.fragment));
        if (c.status == 0) {
            CHECK(std::filesystem::exists(output_of(c)));
            continue;
        }
        const std::vector<std::string> lines = message_lines(r.err);
        CHECK(lines.size() == 1);
        CHECK(r.err.rfind("inkgrid: ", 0) == 0);
        CHECK_FALSE(std::filesystem::exists(output_of(c)));
    }
    // Nor a temporary file left behind by a failed write.
    for (const auto& entry : std::filesystem::directory_iterator(out_dir))
        CHECK_THAT(entry.path().filename().string(), !Contains(".tmp"));
}

TEST_CASE("every file of the corpus is used by a case", "[cli][bad]") {
    std::ifstream manifest(kBad / "cases.txt");
    std::string uses((std::istreambuf_iterator<char>(manifest)), std::istreambuf_iterator<char>());
    // A file may be used through another: a scene names its OBJ, an OBJ its MTL.
    for (const auto& entry : std::filesystem::recursive_directory_iterator(kBad))
        if (entry.is_regular_file() && entry.path().filename() != "make-binary-cases.py") {
            std::ifstream in(entry.path(), std::ios::binary);
            uses.append((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        }
    for (const auto& entry : std::filesystem::directory_iterator(kBad)) {
        const std::string name = entry.path().filename().string();
        if (name == "cases.txt" || name == "make-binary-cases.py" || name == ".gitattributes")
            continue;
        INFO(name);
        CHECK_THAT(uses, Contains(name));
    }
}
