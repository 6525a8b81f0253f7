// Command-line handling shared by the programs in apps/: a bad option is one line on stderr and
// exit status 2, as bad input is; a --threads beyond what the machine runs is one warning.
#pragma once

#include <cstdio>
#include <optional>
#include <regex>
#include <string>

#include "renderer/render.h"

#include <CLI/CLI.hpp>

namespace inkgrid {

/// The exit status of a run refused for bad input: a bad option, a file that does not load.
inline constexpr int kExitBadInput = 2;

/// CLI11's messages for the commonest mistakes, in the programs' own words: "--spp: Value 0 not
/// in range 1 to 4096" becomes "--spp: 0: expected a whole number from 1 to 4096" (every range
/// the programs check is of whole numbers), "--spp: 1 required INT:INT in [1 - 4096] missing"
/// "--spp: needs a value", "--output: At Most 1 required but received 2" "--output: given 2
/// times: give it once", "--missing-texture: foo not in {error,magenta}" "--missing-texture: foo:
/// expected error or magenta", "The following argument was not expected: --bogus" "--bogus:
/// unknown option" (or, for a word that is not an option, "b.json: one argument too many"), and
/// "A subcommand is required" "give a command: " and `commands`. Others are kept as they are.
inline std::string plain_cli_message(const std::string& message, const std::string& commands = "") {
    static const std::regex range("^(.*): Value (.*) not in range (\\S+) to (\\S+)$");
    static const std::regex missing("^(.*): 1 required .* missing$");
    static const std::regex twice("^(.*): At Most 1 required but received ([0-9]+)$");
    static const std::regex choice("^(.*): (.*) not in \\{(.*)\\}$");
    static const std::regex extra("^The following arguments? (?:was|were) not expected: (.*)$");
    std::smatch m;
    if (std::regex_match(message, m, range))
        return m[1].str() + ": " + m[2].str() + ": expected a whole number from " + m[3].str() +
               " to " + m[4].str();
    if (std::regex_match(message, m, missing)) return m[1].str() + ": needs a value";
    if (std::regex_match(message, m, twice))
        return m[1].str() + ": given " + m[2].str() + " times: give it once";
    if (std::regex_match(message, m, choice)) {
        std::string names = m[3].str();
        const std::size_t last = names.rfind(',');
        if (last != std::string::npos) names.replace(last, 1, " or ");
        for (std::size_t comma; (comma = names.find(',')) != std::string::npos;)
            names.replace(comma, 1, ", ");
        return m[1].str() + ": " + m[2].str() + ": expected " + names;
    }
    if (std::regex_match(message, m, extra)) {
        // CLI11 lists the words left over, the last first; the first is the one to fix.
        const std::string words = m[1].str();
        const std::string word = words.substr(words.rfind(' ') + 1);
        if (word.size() > 1 && word[0] == '-')
            return word.substr(0, word.find('=')) + ": unknown option";
        return word + ": one argument too many";
    }
    if (message == "A subcommand is required" && !commands.empty())
        return "give a command: " + commands;
    return message;
}

/// Parses the command line into `app`. On a bad option prints "PROGRAM: PROBLEM"
/// (plain_cli_message()) and then
/// `usage` (a line pointing to --help) on stderr. Returns the status to exit with when the run
/// stops here (0 after --help, which CLI11 prints), or nothing when it goes on.
inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv,
                                             const char* program, const char* usage) {
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) return app.exit(e);
        std::string commands;
        const auto subcommands = app.get_subcommands([](const CLI::App*) { return true; });
        for (std::size_t i = 0; i < subcommands.size(); ++i)
            commands += (i == 0                        ? ""
                         : i + 1 == subcommands.size() ? " or "
                                                       : ", ") +
                        subcommands[i]->get_name();
        std::fprintf(stderr, "%s: %s\n%s\n", program, plain_cli_message(e.what(), commands).c_str(),
                     usage);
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
