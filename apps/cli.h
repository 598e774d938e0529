#pragma once
// The backsub command line (docs/cli.md): options, and one function per subcommand.

#include <array>
#include <cstddef>
#include <set>
#include <string>
#include <vector>

#include <backsub/errors.h>
#include <backsub/evaluator.h>

#include "method_names.h"
#include "usage_error.h"

namespace backsub::cli {

struct Options {
  std::string command;       // a command's name (kCommands in args.cpp) or "help"
  std::string scenarioPath;  // empty: the built-in default (simulate only)
  std::string outPath;       // --out
  std::string finalPath;     // --final
  Method method = Method::kBackSubstitution;
  bool json = false;
  bool closedLoop = false;  // linearize --closed-loop
  // batch
  std::string overridesPath;  // --overrides
  long count = 0;             // --count (0: not given)
  unsigned long long seed = 1;  // --seed
  unsigned threads = 0;       // --threads (0: every core)
  std::string simd;           // --simd (empty: BACKSUB_SIMD or the widest; simdTarget())
  // view
  std::string runPath;        // --run
  std::size_t frames = 2000;  // --frames
  double magnify = 1;         // --magnify
};

// One subcommand: what it accepts, its paragraph of the usage text, the rules between its
// options, and the function that runs it. The table (args.cpp) drives parsing, usage and dispatch.
struct CommandSpec {
  const char* name;
  bool scenarioRequired;
  std::array<const char*, 8> options;  // the option names it accepts (kOptions in args.cpp)
  void (*check)(const Options&, const std::set<std::string>& seen);  // after parsing; may be null
  int (*run)(const Options&);
  const char* usage;
};

// Throws UsageError (unknown subcommand or option, missing value or argument) or InputError
// (bad --method) with a one-line message.
Options parseArgs(const std::vector<std::string>& args);
const std::string& usageText();
const CommandSpec* findCommand(const std::string& name);  // null for an unknown name
// The SIMD target of back-substitution: --simd, else the environment's BACKSUB_SIMD, else the
// widest this CPU runs. `kernelsOnly` for batch, whose lanes need SIMD kernels. Throws InputError
// naming --simd or BACKSUB_SIMD.
SimdTarget simdTarget(const Options& options, bool kernelsOnly = false);

int runSimulate(const Options& options);
int runDerivatives(const Options& options);
int runValidate(const Options& options);
int runLinearize(const Options& options);
int runBatch(const Options& options);
int runView(const Options& options);

}  // namespace backsub::cli
