#include "io/json_document.h"

#include "io/input_error.h"
#include "io/input_limits.h"

#include <vector>

namespace inkgrid {

namespace {

/// "line L, column C" of a byte offset, for JSON syntax errors.
std::string line_and_column(std::string_view text, std::size_t offset) {
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
        if (text[i] == '\n')
            ++line, column = 1;
        else
            ++column;
    }
    return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

/// Follows the parser's events to know the JSON pointer of the value being read, and stops the
/// parse (by throwing) at the first container too deep.
class DepthGuard {
  public:
    explicit DepthGuard(const std::string& file) : file_(file) {}

    bool operator()(int, Json::parse_event_t event, Json& parsed) {
        switch (event) {
        case Json::parse_event_t::object_start:
        case Json::parse_event_t::array_start:
            if (open_.size() >= std::size_t(limits::kMaxJsonDepth))
                throw InputError(file_, pointer(),
                                 "arrays and objects nested deeper than " +
                                     std::to_string(limits::kMaxJsonDepth) + " levels");
            open_.push_back({event == Json::parse_event_t::array_start, 0, {}});
            break;
        case Json::parse_event_t::key:
            open_.back().key = parsed.get<std::string>();
            break;
        case Json::parse_event_t::object_end:
        case Json::parse_event_t::array_end:
            open_.pop_back();
            element_done();
            break;
        case Json::parse_event_t::value:
            element_done();
            break;
        }
        return true; // keep every value
    }

  private:
    struct Container {
        bool array;
        std::size_t index; ///< of the element being read, in an array
        std::string key;   ///< of the member being read, in an object
    };

    void element_done() {
        if (!open_.empty() && open_.back().array) ++open_.back().index;
    }

    std::string pointer() const {
        std::string out;
        for (const Container& c : open_)
            out += "/" + (c.array ? std::to_string(c.index) : escape_json_pointer(c.key));
        return out.empty() ? "/" : out;
    }

    const std::string& file_;
    std::vector<Container> open_;
};

} // namespace

Json parse_json_document(std::string_view text, const std::string& file) {
    try {
        return Json::parse(text.begin(), text.end(), DepthGuard(file));
    } catch (const Json::parse_error& e) {
        // nlohmann's message repeats the position; keep only what went wrong.
        std::string what = e.what();
        const std::size_t colon = what.find(": ", what.find("parse error"));
        if (colon != std::string::npos) what = what.substr(colon + 2);
        throw InputError(file, line_and_column(text, e.byte == 0 ? 0 : e.byte - 1),
                         "malformed JSON: " + what);
    } catch (const Json::exception& e) {
        // For example a number too large for a double.
        std::string what = e.what();
        const std::size_t bracket = what.find("] ");
        if (bracket != std::string::npos) what = what.substr(bracket + 2);
        throw InputError(file, "", "malformed JSON: " + what);
    }
}

} // namespace inkgrid
