#include "io/json_fields.h"

#include "io/input_error.h"
#include "io/input_limits.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

namespace inkgrid {

namespace {
/// `x` as the file would write it: 15 significant digits, so that 2147483648 is not shown as
/// 2.14748e+09, which looks inside the range it was refused for.
std::string format_number(double x) {
    char text[32];
    std::snprintf(text, sizeof text, "%.15g", x);
    return text;
}
/// Levenshtein distance, for "did you mean" hints on misspelt keys.
std::size_t edit_distance(std::string_view a, std::string_view b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t substitution = diagonal + (a[i - 1] != b[j - 1]);
            diagonal = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitution});
        }
    }
    return row[b.size()];
}
} // namespace

std::string describe_json_type(const Json& value) {
    switch (value.type()) {
    case Json::value_t::null:
        return "null";
    case Json::value_t::object:
        return "an object";
    case Json::value_t::array:
        return "an array";
    case Json::value_t::string:
        return "a string";
    case Json::value_t::boolean:
        return "a boolean";
    default:
        return "a number";
    }
}

JsonFields::JsonFields(const Json& value, std::string pointer, const std::string& file)
    : value_(value), pointer_(std::move(pointer)), file_(file) {
    if (!value.is_object())
        fail(pointer_.empty() ? "/" : pointer_,
             "expected an object, got " + describe_json_type(value));
}

std::string escape_json_pointer(std::string_view key) {
    std::string escaped;
    for (char c : key) {
        if (c == '~')
            escaped += "~0";
        else if (c == '/')
            escaped += "~1";
        else
            escaped += c;
    }
    return escaped;
}

std::string JsonFields::pointer_to(std::string_view key) const {
    return pointer_ + "/" + escape_json_pointer(key);
}

void JsonFields::expect_only(std::initializer_list<std::string_view> keys) const {
    for (const auto& [key, member] : value_.items())
        if (std::find(keys.begin(), keys.end(), key) == keys.end())
            fail(pointer_to(key), "unknown key " + quote(key));
}

const Json* JsonFields::get(std::string_view key) {
    const auto it = value_.find(key);
    if (it == value_.end()) return nullptr;
    read_.emplace(key);
    return &*it;
}

double JsonFields::number(std::string_view key, double fallback, double min, double max) {
    const Json* v = get(key);
    if (!v) return fallback;
    if (!v->is_number()) fail(pointer_to(key), "expected a number, got " + describe_json_type(*v));
    const double x = v->get<double>();
    if (!std::isfinite(x) || x < min || x > max)
        fail(pointer_to(key), "expected a number from " + format_number(min) + " to " +
                                  format_number(max) + ", got " + format_number(x));
    return x;
}

int JsonFields::integer(std::string_view key, int fallback, int min, int max) {
    const Json* v = get(key);
    if (!v) return fallback;
    if (!v->is_number())
        fail(pointer_to(key), "expected an integer, got " + describe_json_type(*v));
    const double x = v->get<double>();
    if (x != std::floor(x) || x < min || x > max)
        fail(pointer_to(key), "expected an integer from " + std::to_string(min) + " to " +
                                  std::to_string(max) + ", got " + format_number(x));
    return int(x);
}

bool JsonFields::boolean(std::string_view key, bool fallback) {
    const Json* v = get(key);
    if (!v) return fallback;
    if (!v->is_boolean())
        fail(pointer_to(key), "expected true or false, got " + describe_json_type(*v));
    return v->get<bool>();
}

std::string JsonFields::string(std::string_view key, const std::string& fallback) {
    const Json* v = get(key);
    if (!v) return fallback;
    if (!v->is_string()) fail(pointer_to(key), "expected a string, got " + describe_json_type(*v));
    return v->get<std::string>();
}

void JsonFields::require(std::string_view key) const {
    require_one_of({key});
}

void JsonFields::require_one_of(std::initializer_list<std::string_view> keys) const {
    std::string names;
    for (const std::string_view key : keys) {
        if (has(key)) return;
        names += (names.empty() ? "" : " or ") + quote(std::string(key));
    }
    std::string problem = "missing required field " + names;
    for (const auto& [other, member] : value_.items())
        for (const std::string_view key : keys)
            if (!read_.contains(other) && edit_distance(other, key) <= 2) {
                problem += " (unknown key " + quote(other) + " is a typo for " +
                           (keys.size() > 1 ? quote(std::string(key)) : "it") + "?)";
                break;
            }
    fail(pointer_, problem);
}

std::string JsonFields::required_string(std::string_view key) {
    require(key);
    return string(key, "");
}

glm::vec3 JsonFields::vec3(std::string_view key, glm::vec3 fallback) {
    const Json* v = get(key);
    return v ? read_vec3(*v, pointer_to(key), file_) : fallback;
}

glm::vec3 JsonFields::required_vec3(std::string_view key) {
    require(key);
    return vec3(key, {});
}

glm::vec3 JsonFields::color(std::string_view key, glm::vec3 fallback) {
    const glm::vec3 c = vec3(key, fallback);
    if (c.r < 0 || c.g < 0 || c.b < 0) fail(pointer_to(key), "colour components must be >= 0");
    return c;
}

glm::vec2 JsonFields::positive_vec2(std::string_view key, glm::vec2 fallback) {
    return vec2_within(key, fallback, true);
}

glm::vec2 JsonFields::vec2(std::string_view key, glm::vec2 fallback) {
    return vec2_within(key, fallback, false);
}

glm::vec2 JsonFields::vec2_within(std::string_view key, glm::vec2 fallback, bool positive) {
    const Json* v = get(key);
    if (!v) return fallback;
    if (!v->is_array() || v->size() != 2 || !(*v)[0].is_number() || !(*v)[1].is_number())
        fail(pointer_to(key), "expected an array of two numbers");
    // Checked as doubles: converting a double beyond the float range is undefined behaviour.
    const double x = (*v)[0].get<double>(), y = (*v)[1].get<double>();
    const auto in_range = [positive](double a) {
        return positive ? a > 0 && a <= limits::kMaxCoordinate
                        : std::abs(a) <= limits::kMaxCoordinate;
    };
    if (!(in_range(x) && in_range(y)))
        fail(pointer_to(key), positive ? "both numbers must be > 0 and at most 1e15"
                                       : "both numbers must be from -1e15 to 1e15");
    return glm::vec2(float(x), float(y));
}

void JsonFields::finish() const {
    for (const auto& [key, member] : value_.items())
        if (!read_.contains(key)) fail(pointer_to(key), "unknown key " + quote(key));
}

void JsonFields::fail(const std::string& pointer, const std::string& problem) const {
    throw InputError(file_, pointer, problem);
}

glm::vec3 read_vec3(const Json& value, const std::string& pointer, const std::string& file) {
    if (!value.is_array() || value.size() != 3)
        throw InputError(file, pointer,
                         "expected an array of three numbers, got " +
                             (value.is_array() ? "an array of " + std::to_string(value.size())
                                               : describe_json_type(value)));
    glm::vec3 out;
    for (int i = 0; i < 3; ++i) {
        if (!value[i].is_number())
            throw InputError(file, pointer + "/" + std::to_string(i),
                             "expected a number, got " + describe_json_type(value[i]));
        const double x = value[i].get<double>();
        if (!(std::abs(x) <= limits::kMaxCoordinate))
            throw InputError(file, pointer + "/" + std::to_string(i),
                             "expected a number from -1e15 to 1e15, got " + format_number(x));
        out[i] = float(x);
    }
    return out;
}

} // namespace inkgrid
