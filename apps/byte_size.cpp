#include "apps/byte_size.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <string>

namespace inkgrid {

std::optional<std::uint64_t> parse_byte_size(std::string_view text) {
    double value = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (error != std::errc() || end == text.data() || !(value > 0)) return std::nullopt;
    std::string suffix(end, text.data() + text.size());
    for (char& c : suffix) c = char(std::tolower(static_cast<unsigned char>(c)));
    double scale = 1;
    if (!suffix.empty() && suffix != "b") {
        const std::string units = "kmgt";
        const std::size_t power = units.find(suffix[0]);
        const std::string rest = suffix.substr(1);
        if (power == std::string::npos || !(rest.empty() || rest == "b" || rest == "ib"))
            return std::nullopt;
        scale = std::pow(1024.0, double(power + 1));
    }
    const double bytes = std::floor(value * scale);
    if (!(bytes >= 1) || bytes > 9.2e18) return std::nullopt;
    return std::uint64_t(bytes);
}

} // namespace inkgrid
