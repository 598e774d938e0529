#pragma once

#include <string>

#include <backsub/scenario.h>

namespace backsub::cli {

struct Input {
  std::string name;  // how summaries refer to it: the path, or the built-in default
  Scenario scenario;
};

// Loads and validates a scenario: a file, "-" for standard input, or "" for the built-in default.
Input loadInput(const std::string& path);

}  // namespace backsub::cli
