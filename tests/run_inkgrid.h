// Running inkgrid's programs from a test, as a user runs them: status and output. Safe to call from
// several threads at once (it asserts nothing itself).
#pragma once

#include <array>
#include <cstdio>
#include <string>

#include <sys/wait.h>

namespace inkgrid::test {

struct Run {
    bool started = false; ///< the shell could be started
    int status = -1;      ///< exit status; -1 when killed by a signal or not started
    std::string err;      ///< stderr and stdout together
};

/// Runs the program `exe` with ARGS (as shell words) through the shell, under `timeout SECONDS`
/// when `timeout_seconds` is above 0, so that a hang fails instead of stalling the suite.
inline Run run_program(const std::string& exe, const std::string& args, int timeout_seconds = 0) {
    Run r;
    const std::string timeout =
        timeout_seconds > 0 ? "timeout " + std::to_string(timeout_seconds) + " " : "";
    FILE* pipe = ::popen((timeout + exe + " " + args + " 2>&1").c_str(), "r");
    if (!pipe) return r;
    r.started = true;
    std::array<char, 4096> buffer;
    while (std::size_t n = std::fread(buffer.data(), 1, buffer.size(), pipe))
        r.err.append(buffer.data(), n);
    const int raw = ::pclose(pipe);
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    return r;
}

/// run_program() of `inkgrid`.
inline Run run_inkgrid(const std::string& args, int timeout_seconds = 0) {
    return run_program(INKGRID_EXE, args, timeout_seconds);
}

} // namespace inkgrid::test
