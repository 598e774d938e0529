#pragma once

namespace backsub::cli {

// The text of scenarios/default.json, compiled into the binary.
const char* defaultScenarioJson();
// How summaries name it.
inline constexpr const char* kDefaultScenarioName = "built-in default (scenarios/default.json)";

}  // namespace backsub::cli
