#pragma once
// JSON output with control over how floating-point numbers are printed.

#include <nlohmann/json.hpp>
#include <string>

#include <backsub/model.h>

namespace backsub::cli {

using Json = nlohmann::ordered_json;  // keeps keys in insertion order

enum class NumberFormat {
  kSeventeenDigits,  // "%.17g", what docs/cli.md asks of `derivatives`
  kShortest          // the shortest text that reads back to the same double
};

// Indented text; arrays of numbers stay on one line. Non-finite numbers become null.
std::string toJsonText(const Json& value, NumberFormat format);

inline Json toJson(const Vec3& v) { return Json::array({v(0), v(1), v(2)}); }

}  // namespace backsub::cli
