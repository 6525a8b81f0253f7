#include "io/json_document.h"

#include "io/input_error.h"
#include "io/input_limits.h"
#include "io/printable_text.h"

#include <algorithm>
#include <unordered_set>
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

/// Thrown by DepthGuard when an object ended with fewer members than keys were read: one was
/// given twice. `object` is the object's JSON pointer.
struct DuplicateKey {
    std::string object;
};

/// Follows the parser's events to know the JSON pointer of the value being read, and stops the
/// parse (by throwing) at the first container too deep, or at a key given twice in one object,
/// where nlohmann-json would keep the last value without a word.
/// Tricky: counting an object's keys against its members when it ends costs nothing, where a set
/// of every object's keys made a 38 MB object four times as slow to read. Only with
/// `name_duplicates`, for the second reading of a file found to have one, are the keys kept, to
/// name the key and its place.
class DepthGuard {
  public:
    DepthGuard(const std::string& file, bool name_duplicates)
        : file_(file), name_duplicates_(name_duplicates) {}

    bool operator()(int, Json::parse_event_t event, Json& parsed) {
        switch (event) {
        case Json::parse_event_t::object_start:
        case Json::parse_event_t::array_start:
            if (open_.size() >= std::size_t(limits::kMaxJsonDepth))
                throw InputError(file_, pointer(),
                                 "arrays and objects nested deeper than " +
                                     std::to_string(limits::kMaxJsonDepth) + " levels");
            open_.push_back({event == Json::parse_event_t::array_start, 0, {}, {}});
            break;
        case Json::parse_event_t::key: {
            Container& object = open_.back();
            object.key = parsed.get<std::string>();
            ++object.count;
            if (name_duplicates_ && !object.keys.insert(object.key).second)
                throw InputError(file_, pointer(),
                                 "key " + quote(object.key) +
                                     " given twice in one object (the second would replace the "
                                     "first)");
            break;
        }
        case Json::parse_event_t::object_end:
            if (parsed.size() != open_.back().count) throw DuplicateKey{pointer(open_.size() - 1)};
            [[fallthrough]];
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
        std::size_t count; ///< elements read so far in an array, keys in an object
        std::string key;   ///< of the member being read, in an object
        std::unordered_set<std::string> keys; ///< with name_duplicates_: the object's keys
    };

    void element_done() {
        if (!open_.empty() && open_.back().array) ++open_.back().count;
    }

    /// The pointer of the value being read, through the outermost `depth` containers (all by
    /// default); through one fewer than are open, the pointer of the innermost one itself.
    std::string pointer(std::size_t depth = std::size_t(-1)) const {
        std::string out;
        for (std::size_t i = 0; i < std::min(depth, open_.size()); ++i) {
            const Container& c = open_[i];
            out += "/" + (c.array ? std::to_string(c.count) : escape_json_pointer(c.key));
        }
        return out.empty() ? "/" : out;
    }

    const std::string& file_;
    bool name_duplicates_;
    std::vector<Container> open_;
};

} // namespace

Json parse_json_document(std::string_view text, const std::string& file) {
    try {
        return Json::parse(text.begin(), text.end(), DepthGuard(file, false));
    } catch (const DuplicateKey& found) {
        // An error, so seldom: read the file again, keeping the keys, to name the one twice.
        const Json again = Json::parse(text.begin(), text.end(), DepthGuard(file, true));
        throw InputError(file, found.object, "a key is given twice in this object");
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
