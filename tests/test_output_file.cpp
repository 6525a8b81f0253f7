// Text files written whole or not at all.
#include "io/input_error.h"
#include "io/output_file.h"

#include <filesystem>
#include <fstream>
#include <span>
#include <sstream>
#include <string>

#include <sys/stat.h>
#include <unistd.h>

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
    for (const auto& entry : std::filesystem::directory_iterator(scratch.path())) {
        CHECK_THAT(entry.path().filename().string(), !Contains(".tmp"));
        CHECK_THAT(entry.path().filename().string(), !Contains(".old"));
    }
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
    const auto file = scratch.path() / "plain.txt";
    write_text_file(file, "x");
    CHECK_THAT(test::input_error_of([&] { check_writable_file(file / "out.png"); }),
               Contains("cannot write: " + file.string() + " is a file, not a folder"));
    CHECK_THAT(test::input_error_of([&] { check_writable_file(file / "sub" / "out.png"); }),
               Contains("cannot write: a part of " + (file / "sub").string() + " is not a folder"));
}

TEST_CASE("a symbolic link given as the file is written through and stays a link", "[output]") {
    const auto folder = scratch.path() / "linked";
    std::filesystem::create_directories(folder / "real");
    write_text_file(folder / "real" / "out.txt", "old");
    // Relative to the link's folder, through two links.
    std::filesystem::create_symlink("real/out.txt", folder / "first.txt");
    std::filesystem::create_symlink(folder / "first.txt", scratch.path() / "second.txt");
    CHECK(link_target(scratch.path() / "second.txt") == folder / "real" / "out.txt");
    CHECK(link_target(folder / "real" / "out.txt") == folder / "real" / "out.txt");
    CHECK(link_target(folder / "new.txt") == folder / "new.txt");
    CHECK_NOTHROW(check_writable_file(scratch.path() / "second.txt"));
    write_text_file(scratch.path() / "second.txt", "new");
    CHECK(read_all(folder / "real" / "out.txt") == "new");
    CHECK(std::filesystem::is_symlink(folder / "first.txt"));
    CHECK(std::filesystem::is_symlink(scratch.path() / "second.txt"));
    for (const auto& entry : std::filesystem::directory_iterator(folder / "real"))
        CHECK_THAT(entry.path().filename().string(), !Contains(".tmp"));
    // A link to a file not there yet (as `>` does, the file is made), and one into a missing
    // folder, named by the path given.
    std::filesystem::create_symlink("real/made.txt", folder / "dangling.txt");
    write_text_file(folder / "dangling.txt", "made");
    CHECK(read_all(folder / "real" / "made.txt") == "made");
    std::filesystem::create_symlink("gone/x.txt", folder / "nowhere.txt");
    CHECK_THAT(test::input_error_of([&] { check_writable_file(folder / "nowhere.txt"); }),
               Contains((folder / "nowhere.txt").string() + ": cannot write: folder " +
                        (folder / "gone").string() + " does not exist"));
    std::filesystem::create_symlink("loop.txt", folder / "loop.txt");
    CHECK_THAT(test::input_error_of([&] { write_text_file(folder / "loop.txt", "x"); }),
               Contains("loop.txt: cannot write: Too many levels of symbolic links"));
    std::filesystem::remove_all(folder);
    std::filesystem::remove(scratch.path() / "second.txt");
}

TEST_CASE("another user's link in a shared folder is not followed", "[output][error]") {
    // Making a link another user's takes root (lchown); the CI runs the tests as root.
    if (::geteuid() != 0) {
        WARN("not root: another user's link cannot be made here");
        return;
    }
    const auto shared = scratch.path() / "shared";
    std::filesystem::create_directories(shared);
    REQUIRE(::chmod(shared.c_str(), 01777) == 0); // as /tmp
    write_text_file(scratch.path() / "victim.txt", "mine");
    const auto planted = shared / "out.txt";
    std::filesystem::create_symlink(scratch.path() / "victim.txt", planted);
    REQUIRE(::lchown(planted.c_str(), 65534, 65534) == 0);
    const std::string refused = "out.txt is another user's symbolic link in a shared folder";
    CHECK_THAT(test::input_error_of([&] { check_writable_file(planted); }), Contains(refused));
    CHECK_THAT(test::input_error_of([&] { write_text_file(planted, "x"); }), Contains(refused));
    CHECK(read_all(scratch.path() / "victim.txt") == "mine");
    // One's own link there is followed; so is another user's in a folder of theirs.
    REQUIRE(::lchown(planted.c_str(), 0, 0) == 0);
    write_text_file(planted, "new");
    CHECK(read_all(scratch.path() / "victim.txt") == "new");
    REQUIRE(::lchown(planted.c_str(), 65534, 65534) == 0);
    REQUIRE(::chmod(shared.c_str(), 0755) == 0);
    CHECK_NOTHROW(check_writable_file(planted));
    std::filesystem::remove_all(shared);
}

TEST_CASE("files written together replace what was there all together", "[output]") {
    const FileBatch::Swap swap = GENERATE(FileBatch::Swap::where_possible, FileBatch::Swap::never);
    INFO("swap " << int(swap));
    const auto a = scratch.path() / "together-a.txt", b = scratch.path() / "together-b.txt";
    std::filesystem::remove(b);
    write_text_file(a, "old a");
    {
        FileBatch batch(swap);
        batch.add(a, std::span(reinterpret_cast<const unsigned char*>("new a"), 5));
        batch.add(b, std::span(reinterpret_cast<const unsigned char*>("new b"), 5));
        CHECK(read_all(a) == "old a"); // nothing moves before commit()
        CHECK_FALSE(std::filesystem::exists(b));
        batch.commit();
    }
    CHECK(read_all(a) == "new a");
    CHECK(read_all(b) == "new b");
    check_no_temporary();
}

TEST_CASE("a batch whose last file cannot be moved into place puts the first back",
          "[output][error]") {
    const FileBatch::Swap swap = GENERATE(FileBatch::Swap::where_possible, FileBatch::Swap::never);
    INFO("swap " << int(swap));
    const auto a = scratch.path() / "undo-a.txt", b = scratch.path() / "undo-b.txt",
               c = scratch.path() / "undo-c.txt";
    std::filesystem::remove_all(b);
    std::filesystem::remove(c);
    write_text_file(a, "old a");
    // The old file itself comes back, not a copy: a hard link to it elsewhere still shares it.
    const auto other_name = scratch.path() / "undo-a-link.txt";
    std::filesystem::remove(other_name);
    std::filesystem::create_hard_link(a, other_name);
    FileBatch batch(swap);
    batch.add(a, std::span(reinterpret_cast<const unsigned char*>("new a"), 5));
    batch.add(c, std::span(reinterpret_cast<const unsigned char*>("new c"), 5));
    batch.add(b, std::span(reinterpret_cast<const unsigned char*>("new b"), 5));
    // A folder appears where b goes after the checks: the move fails after a and c are moved.
    std::filesystem::create_directories(b / "inside");
    CHECK_THAT(test::input_error_of([&] { batch.commit(); }),
               Contains(b.string() + ": cannot write: Is a directory"));
    CHECK(read_all(a) == "old a");
    CHECK(std::filesystem::equivalent(a, other_name));
    CHECK_FALSE(std::filesystem::exists(c));
    CHECK(std::filesystem::is_directory(b / "inside"));
    check_no_temporary();
    std::filesystem::remove_all(b);
    std::filesystem::remove(other_name);
}

TEST_CASE("the temporary files of a batch in progress can be removed from a signal handler",
          "[output]") {
    const auto a = scratch.path() / "killed.txt";
    std::filesystem::remove(a);
    FileBatch batch;
    batch.add(a, std::span(reinterpret_cast<const unsigned char*>("half"), 4));
    CHECK(std::filesystem::exists(temporary_beside(a)));
    remove_pending_temporaries();
    check_no_temporary();
    CHECK_FALSE(std::filesystem::exists(a));
}
