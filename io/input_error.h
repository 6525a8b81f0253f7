// Errors in user input: which file, where in it, and what is wrong.
#pragma once

#include <stdexcept>
#include <string>

namespace inkgrid {

/// Bad input. what() is one line: "FILE: PLACE: PROBLEM" (PLACE a JSON pointer or "line N",
/// omitted when the whole file is at fault). The CLI exits with status 2 on it.
class InputError : public std::runtime_error {
  public:
    InputError(const std::string& file, const std::string& place, const std::string& problem)
        : std::runtime_error(file + ": " + (place.empty() ? "" : place + ": ") + problem) {}
};

} // namespace inkgrid
