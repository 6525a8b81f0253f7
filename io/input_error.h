// Errors in user input: which file, where in it, and what is wrong.
#pragma once

#include "io/printable_text.h"

#include <stdexcept>
#include <string>

namespace inkgrid {

/// Bad input. what() is one line: "FILE: PLACE: PROBLEM" (PLACE a JSON pointer or "line N",
/// omitted when the whole file is at fault). The CLI exits with status 2 on it. Control
/// characters and bytes that are not UTF-8, which a file can put into any part, are escaped so
/// that the message stays one line.
class InputError : public std::runtime_error {
  public:
    InputError(const std::string& file, const std::string& place, const std::string& problem)
        : std::runtime_error(
              printable(file + ": " + (place.empty() ? "" : clip(place) + ": ") + problem)) {}

  private:
    /// A place is a pointer or a line; one holding a megabyte-long key is cut short.
    static std::string clip(const std::string& place) {
        return place.size() <= 200 ? place : place.substr(0, 200) + "...";
    }
};

} // namespace inkgrid
