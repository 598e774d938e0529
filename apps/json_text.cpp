#include "json_text.h"

#include <algorithm>
#include <cmath>

#include <backsub/scenario.h>

namespace backsub::cli {
namespace {

bool isScalar(const Json& j) { return !j.is_object() && !j.is_array(); }

void write(const Json& j, NumberFormat format, const std::string& indent, std::string* out) {
  if (j.is_number_float()) {
    const double v = j.get<double>();
    if (!std::isfinite(v)) {
      *out += "null";
    } else {
      *out += format == NumberFormat::kSeventeenDigits ? format17(v) : formatRoundTrip(v);
    }
  } else if (j.is_object()) {
    if (j.empty()) {
      *out += "{}";
      return;
    }
    const std::string inner = indent + "  ";
    *out += "{";
    bool first = true;
    for (const auto& item : j.items()) {
      *out += (first ? "\n" : ",\n") + inner + Json(item.key()).dump() + ": ";
      write(item.value(), format, inner, out);
      first = false;
    }
    *out += "\n" + indent + "}";
  } else if (j.is_array()) {
    const bool inlineArray = std::all_of(j.begin(), j.end(), isScalar);
    const std::string inner = indent + "  ";
    *out += "[";
    bool first = true;
    for (const Json& e : j) {
      *out += first ? "" : ",";
      *out += inlineArray ? (first ? "" : " ") : "\n" + inner;
      write(e, format, inner, out);
      first = false;
    }
    *out += (inlineArray || j.empty()) ? "]" : "\n" + indent + "]";
  } else {
    *out += j.dump();  // integers, strings (escaped), booleans, null
  }
}

}  // namespace

std::string toJsonText(const Json& value, NumberFormat format) {
  std::string out;
  write(value, format, "", &out);
  return out + "\n";
}

}  // namespace backsub::cli
