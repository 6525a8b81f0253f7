// The command line under stress: signals during a render, memory budgets and limits, renders
// under an address-space limit. Each run is a real process, timed from outside.
#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

extern char** environ;

namespace {

const std::string kExe = INKGRID_EXE;
using Clock = std::chrono::steady_clock;

/// A fresh, empty folder for one test's files.
std::filesystem::path fresh_dir(const std::string& name) {
    const auto dir = std::filesystem::temp_directory_path() / "inkgrid-test-cli-runtime" / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

std::string read_text(const std::filesystem::path& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

/// A process started with its stdout and stderr in one file.
class Child {
  public:
    Child(const std::vector<std::string>& args, const std::filesystem::path& log) {
        posix_spawn_file_actions_t files;
        posix_spawn_file_actions_init(&files);
        posix_spawn_file_actions_addopen(&files, STDERR_FILENO, log.c_str(),
                                         O_WRONLY | O_CREAT | O_TRUNC, 0644);
        posix_spawn_file_actions_adddup2(&files, STDERR_FILENO, STDOUT_FILENO);
        std::vector<char*> argv;
        for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        const int error = posix_spawn(&pid_, argv[0], &files, nullptr, argv.data(), environ);
        posix_spawn_file_actions_destroy(&files);
        REQUIRE(error == 0);
    }
    ~Child() {
        if (pid_ > 0 && !exited_) {
            ::kill(pid_, SIGKILL);
            ::waitpid(pid_, nullptr, 0);
        }
    }

    bool running() {
        if (exited_) return false;
        exited_ = ::waitpid(pid_, &status_, WNOHANG) == pid_;
        return !exited_;
    }
    /// Waits up to `timeout` seconds; false if it is still running then.
    bool wait(double timeout) {
        const auto end = Clock::now() + std::chrono::duration<double>(timeout);
        while (running()) {
            if (Clock::now() > end) return false;
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
        return true;
    }
    void signal(int sig) { ::kill(pid_, sig); }
    /// Whether the process has installed a handler for `sig` (its SigCgt mask in /proc).
    bool catches(int sig) const {
        std::ifstream status("/proc/" + std::to_string(pid_) + "/status");
        for (std::string line; std::getline(status, line);)
            if (line.rfind("SigCgt:", 0) == 0)
                return (std::stoull(line.substr(7), nullptr, 16) >> (sig - 1)) & 1;
        return false;
    }
    int status() const { return status_; }

  private:
    pid_t pid_ = -1;
    int status_ = 0;
    bool exited_ = false;
};

/// Runs a program to completion (at most a minute): its raw wait status and its output.
std::pair<int, std::string> run_program(const std::vector<std::string>& argv,
                                        const std::filesystem::path& dir) {
    Child child(argv, dir / "log.txt");
    REQUIRE(child.wait(60.0));
    return {child.status(), read_text(dir / "log.txt")};
}

/// Runs inkgrid with `args`.
std::pair<int, std::string> run(const std::vector<std::string>& args,
                                const std::filesystem::path& dir) {
    std::vector<std::string> argv = {kExe};
    argv.insert(argv.end(), args.begin(), args.end());
    return run_program(argv, dir);
}

bool exited_with(int status, int code) {
    return WIFEXITED(status) && WEXITSTATUS(status) == code;
}

std::size_t files_in(const std::filesystem::path& dir) {
    std::size_t n = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir))
        n += entry.path().filename() != "log.txt";
    return n;
}

// Sanitizer builds reserve terabytes of address space for their shadow memory, so an
// address-space limit cannot be tested under them.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

} // namespace

TEST_CASE("SIGINT and SIGTERM stop a render within a second, writing nothing (or, with "
          "--partial, the finished tiles)",
          "[cli][signal]") {
    struct Case {
        int signal;
        bool partial;
    };
    for (const Case c :
         {Case{SIGINT, false}, Case{SIGTERM, false}, Case{SIGINT, true}, Case{SIGTERM, true}}) {
        const auto dir =
            fresh_dir("signal-" + std::to_string(c.signal) + (c.partial ? "-partial" : ""));
        const auto out = dir / "out.png", depth = dir / "depth.exr";
        // About a minute of work at 2 threads, in 4x4 blocks of a few milliseconds each.
        std::vector<std::string> args = {
            kExe,  "render", "-o",  out.string(), "--width", "800",   "--height",
            "600", "--spp",  "256", "--threads",  "2",       "--aov", "depth=" + depth.string()};
        if (c.partial) args.push_back("--partial");
        Child child(args, dir / "log.txt");
        // Tricky: a sanitizer build takes most of a second to start; a signal before the
        // handlers are installed would kill it. Then half a second more: tiles are rendering.
        const auto started = Clock::now();
        while (!(child.catches(SIGINT) && child.catches(SIGTERM)) && child.running() &&
               Clock::now() - started < std::chrono::seconds(20))
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
        REQUIRE(child.running());
        const auto sent = Clock::now();
        child.signal(c.signal);
        const bool stopped = child.wait(10.0);
        const double latency = std::chrono::duration<double>(Clock::now() - sent).count();
        const std::string log = read_text(dir / "log.txt");
        INFO("signal " << c.signal << (c.partial ? " with --partial" : "") << ": stopped after "
                       << latency << " s\n"
                       << log);
        REQUIRE(stopped);
        // With --partial the time includes encoding the images, slower in a sanitizer build.
        CHECK(latency < (c.partial ? 3.0 : 1.0));
        CHECK(exited_with(child.status(), 128 + c.signal));
        CHECK_THAT(
            log, Contains(c.signal == SIGINT ? "interrupted by SIGINT" : "interrupted by SIGTERM"));
        if (c.partial) {
            CHECK(std::filesystem::exists(out));
            CHECK(std::filesystem::exists(depth));
            CHECK(files_in(dir) == 2);
            CHECK_THAT(log, Contains("the finished tiles are in"));
        } else {
            CHECK(files_in(dir) == 0); // no image, no temporary file
            CHECK_THAT(log, Contains("no image written"));
        }
    }
}

TEST_CASE("memory budgets and sample limits refuse with a message naming what to change",
          "[cli][memory]") {
    const auto dir = fresh_dir("memory");
    const auto out = (dir / "out.png").string();
    {
        const auto [status, log] = run({"render", "-o", out, "--max-memory", "1M", "-q"}, dir);
        INFO(log);
        CHECK(exited_with(status, 3));
        CHECK_THAT(log, Contains("inkgrid: out of memory: ") && Contains("--max-memory"));
        CHECK(std::count(log.begin(), log.end(), '\n') == 1);
    }
    {
        const auto [status, log] = run({"render", "-o", out, "--max-memory", "lots", "-q"}, dir);
        INFO(log);
        CHECK(exited_with(status, 2));
        CHECK_THAT(log, Contains("--max-memory: lots: expected a size"));
    }
    {
        const auto [status, log] =
            run({"render", "-o", out, "--width", "8192", "--height", "8192", "--spp", "2048", "-q"},
                dir);
        INFO(log);
        CHECK(exited_with(status, 2));
        CHECK_THAT(log, Contains("samples") && Contains("lower --spp"));
    }
    {
        const auto [status, log] =
            run({"render", "-o", out, "--width", "64", "--max-memory", "256M", "-q"}, dir);
        INFO(log);
        CHECK(exited_with(status, 0));
    }
    std::filesystem::remove(out);
    CHECK(files_in(dir) == 0);
}

TEST_CASE("under ulimit -v a render too large fails with the memory message, not a crash",
          "[cli][memory][ulimit]") {
    if (kAddressSanitizer) {
        WARN("skipped under AddressSanitizer, whose shadow memory needs the address space");
        return;
    }
    const auto dir = fresh_dir("ulimit");
    const auto out = dir / "out.png";
    // 8000 x 6000 with two AOVs needs 1.3 GiB of image buffers; none of these limits fits it.
    // Below some limit the dynamic loader itself fails (status 127), which is not inkgrid's
    // doing; every other run must end with the memory message.
    int memory_messages = 0;
    for (const char* kib : {"500000", "700000", "1000000", "1300000"}) {
        for (const char* max_memory : {"", "--max-memory 100G"}) {
            const std::string command =
                std::string("ulimit -v ") + kib + " && exec " + kExe + " render -o " +
                out.string() +
                " --width 8000 --height 6000 --spp 1 -q --aov depth=" + (dir / "d.exr").string() +
                " --aov normal=" + (dir / "n.exr").string() + " " + max_memory;
            const auto [status, log] = run_program({"/bin/sh", "-c", command}, dir);
            INFO("ulimit -v " << kib << " " << max_memory << ": status " << status << "\n" << log);
            REQUIRE(WIFEXITED(status));
            if (WEXITSTATUS(status) == 127) continue;
            CHECK(WEXITSTATUS(status) == 3);
            CHECK_THAT(log, Contains("inkgrid: out of memory: "));
            // Only a --max-memory that was given can be left at its default.
            if (std::string(max_memory).empty())
                CHECK_THAT(log, !Contains("--max-memory at its default"));
            else if (log.find("raise ulimit -v") != std::string::npos)
                CHECK_THAT(log, Contains("or leave --max-memory at its default"));
            memory_messages += WEXITSTATUS(status) == 3;
        }
    }
    CHECK(memory_messages >= 4);
    CHECK(files_in(dir) == 0);
}

TEST_CASE("a thread the system refuses ends the run with the memory message, not a crash",
          "[cli][memory]") {
    if (kAddressSanitizer) {
        WARN("skipped under AddressSanitizer, whose runtime must be the first library loaded");
        return;
    }
    const auto dir = fresh_dir("threads-refused");
    const auto out = dir / "out.png";
    // tests/refuse_threads.cpp: every thread started after main begins is refused (EAGAIN), as
    // under a ulimit -v that leaves no room for a thread's stack.
    const auto refused = [&](const std::string& args, const char* allowed = "0") {
        return run_program({"/bin/sh", "-c",
                            std::string("INKGRID_TEST_THREADS_AFTER_MAIN=") + allowed +
                                " LD_PRELOAD='" + INKGRID_REFUSE_THREADS + "' exec " + kExe + " " +
                                args + " -o " + out.string()},
                           dir);
    };
    // The render's worker (TBB's), the progress line's thread, the chart's BVH build's worker.
    for (const char* args : {"render -q", "render", "patterns -q"}) {
        const auto [status, log] = refused(args);
        INFO(args << ": status " << status << "\n" << log);
        REQUIRE(WIFEXITED(status));
        CHECK(WEXITSTATUS(status) == 3);
        CHECK_THAT(log, StartsWith("inkgrid: out of memory: the system refused a thread (") &&
                            Contains("raise ulimit -v"));
        CHECK(std::count(log.begin(), log.end(), '\n') == 1);
        CHECK(files_in(dir) == 0);
    }
    // One thread needs no other: the render is drawn, and the BVH's release at its end starts
    // none either (Embree's "threads=1" made TBB start its workers there, in a destructor).
    const auto [one, one_log] = refused("render -q --threads 1");
    INFO(one_log);
    REQUIRE(WIFEXITED(one));
    CHECK(WEXITSTATUS(one) == 0);
    CHECK(std::filesystem::exists(out));
    // And the library refuses nothing it is told to allow: two threads render.
    std::filesystem::remove(out);
    const auto [two, two_log] = refused("render -q", "1000");
    INFO(two_log);
    CHECK(WEXITSTATUS(two) == 0);
    CHECK_THAT(two_log, Contains("2 threads"));
}
