#include "io/plain_number.h"

#include <charconv>
#include <limits>
#include <system_error>

namespace inkgrid {

std::optional<double> plain_number(std::string_view token) {
    const std::string_view digits = !token.empty() && token[0] == '+' ? token.substr(1) : token;
    double x = 0;
    const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), x);
    if (error == std::errc::invalid_argument || end != digits.data() + digits.size())
        return std::nullopt;
    if (error == std::errc::result_out_of_range) return std::numeric_limits<double>::infinity();
    return x;
}

} // namespace inkgrid
