#include "input.h"

#include <cerrno>
#include <cstdlib>
#include <iostream>

#include "default_scenario.h"

namespace backsub::cli {
namespace {

// The loader's size limit, raised (or lowered) by BACKSUB_MAX_SCENARIO_BYTES.
std::size_t maxScenarioBytes() {
  const char* text = std::getenv("BACKSUB_MAX_SCENARIO_BYTES");
  if (!text || !*text) return kDefaultMaxScenarioBytes;
  char* end = nullptr;
  errno = 0;
  const unsigned long long value = std::strtoull(text, &end, 10);
  if (*end != '\0' || errno != 0 || value == 0 || text[0] == '-') {
    throw InputError(std::string("BACKSUB_MAX_SCENARIO_BYTES: must be a positive number of bytes, is '") +
                     text + "'");
  }
  return static_cast<std::size_t>(value);
}

}  // namespace

Input loadInput(const std::string& path) {
  if (path.empty()) return {kDefaultScenarioName, parseScenario(defaultScenarioJson(), "built-in default")};
  if (path == "-") {
    return {"<stdin>", parseScenario(readScenarioText(std::cin, "<stdin>", maxScenarioBytes()), "<stdin>")};
  }
  return {path, loadScenario(path, maxScenarioBytes())};
}

}  // namespace backsub::cli
