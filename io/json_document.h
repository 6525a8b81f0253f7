// Parsing scene JSON text into a document, within a nesting limit, with syntax errors reported at
// their line and column.
#pragma once

#include "io/json_fields.h"

#include <string>
#include <string_view>

namespace inkgrid {

/// Parses `text` (RFC 8259, strict). Throws InputError naming `file`: at "line L, column C" for a
/// syntax error, at the JSON pointer of the first array or object nested deeper than
/// limits::kMaxJsonDepth (nlohmann-json copies, compares and destroys values recursively, so a
/// 200000-deep array that parses fine would overflow the stack later).
Json parse_json_document(std::string_view text, const std::string& file);

} // namespace inkgrid
