// Strict reading of JSON objects: typed fields with defaults, range checks, and an error for every
// key nobody asked for, all reported with the file and the JSON pointer of the offending value.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <set>
#include <string>
#include <string_view>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

namespace inkgrid {

using Json = nlohmann::json;

/// One JSON object being read. Call finish() once every known field has been read: it rejects
/// the keys that were not.
class JsonFields {
  public:
    /// Throws InputError unless `value` is an object.
    JsonFields(const Json& value, std::string pointer, const std::string& file);

    const std::string& pointer() const { return pointer_; }
    const std::string& file() const { return file_; }
    /// The pointer of a member, escaped as RFC 6901 asks.
    std::string pointer_to(std::string_view key) const;

    bool has(std::string_view key) const { return value_.contains(key); }
    /// The raw member, marked as read; nullptr when absent.
    const Json* get(std::string_view key);

    double number(std::string_view key, double fallback, double min, double max);
    int integer(std::string_view key, int fallback, int min, int max);
    bool boolean(std::string_view key, bool fallback);
    std::string string(std::string_view key, const std::string& fallback);
    std::string required_string(std::string_view key);
    glm::vec3 vec3(std::string_view key, glm::vec3 fallback);
    glm::vec3 required_vec3(std::string_view key);
    /// A colour: three finite numbers >= 0.
    glm::vec3 color(std::string_view key, glm::vec3 fallback);
    glm::vec2 positive_vec2(std::string_view key, glm::vec2 fallback);
    /// Two numbers from -1e15 to 1e15.
    glm::vec2 vec2(std::string_view key, glm::vec2 fallback);

    /// Throws unless `key` is present, suggesting a misspelt key if there is one.
    void require(std::string_view key) const;
    /// Throws unless one of `keys` is present, suggesting misspelt keys as require() does.
    void require_one_of(std::initializer_list<std::string_view> keys) const;

    /// Throws at once for a member not in `keys` (so that a typo is reported before any error
    /// further down).
    void expect_only(std::initializer_list<std::string_view> keys) const;

    /// Throws for the first member that was never read.
    void finish() const;

    /// Throws an InputError at `pointer` of this file.
    [[noreturn]] void fail(const std::string& pointer, const std::string& problem) const;

  private:
    /// positive_vec2() when `positive`, else vec2().
    glm::vec2 vec2_within(std::string_view key, glm::vec2 fallback, bool positive);

    const Json& value_;
    std::string pointer_;
    std::string file_;
    std::set<std::string, std::less<>> read_;
};

/// A key escaped for use in a JSON pointer (RFC 6901: ~ as ~0, / as ~1).
std::string escape_json_pointer(std::string_view key);

/// Reads a JSON array of three finite numbers (at `pointer` of `file`, for messages).
glm::vec3 read_vec3(const Json& value, const std::string& pointer, const std::string& file);

/// Describes a JSON value's type in messages ("a string", "an array", ...).
std::string describe_json_type(const Json& value);

} // namespace inkgrid
