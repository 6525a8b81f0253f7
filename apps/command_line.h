// Command-line handling shared by the programs in apps/: a bad option is one line on stderr and
// exit status 2, as bad input is; a --threads beyond what the machine runs is one warning.
#pragma once

#include <cstdio>
#include <optional>

#include "renderer/render.h"

#include <CLI/CLI.hpp>

namespace inkgrid {

/// The exit status of a run refused for bad input: a bad option, a file that does not load.
inline constexpr int kExitBadInput = 2;

/// Parses the command line into `app`. On a bad option prints "PROGRAM: PROBLEM" and then
/// `usage` (a line pointing to --help) on stderr. Returns the status to exit with when the run
/// stops here (0 after --help, which CLI11 prints), or nothing when it goes on.
inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv,
                                             const char* program, const char* usage) {
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) return app.exit(e);
        std::fprintf(stderr, "%s: %s\n%s\n", program, e.what(), usage);
        return kExitBadInput;
    }
    return std::nullopt;
}

/// The threads a run uses for --threads `requested` (0: all): frame_thread_count(). When that is
/// fewer than asked, warns "PROGRAM: warning: --threads N: this machine runs M at once, so
/// CONSEQUENCE M", `consequence` saying what the fewer threads apply to.
inline int threads_to_use(const char* program, int requested, const char* consequence) {
    const int used = frame_thread_count(requested);
    if (requested > used)
        std::fprintf(stderr, "%s: warning: --threads %d: this machine runs %d at once, so %s %d\n",
                     program, requested, used, consequence, used);
    return used;
}

} // namespace inkgrid
