#include "io/printable_text.h"

#include <cstdio>

namespace inkgrid {

namespace {

/// Length of the valid UTF-8 sequence at the start of `s`, or 0 (RFC 3629: no overlong forms,
/// no surrogates, nothing above U+10FFFF).
std::size_t utf8_sequence_length(std::string_view s) {
    const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(s[i]); };
    const unsigned char lead = byte(0);
    std::size_t length = 0;
    unsigned char low = 0x80, high = 0xBF; // allowed range of the second byte
    if (lead >= 0xC2 && lead <= 0xDF)
        length = 2;
    else if (lead >= 0xE0 && lead <= 0xEF) {
        length = 3;
        if (lead == 0xE0) low = 0xA0;
        if (lead == 0xED) high = 0x9F;
    } else if (lead >= 0xF0 && lead <= 0xF4) {
        length = 4;
        if (lead == 0xF0) low = 0x90;
        if (lead == 0xF4) high = 0x8F;
    } else
        return 0;
    if (s.size() < length || byte(1) < low || byte(1) > high) return 0;
    for (std::size_t i = 2; i < length; ++i)
        if (byte(i) < 0x80 || byte(i) > 0xBF) return 0;
    return length;
}

void append_escaped(std::string& out, unsigned char c) {
    char hex[5];
    std::snprintf(hex, sizeof hex, "\\x%02X", c);
    out += hex;
}

} // namespace

std::string printable(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (std::size_t i = 0; i < text.size();) {
        const auto c = static_cast<unsigned char>(text[i]);
        if (c < 0x80) {
            if (c < 0x20 || c == 0x7F)
                append_escaped(out, c);
            else
                out += char(c);
            ++i;
        } else if (const std::size_t n = utf8_sequence_length(text.substr(i))) {
            out.append(text.substr(i, n));
            i += n;
        } else {
            append_escaped(out, c);
            ++i;
        }
    }
    return out;
}

std::string quote(std::string_view text, std::size_t max_bytes) {
    // Cut on a character boundary: step back over UTF-8 continuation bytes.
    std::size_t cut = text.size();
    if (cut > max_bytes) {
        cut = max_bytes;
        while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
    }
    // Built with append: GCC 12 warns falsely (-Wrestrict) on "\"" + std::string.
    std::string out("\"");
    out.append(printable(text.substr(0, cut)));
    if (cut < text.size()) out.append("...");
    return out.append("\"");
}

} // namespace inkgrid
