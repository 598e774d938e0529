#include "input.h"

#include <iostream>
#include <iterator>

#include "default_scenario.h"

namespace backsub::cli {

Input loadInput(const std::string& path) {
  if (path.empty()) return {kDefaultScenarioName, parseScenario(defaultScenarioJson(), "built-in default")};
  if (path == "-") {
    const std::string text{std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>()};
    return {"<stdin>", parseScenario(text, "<stdin>")};
  }
  return {path, loadScenario(path)};
}

}  // namespace backsub::cli
