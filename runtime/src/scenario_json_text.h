#pragma once
// Reading scenario text into a JSON document, before any field is interpreted.

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace backsub::detail {

// What a number that is not finite reads as: JSON cannot spell NaN or Infinity, but Python's json
// module writes them and an overflowing literal (1e999) is easy to produce, so both are turned
// into this string and the field reader reports them with their path like any other bad number.
inline const std::string& nonFiniteMarker() {
  static const std::string marker = "\x01non-finite number";
  return marker;
}

// Parses text into a document. Throws InputError naming `source` for malformed or empty text,
// and naming the field path for a duplicated object key (which JSON parsers silently resolve).
nlohmann::json parseDocument(std::string_view text, const std::string& source);

}  // namespace backsub::detail
