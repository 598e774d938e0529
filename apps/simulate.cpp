// `backsub simulate`: every input is checked before any output file exists; outputs are written
// under temporary names and renamed only after the whole run succeeded.

#include <signal.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>

#include <backsub/control.h>
#include <backsub/detail/finite.h>

#include "cli.h"
#include "input.h"
#include "interrupt.h"
#include "output_file.h"
#include "progress.h"
#include "report.h"

namespace backsub::cli {
namespace {

using Clock = std::chrono::steady_clock;

void checkOutputPaths(const Options& o) {
  for (const auto& [option, path] : {std::pair<const char*, const std::string&>{"--out", o.outPath},
                                     {"--final", o.finalPath}}) {
    std::error_code ec;
    if (!path.empty() && std::filesystem::is_directory(path, ec)) {
      throw UsageError(std::string(option) + ": '" + path + "' is a directory");
    }
  }
  refuseOverlappingFiles({{"--out", o.outPath}, {"--final", o.finalPath}},
                         {{"the scenario", o.scenarioPath}});
}

// A run whose energy or momentum is not finite has not computed anything meaningful, even when
// the state itself still is (gravity.mu = 1e308 overflows the potential energy).
void requireFiniteDiagnostics(const Diagnostics& d, double t) {
  const std::pair<const char*, bool> checks[] = {
      {"total energy", std::isfinite(d.totalEnergy)},
      {"angular momentum", d.angularMomentum_N.allFinite()},
      {"rotational energy", std::isfinite(d.rotationalEnergy)},
      {"rotational angular momentum", d.rotationalAngularMomentum_N.allFinite()},
      {"orbital energy", std::isfinite(d.orbitalEnergy)},
      {"orbital angular momentum", d.orbitalAngularMomentum_N.allFinite()}};
  for (const auto& [name, finite] : checks) {
    if (!finite) {
      throw std::runtime_error(std::string("the ") + name + " became non-finite at t = " +
                               formatRoundTrip(t) + " s");
    }
  }
}

// Closed loop: after the diagnostics, u_<name> for every input control.inputs names (SPEC 7),
// then the work the inputs and the dampers have done since t = 0 (InputWork).
std::vector<std::string> csvColumns(const Model& model, const ControlSettings& control) {
  std::vector<std::string> columns{"t"};
  const std::vector<std::string> state = model.layout().stateNames();
  columns.insert(columns.end(), state.begin(), state.end());
  const auto& names = diagnosticColumnNames();
  columns.insert(columns.end(), names.begin(), names.end());
  if (control.type != ControlSettings::Kind::kNone) {
    for (const std::string& input : control.inputs) columns.push_back("u_" + input);
    columns.emplace_back(kInputWorkColumn);
    columns.emplace_back(kDamperWorkColumn);
  }
  return columns;
}

// Shortest round-trip form: exact, and about half the size of "%.17g".
void appendNumber(std::string* line, double v) {
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  if (!line->empty()) line->push_back(',');
  line->append(buf, end);
}

std::string csvRow(double t, const Eigen::VectorXd& x, const Diagnostics& d, const std::vector<double>& extra) {
  std::string line;
  appendNumber(&line, t);
  for (Eigen::Index i = 0; i < x.size(); ++i) appendNumber(&line, x(i));
  for (double v : diagnosticColumns(d)) appendNumber(&line, v);
  for (double v : extra) appendNumber(&line, v);
  line.push_back('\n');
  return line;
}

std::string join(const std::vector<std::string>& items) {
  std::string line;
  for (const auto& item : items) line += (line.empty() ? "" : ",") + item;
  return line + "\n";
}

}  // namespace

int runSimulate(const Options& o) {
  // 1. Everything that can be wrong with the input, before any file is created.
  const Input input = loadInput(o.scenarioPath);
  checkOutputPaths(o);
  const Scenario& scenario = input.scenario;
  const Model model = buildModel(scenario);
  Eigen::VectorXd x = initialState(scenario, model);
  const ScenarioControl control = makeControl(scenario.control, model);
  std::vector<Eigen::Index> controlled;  // the CSV's u_ columns
  for (const std::string& name : scenario.control.inputs) controlled.push_back(model.inputs().find(name));
  const SimdTarget simd = simdTarget(o);

  // 2. Outputs under temporary names; their destructors remove them if anything below throws,
  // a signal included once the guard is in place.
  const InterruptGuard interruptGuard;
  std::optional<AtomicOutputFile> csv, final;
  if (!o.outPath.empty()) {
    csv.emplace(o.outPath);
    csv->write(join(csvColumns(model, scenario.control)));
  }
  if (!o.finalPath.empty()) final.emplace(o.finalPath);

  // 3. The run.
  SimulationReport report;
  report.scenarioName = input.name;
  report.method = o.method;
  report.outPath = o.outPath;
  report.finalPath = o.finalPath;
  const SimulationSettings& sim = scenario.simulation;
  Clock::duration outputTime{};
  report.inputNames = model.inputs().names();
  {
    Evaluator evaluator(model, o.method, simd);
    std::optional<InputWork> work;
    if (control.controller) work.emplace(model);
    std::vector<double> extra(controlled.size() + 2);
    ProgressBar progress(sim.duration);
    const OutputCallback onOutput = [&](double t, const Eigen::VectorXd& state) {
      const auto start = Clock::now();
      if (!backsub::detail::allEntriesFinite(state)) {
        throw std::runtime_error("the simulation diverged: non-finite state at t = " +
                                 formatRoundTrip(t) + " s");
      }
      const Diagnostics d = diagnostics(model, state);
      requireFiniteDiagnostics(d, t);
      report.conservation.add(d);
      if (control.controller) {
        for (std::size_t i = 0; i < controlled.size(); ++i) extra[i] = evaluator.inputs()(controlled[i]);
        extra[controlled.size()] = work->work();
        extra[controlled.size() + 1] = work->damperWork();
      }
      if (csv) csv->write(csvRow(t, state, d, control.controller ? extra : std::vector<double>{}));
      report.finalTime = t;
      progress.update(t);
      outputTime += Clock::now() - start;
      return true;
    };
    const auto start = Clock::now();
    if (control.controller) {
      ControlLoop loop = control.loop;
      loop.work = &*work;
      report.stats = integrate(evaluator, sim.integrator, sim.duration, sim.outputEvery, &x, onOutput,
                               loop, &gInterrupted);
      report.inputWork = work->work();
    } else {
      report.stats = integrate(evaluator, sim.integrator, sim.duration, sim.outputEvery, &x, onOutput,
                               &gInterrupted);
    }
    report.wallTime = std::chrono::duration<double>(Clock::now() - start).count();
  }
  report.outputTime = std::chrono::duration<double>(outputTime).count();
  if (gInterrupted) throw std::runtime_error("interrupted; no output written");
  if (!x.allFinite()) throw std::runtime_error("the simulation diverged: non-finite final state");

  // 4. Outputs complete: close both before renaming either, so a write error leaves neither.
  report.warnings = conservationWarnings(scenario, report.conservation);
  report.finalScenario = scenario;
  setInitialState(&report.finalScenario, model, x);
  if (final) final->write(scenarioToJson(report.finalScenario));
  AtomicOutputFile::commitAll({csv ? &*csv : nullptr, final ? &*final : nullptr});

  if (o.json) {
    std::cout << toJsonText(reportJson(report), NumberFormat::kShortest);
  } else {
    printReport(report, std::cout);
  }
  return 0;
}

}  // namespace backsub::cli
