// Text files written whole or not at all.
#include "io/input_error.h"
#include "io/output_file.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

#include "input_error_of.h"
#include "scratch_dir.h"

using namespace inkgrid;
using Catch::Matchers::Contains;

namespace {
const test::ScratchDir scratch("inkgrid-test-output");

std::string read_all(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

/// No temporary file is left in the scratch folder.
void check_no_temporary() {
    for (const auto& entry : std::filesystem::directory_iterator(scratch.path()))
        CHECK_THAT(entry.path().filename().string(), !Contains(".tmp"));
}
} // namespace

TEST_CASE("text files are written and replaced whole", "[output]") {
    const auto path = scratch.path() / "figures.json";
    write_text_file(path, "first\n");
    CHECK(read_all(path) == "first\n");
    const std::string second(100000, 'x');
    write_text_file(path, second);
    CHECK(read_all(path) == second);
    check_no_temporary();
}

TEST_CASE("a text file that cannot be written leaves what was there", "[output][error]") {
    const auto missing = scratch.path() / "nowhere" / "out.json";
    CHECK_THAT(test::input_error_of([&] { write_text_file(missing, "x"); }),
               Contains(missing.string() + ": cannot write"));
    CHECK_FALSE(std::filesystem::exists(missing));
    // A folder in the way: the temporary is written, the rename over the folder fails.
    const auto folder = scratch.path() / "taken";
    std::filesystem::create_directories(folder / "inside");
    CHECK_THAT(test::input_error_of([&] { write_text_file(folder, "x"); }),
               Contains(folder.string() + ": cannot write"));
    CHECK(std::filesystem::is_directory(folder / "inside"));
    check_no_temporary();
}

TEST_CASE("output paths are checked before the work", "[output][error]") {
    CHECK_NOTHROW(check_writable_file(scratch.path() / "new.json"));
    CHECK_THAT(test::input_error_of([&] { check_writable_file(scratch.path()); }),
               Contains("it is a folder, not a file name"));
    CHECK_THAT(test::input_error_of([&] { check_writable_file(scratch.path() / "no" / "f.txt"); }),
               Contains("does not exist"));
    CHECK_THAT(test::input_error_of([&] { check_writable_file(""); }), Contains("no file name"));
}
