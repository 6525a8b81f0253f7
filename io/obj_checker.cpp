#include "io/obj_checker.h"

#include "io/input_error.h"
#include "io/input_limits.h"
#include "io/plain_number.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <utility>

namespace inkgrid {

namespace {

/// Splits off the next whitespace-separated token of `rest`.
std::string_view next_token(std::string_view& rest) {
    std::size_t begin = 0;
    while (begin < rest.size() && (rest[begin] == ' ' || rest[begin] == '\t')) ++begin;
    std::size_t end = begin;
    while (end < rest.size() && rest[end] != ' ' && rest[end] != '\t') ++end;
    const std::string_view token = rest.substr(begin, end - begin);
    rest.remove_prefix(end);
    return token;
}

/// The next line of `text` from `start`, ended as tinyobjloader ends lines: "\n", "\r\n" or a
/// lone "\r" (so that both passes count the same lines).
std::string_view next_line(std::string_view text, std::size_t& start) {
    std::size_t stop = start;
    while (stop < text.size() && text[stop] != '\n' && text[stop] != '\r') ++stop;
    const std::string_view line = text.substr(start, stop - start);
    start = stop;
    if (start < text.size())
        start += text[start] == '\r' && start + 1 < text.size() && text[start + 1] == '\n' ? 2 : 1;
    return line;
}

class ObjChecker {
  public:
    ObjChecker(std::string file, bool keep_positions)
        : file_(std::move(file)), keep_positions_(keep_positions) {}

    ObjLines check(std::string_view text) {
        std::size_t start = 0;
        for (line_ = 1; start < text.size(); ++line_) {
            std::string_view rest = next_line(text, start);
            const std::string_view keyword = next_token(rest);
            if (keyword == "v") {
                double xyz[3];
                numbers(rest, 3, 3, "a vertex needs three coordinates", "vertex coordinate", xyz);
                if (keep_positions_) lines_.exact_positions.emplace_back(xyz[0], xyz[1], xyz[2]);
                ++lines_.positions;
            } else if (keyword == "vt") {
                numbers(rest, 1, 2, "a texture coordinate needs at least one number",
                        "texture coordinate");
                ++lines_.texcoords;
            } else if (keyword == "vn") {
                numbers(rest, 3, 3, "a normal needs three numbers", "normal coordinate");
                ++lines_.normals;
            } else if (keyword == "f") {
                face(rest);
                lines_.faces.push_back(line_);
                if (groups_seen_) lines_.smoothing_groups.push_back(group_);
            } else if (keyword == "s") {
                group_ = smoothing_group(rest);
                // Faces before the first `s` are in none (the format's default).
                if (!groups_seen_) lines_.smoothing_groups.assign(lines_.faces.size(), 0);
                groups_seen_ = true;
            } else if (keyword == "mtllib") {
                lines_.material_libraries.push_back(library_names(rest));
            }
        }
        return std::move(lines_);
    }

  private:
    [[noreturn]] void fail(const std::string& problem) const {
        throw InputError(file_, "line " + std::to_string(line_), problem);
    }

    /// Checks the first `checked` numbers of a statement (`required` of them must be there):
    /// each a plain decimal number, finite, at most limits::kMaxCoordinate in magnitude.
    void numbers(std::string_view rest, int required, int checked, const char* too_few,
                 const char* what, double* values = nullptr) const {
        for (int count = 0; count < checked; ++count) {
            const std::string_view token = next_token(rest);
            if (token.empty()) {
                if (count < required) fail(too_few);
                return;
            }
            const std::optional<double> x = plain_number(token);
            if (!x) fail(std::string(what) + " " + quote(token) + " is not a number");
            if (!std::isfinite(*x)) fail(std::string(what) + " " + quote(token) + " is not finite");
            if (std::abs(*x) > limits::kMaxCoordinate)
                fail(std::string(what) + " " + quote(token) + " is out of range (|x| > 1e15)");
            if (values) values[count] = *x;
        }
    }

    /// An `s` statement's group: `off` or 0 for none, else a number to 2^32 - 1.
    std::uint32_t smoothing_group(std::string_view rest) const {
        const std::string_view token = next_token(rest);
        if (token.empty()) fail("a smoothing group statement needs \"off\" or a number");
        if (token == "off") return 0;
        std::uint32_t group = 0;
        const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), group);
        if (error != std::errc() || end != token.data() + token.size())
            fail("smoothing group " + quote(token) +
                 " is not \"off\" or a whole number from 0 to 4294967295");
        return group;
    }

    /// The names of an `mtllib` statement: tinyobjloader's split, at each space not escaped by a
    /// backslash (a tab is part of a name).
    static std::vector<std::string> library_names(std::string_view rest) {
        std::vector<std::string> names(1);
        bool escaped = false;
        for (char c : rest.substr(rest.empty() ? 0 : 1)) { // the one blank after the keyword
            if (escaped) {
                escaped = false;
            } else if (c == '\\') {
                escaped = true;
                continue;
            } else if (c == ' ') {
                if (!names.back().empty()) names.emplace_back();
                continue;
            }
            names.back() += c;
        }
        if (names.back().empty()) names.pop_back();
        return names;
    }

    /// Checks one index of a face corner against the count of what it refers to; OBJ indices
    /// start at 1 and negative ones count back from the last defined.
    void index(std::string_view token, std::string_view digits, long count,
               const char* what) const {
        long value = 0;
        const char* first = digits.data() + (!digits.empty() && digits[0] == '+' ? 1 : 0);
        const auto [end, error] = std::from_chars(first, digits.data() + digits.size(), value);
        if (digits.empty() || error != std::errc() || end != digits.data() + digits.size())
            fail("face vertex " + quote(token) + " is not an index");
        if (value == 0) fail(std::string("face refers to ") + what + " 0 (OBJ indices start at 1)");
        if (value > count || -value > count)
            fail(std::string("face refers to ") + what + " " + std::to_string(value) +
                 " but only " + std::to_string(count) + " are defined before it");
    }

    void face(std::string_view rest) const {
        std::size_t corners = 0;
        for (std::string_view probe = rest; !next_token(probe).empty();) ++corners;
        // Before anything else looks at the face: counting is linear, triangulating may not be.
        if (corners > limits::kMaxFaceVertices)
            fail("a face has " + std::to_string(corners) + " vertices (at most " +
                 std::to_string(limits::kMaxFaceVertices) + ")");
        if (corners < 3) fail("a face needs at least three vertices");
        for (std::string_view token = next_token(rest); !token.empty(); token = next_token(rest)) {
            // v, v/t, v//n or v/t/n
            const std::size_t slash1 = token.find('/');
            const std::size_t slash2 =
                slash1 == std::string_view::npos ? slash1 : token.find('/', slash1 + 1);
            if (slash2 != std::string_view::npos && token.find('/', slash2 + 1) != token.npos)
                fail("face vertex " + quote(token) + " is not an index");
            index(token, token.substr(0, slash1), lines_.positions, "vertex");
            if (slash1 == std::string_view::npos) continue;
            const std::string_view uv = token.substr(slash1 + 1, slash2 - slash1 - 1);
            if (!uv.empty()) index(token, uv, lines_.texcoords, "texture coordinate");
            if (slash2 == std::string_view::npos) {
                if (uv.empty()) fail("face vertex " + quote(token) + " is not an index");
                continue;
            }
            index(token, token.substr(slash2 + 1), lines_.normals, "normal");
        }
    }

    std::string file_;
    bool keep_positions_;
    int line_ = 0;
    /// What the file defined so far: face indices refer to these counts.
    ObjLines lines_;
    bool groups_seen_ = false; ///< an `s` statement so far
    std::uint32_t group_ = 0;  ///< the smoothing group in force
};

/// A `map_Kd` or `map_d` statement's options and file name (after the keyword), written for
/// tinyobjloader:
/// `-o`, `-s` and `-t` with all three of their numbers, the ones left out filled in with their
/// defaults. Tricky: tinyobjloader reads three numbers after each of them whatever follows, so
/// `map_Kd -s 4 2 wood.png` lost its file name to the third. Throws InputError for a number of
/// those three that is not one, or a `-s` that is not > 0 (at most 1e15).
std::string texture_statement(const std::string& file, const std::string& place,
                              std::string_view keyword, std::string_view rest) {
    std::string out(keyword);
    for (;;) {
        std::string_view after = rest;
        const std::string_view option = next_token(after);
        static constexpr std::string_view kOptions[] = {
            "-blendu",  "-blendv", "-bm", "-boost", "-cc", "-clamp",  "-colorspace",
            "-imfchan", "-mm",     "-o",  "-s",     "-t",  "-texres", "-type"};
        if (std::find(std::begin(kOptions), std::end(kOptions), option) == std::end(kOptions))
            break; // the file name, even one that begins with "-"
        rest = after;
        out.append(" ").append(option);
        const bool triple = option == "-o" || option == "-s" || option == "-t";
        if (!triple) {
            // The others take one word (-mm two), which tinyobjloader reads right.
            for (int i = 0; i < (option == "-mm" ? 2 : 1); ++i)
                out.append(" ").append(next_token(rest));
            continue;
        }
        int count = 0;
        for (std::string_view ahead = rest; count < 3;) {
            const std::string_view token = next_token(ahead);
            const auto x = plain_number(token);
            if (token.empty() || !x) break;
            // The scale and the offset as a scene texture's "scale" and "offset" take them.
            const char* problem = nullptr;
            if (option == "-s" && !(*x > 0 && *x <= limits::kMaxCoordinate))
                problem = " is not a number > 0 and at most 1e15";
            else if (!std::isfinite(*x))
                problem = " is not a finite number";
            else if (option == "-o" && !(std::abs(*x) <= limits::kMaxCoordinate))
                problem = " is not a number from -1e15 to 1e15";
            if (problem)
                throw InputError(file, place,
                                 std::string(keyword) + " " + std::string(option) + " " +
                                     quote(token) + problem);
            out.append(" ").append(token);
            rest = ahead, ++count;
        }
        if (count == 0)
            throw InputError(file, place,
                             std::string(keyword) + " " + std::string(option) + " needs a number");
        for (; count < 3; ++count) out.append(option == "-s" ? " 1" : " 0");
    }
    // The file name: the rest of the line, which may hold spaces.
    while (!rest.empty() && (rest.front() == ' ' || rest.front() == '\t')) rest.remove_prefix(1);
    return out.append(" ").append(rest);
}

} // namespace

ObjLines check_obj(const std::string& file, std::string_view text, bool keep_positions) {
    return ObjChecker(file, keep_positions).check(text);
}

std::string check_mtl(const std::string& file, std::string_view text) {
    std::string out;
    out.reserve(text.size());
    std::size_t start = 0;
    for (int line = 1; start < text.size(); ++line) {
        const std::size_t line_start = start;
        std::string_view rest = next_line(text, start);
        const std::string_view whole = text.substr(line_start, start - line_start);
        const std::string_view keyword = next_token(rest);
        if (keyword == "map_Kd" || keyword == "map_d") {
            out += texture_statement(file, "line " + std::to_string(line), keyword, rest);
            out += '\n';
            continue;
        }
        const bool colour = keyword == "Kd" || keyword == "Ks";
        if (!colour && keyword != "Ns" && keyword != "d" && keyword != "Tr") {
            out += whole;
            continue;
        }
        std::string_view values[4];
        int count = 0;
        for (std::string_view token = next_token(rest); !token.empty() && count < 4;
             token = next_token(rest))
            values[count++] = token;
        const std::string place = "line " + std::to_string(line);
        const std::string expected = colour ? "one number or three" : "one number";
        if (count == 0 || (colour ? count == 2 || count > 3 : count > 1))
            throw InputError(file, place, std::string(keyword) + " needs " + expected);
        for (int i = 0; i < count; ++i)
            if (const auto x = plain_number(values[i]); !x || !std::isfinite(*x))
                throw InputError(file, place,
                                 std::string(keyword) + " " + quote(values[i]) +
                                     " is not a finite number");
        if (colour && count == 1) {
            const std::string v(values[0]);
            out.append(keyword).append(" ").append(v).append(" ").append(v).append(" ").append(v);
            out += '\n';
        } else {
            out += whole;
        }
    }
    return out;
}

} // namespace inkgrid
