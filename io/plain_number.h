// Plain decimal numbers, as scene and model files and the command line write them.
#pragma once

#include <optional>
#include <string_view>

namespace inkgrid {

/// `token` as a plain decimal number (an optional sign, digits, a point, an exponent; no
/// trailing text, no hexadecimal), infinity when it is beyond the range of a double, or nothing
/// when it is not a number. "nan" and "inf" are numbers here, for the caller to refuse as not
/// finite with a message of its own.
std::optional<double> plain_number(std::string_view token);

} // namespace inkgrid
