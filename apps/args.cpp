#include <charconv>
#include <cstdlib>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>

#include <backsub/number_format.h>

#include "cli.h"

namespace backsub::cli {
namespace {

constexpr const char* kHint = " (see 'backsub --help')";

// A whole decimal number in [lo, hi], for --count, --seed, --threads and --frames.
unsigned long long parseCount(const std::string& name, const std::string& value, unsigned long long lo,
                              unsigned long long hi) {
  unsigned long long v = 0;
  bool fits = !value.empty() && value.find_first_not_of("0123456789") == std::string::npos;
  if (fits) {
    try {
      v = std::stoull(value);
    } catch (const std::out_of_range&) {
      fits = false;  // past 2^64 - 1: refused, never clamped
    }
  }
  if (!fits || v < lo || v > hi) {
    throw UsageError(name + ": must be a whole number from " + std::to_string(lo) + " to " +
                     std::to_string(hi) + ", is '" + value + "'");
  }
  return v;
}

// A finite number in [lo, hi], for --magnify.
double parseNumber(const std::string& name, const std::string& value, double lo, double hi) {
  double v = 0;
  const auto [ptr, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
  if (ec != std::errc() || ptr != value.data() + value.size() || !(v >= lo && v <= hi)) {
    throw UsageError(name + ": must be a number from " + formatRoundTrip(lo) + " to " +
                     formatRoundTrip(hi) + ", is '" + value + "'");
  }
  return v;
}

// The most instances `batch --count` makes: 16 Mi, a few GB of results for a small scenario.
constexpr unsigned long long kMaxBatchCount = 1ull << 24;

// Every option of every command, once: its name, whether it takes a value, and where it goes.
struct OptionSpec {
  const char* name;
  bool takesValue;
  void (*apply)(Options& o, const std::string& name, const std::string& value);
};

const OptionSpec kOptions[] = {
    {"--out", true, [](Options& o, const std::string&, const std::string& v) { o.outPath = v; }},
    {"--final", true, [](Options& o, const std::string&, const std::string& v) { o.finalPath = v; }},
    {"--method", true, [](Options& o, const std::string&, const std::string& v) { o.method = parseMethod(v); }},
    {"--json", false, [](Options& o, const std::string&, const std::string&) { o.json = true; }},
    {"--closed-loop", false, [](Options& o, const std::string&, const std::string&) { o.closedLoop = true; }},
    {"--overrides", true, [](Options& o, const std::string&, const std::string& v) { o.overridesPath = v; }},
    {"--count", true, [](Options& o, const std::string& n, const std::string& v) {
       o.count = static_cast<long>(parseCount(n, v, 1, kMaxBatchCount));
     }},
    {"--seed", true, [](Options& o, const std::string& n, const std::string& v) { o.seed = parseCount(n, v, 0, ~0ull); }},
    {"--threads", true, [](Options& o, const std::string& n, const std::string& v) {
       o.threads = static_cast<unsigned>(parseCount(n, v, 1, 1024));
     }},
    {"--simd", true, [](Options& o, const std::string&, const std::string& v) { o.simd = v; }},
    {"--run", true, [](Options& o, const std::string&, const std::string& v) { o.runPath = v; }},
    {"--frames", true, [](Options& o, const std::string& n, const std::string& v) {
       o.frames = static_cast<std::size_t>(parseCount(n, v, 2, 100000));
     }},
    {"--magnify", true, [](Options& o, const std::string& n, const std::string& v) {
       o.magnify = parseNumber(n, v, 1e-3, 1e6);
     }},
};

const OptionSpec* findOption(const std::string& name) {
  for (const OptionSpec& option : kOptions) {
    if (name == option.name) return &option;
  }
  return nullptr;
}

void checkBatch(const Options& o, const std::set<std::string>& seen) {
  if (o.outPath.empty()) throw UsageError("batch: --out FILE.nc is required" + std::string(kHint));
  if (o.overridesPath.empty() == (o.count == 0)) {
    throw UsageError("batch: give either --overrides FILE.json or --count N" + std::string(kHint));
  }
  if (!o.overridesPath.empty() && seen.count("--seed")) {
    throw UsageError("batch: --seed goes with --count, not --overrides" + std::string(kHint));
  }
}

void checkView(const Options& o, const std::set<std::string>&) {
  if (o.runPath.empty()) throw UsageError("view: --run RUN.csv is required" + std::string(kHint));
  if (o.outPath.empty()) throw UsageError("view: --out PAGE.html is required" + std::string(kHint));
}

// The command table: parsing, the usage text and dispatch all read it.
const CommandSpec kCommands[] = {
    {"simulate", false, {"--out", "--final", "--method", "--json", "--simd"}, nullptr, runSimulate,
     R"(  simulate [SCENARIO.json] [--out FILE.csv] [--final FILE.json] [--method M] [--json]
        [--simd scalar|sse2|avx2|avx512]
      Integrates the scenario (without a file: the built-in default, scenarios/default.json)
      and prints a summary: steps, wall time, final state, energy and momentum drift.
      --out FILE.csv     time history: t, hub states, effector states, energy and momentum
      --final FILE.json  a scenario whose initial state is the final state (to continue a run)
      --json             the summary as one JSON object on stdout
      --simd NAME        back-substitution's instruction set (default: BACKSUB_SIMD or the
                         widest; the results agree to rounding)
)"},
    // derivatives' output is JSON anyway; --json is accepted.
    {"derivatives", true, {"--method", "--json", "--simd"}, nullptr, runDerivatives,
     R"(  derivatives SCENARIO.json [--method M] [--simd scalar|sse2|avx2|avx512]
      The state derivative at the initial state, as one JSON object (17 significant digits).
      --simd NAME        as for simulate
)"},
    {"validate", true, {}, nullptr, runValidate,
     R"(  validate SCENARIO.json
      Checks the scenario file and prints "ok", or the first error.
)"},
    {"linearize", true, {"--out", "--json", "--closed-loop"}, nullptr, runLinearize,
     R"(  linearize SCENARIO.json [--json] [--out FILE.npz|FILE.mat] [--closed-loop]
      The exact linear model xDot = A x + B u at the initial state (automatic differentiation)
      and its modes: frequency, damping, mode shape, hub-rotation participation.
      --json             A, B and the modes as one JSON object (docs/linearization.md)
      --out FILE         A, B and the modes for NumPy (.npz) or MATLAB / scipy.io (.mat)
      --closed-loop      A - B K of the control section's linear_state_feedback, and its modes
)"},
    {"batch", true, {"--out", "--overrides", "--count", "--seed", "--threads", "--simd"}, checkBatch, runBatch,
     R"(  batch SCENARIO.json (--overrides FILE.json | --count N [--seed S]) --out FILE.nc
        [--threads T] [--simd sse2|avx2|avx512]
      Runs many instances of the scenario's spacecraft together (SIMD lanes and threads, RK4)
      and writes every instance's states and diagnostics to one NetCDF-4 file.
      --overrides FILE   {"instances": [{"hub.mass": 760, "hinged_rigid_bodies[0].k": 20}, ...]}
      --count N          N instances with built-in random dispersions (seed S, default 1)
      --threads T        worker threads (default: every core)
      --simd NAME        force an instruction set (default: BACKSUB_SIMD or the widest)
)"},
    {"view", true, {"--run", "--out", "--frames", "--magnify"}, checkView, runView,
     R"(  view SCENARIO.json --run RUN.csv --out PAGE.html [--frames N] [--magnify S]
      Writes one self-contained HTML page that draws the run in 3D (every body, its frame and
      hinge axis, the hub's path) with a time slider and the run's plots (docs/viewer.md).
      --run RUN.csv      what `simulate SCENARIO.json --out RUN.csv` wrote
      --frames N         at most N frames on the page (default 2000; the page says when thinned)
      --magnify S        draw spring deflections S times larger (default 1; said on the page)
)"},
};

bool isHelp(const std::string& arg) { return arg == "--help" || arg == "-h" || arg == "help"; }

bool accepts(const CommandSpec& command, const std::string& name) {
  for (const char* option : command.options) {
    if (option && name == option) return true;
  }
  return false;
}

}  // namespace

const CommandSpec* findCommand(const std::string& name) {
  for (const CommandSpec& command : kCommands) {
    if (name == command.name) return &command;
  }
  return nullptr;
}

SimdTarget simdTarget(const Options& o, bool kernelsOnly) {
  if (!o.simd.empty()) return parseSimdTarget(o.simd, "--simd", kernelsOnly);
  return simdTargetFromVariable(std::getenv(kSimdVariable), kernelsOnly).value_or(widestSimdTarget());
}

const std::string& usageText() {
  static const std::string text = [] {
    std::string t = R"(usage: backsub <command> [options]

Multibody spacecraft dynamics by back-substitution: a rigid hub with any mix of the generated
effector types. Documentation in docs/: cli.md (this command), scenario-format.md,
conventions.md (frames and physics), effector-types.md (every type).

commands:
)";
    for (const CommandSpec& command : kCommands) t += command.usage;
    t += R"(  help, --help
      This text.

options:
  --method M   backsub (default, back-substitution), householder-qr (full mass matrix,
               the paper's baseline), col-piv-qr, lu, ldlt

exit status: 0 success, 2 invalid input or usage, 1 any other failure (one line on stderr).
)";
    return t;
  }();
  return text;
}

Options parseArgs(const std::vector<std::string>& args) {
  Options options;
  if (args.empty()) throw UsageError(std::string("missing command") + kHint);
  if (isHelp(args[0])) {
    options.command = "help";
    return options;
  }
  const CommandSpec* spec = findCommand(args[0]);
  if (!spec) throw UsageError("unknown command '" + args[0] + "'" + kHint);
  options.command = spec->name;

  bool haveScenario = false;
  std::set<std::string> seen;
  for (std::size_t i = 1; i < args.size(); ++i) {
    std::string arg = args[i];
    if (arg == "--help" || arg == "-h") {
      options.command = "help";
      return options;
    }
    if (arg.size() < 2 || arg.compare(0, 2, "--") != 0 || arg == "--") {
      if (arg != "-" && arg.size() > 1 && arg[0] == '-') {
        throw UsageError("unknown option '" + arg + "' for '" + spec->name + "'" + kHint);
      }
      if (haveScenario) {
        throw UsageError("unexpected argument '" + arg + "': " + spec->name +
                         " takes one scenario file" + kHint);
      }
      options.scenarioPath = arg;
      haveScenario = true;
      continue;
    }
    // --name value or --name=value
    std::string name = arg;
    std::string value;
    bool inlineValue = false;
    if (const std::size_t eq = arg.find('='); eq != std::string::npos) {
      name = arg.substr(0, eq);
      value = arg.substr(eq + 1);
      inlineValue = true;
    }
    const OptionSpec* option = accepts(*spec, name) ? findOption(name) : nullptr;
    if (!option) throw UsageError("unknown option '" + name + "' for '" + spec->name + "'" + kHint);
    // The last of two values silently winning hides a typo in a long command line.
    if (!seen.insert(name).second) throw UsageError("option " + name + " given twice" + kHint);
    if (!option->takesValue) {
      if (inlineValue) throw UsageError("option " + name + " takes no value" + std::string(kHint));
      option->apply(options, name, value);
      continue;
    }
    if (!inlineValue) {
      if (i + 1 >= args.size()) throw UsageError("option " + name + " needs a value" + kHint);
      value = args[++i];
    }
    if (value.empty()) throw UsageError("option " + name + " needs a non-empty value" + kHint);
    if (value == "-" && name != "--method") {
      // Standard output carries the summary; /dev/stdout is there for whoever wants both mixed.
      throw UsageError("option " + name + " does not take '-' (name a file, or /dev/stdout)" + kHint);
    }
    option->apply(options, name, value);
  }
  if (spec->check) spec->check(options, seen);
  if (spec->scenarioRequired && !haveScenario) {
    throw UsageError(std::string(spec->name) + ": missing SCENARIO.json argument" + kHint);
  }
  return options;
}

}  // namespace backsub::cli
