// `backsub batch`: one scenario, many instances (a file of per-instance overrides, or built-in
// random dispersions), one batch rollout, one NetCDF-4 file (docs/batch.md, docs/batch-file.md).
// Every instance is built and validated before the output file exists.

#include <nlohmann/json.hpp>

#include <backsub/detail/json_document.h>
#include <backsub/detail/overrides.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>

#include <backsub/batch.h>
#include <backsub/limits.h>
#include <backsub/paths.h>

#include "batch_file.h"
#include "cli.h"
#include "input.h"
#include "interrupt.h"
#include "output_file.h"

namespace backsub::cli {
namespace {

using Json = nlohmann::json;

// Built-in dispersions (docs/batch.md): instance 0 is the nominal scenario; every other one has
// each mass scaled by 1 + 0.01 z, each hub rate component shifted by 0.001 z rad/s and each
// effector coordinate by 0.01 z (rad or m), z ~ N(0, 1) from std::mt19937_64(seed).
std::vector<Json> dispersions(const Json& nominal, long count, unsigned long long seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> z;
  std::vector<Json> all;
  for (long n = 0; n < count; ++n) {
    const double on = n == 0 ? 0.0 : 1.0;
    Json o = Json::object();
    o["hub.mass"] = nominal["hub"]["mass"].get<double>() * (1 + on * 0.01 * z(rng));
    Json omega = nominal["hub"]["omega_BN_B"];
    for (auto& w : omega) w = w.get<double>() + on * 0.001 * z(rng);
    o["hub.omega_BN_B"] = omega;
    forEachEffectorType([&](auto tag) {
      using E = typename decltype(tag)::Effector;
      if (!nominal.contains(E::kListName)) return;
      const Json& list = nominal[E::kListName];
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string at = elementPath(E::kListName, i);
        if (list[i].contains("mass")) o[memberPath(at, "mass")] = list[i]["mass"].get<double>() * (1 + on * 0.01 * z(rng));
        for (const char* q : E::kCoordNames) {
          const double q0 = list[i].contains(q) ? list[i][q].get<double>() : 0.0;
          o[memberPath(at, q)] = q0 + on * 0.01 * z(rng);
        }
      }
    });
    all.push_back(std::move(o));
  }
  return all;
}

std::vector<Json> overridesFromFile(const std::string& path) {
  Json doc;
  try {
    doc = backsub::detail::loadDocument(path, maxScenarioBytes());
  } catch (const InputError& e) {  // a field path alone would not say which file
    const std::string what = e.what();
    if (what.rfind(path + ":", 0) == 0) throw;
    throw InputError(path + ": " + what);
  }
  if (!doc.is_object() || !doc.contains("instances") || !doc["instances"].is_array() || doc["instances"].empty()) {
    throw InputError(path + ": instances: must be a non-empty array of objects of field paths");
  }
  return doc["instances"].get<std::vector<Json>>();
}

// What an instance may change: the model's values, never the run (one simulation section for the
// whole batch) nor the structure (every instance has the nominal's effectors).
void checkInstance(const Json& overrides, const Scenario& nominal, const Scenario& instance,
                   const std::string& where) {
  for (const auto& [path, value] : overrides.items()) {
    if (parsePath(path, where).front().member == "simulation") {
      throw InputError(where + ": '" + path + "': the simulation settings are the batch's, not an "
                       "instance's (set them in the scenario)");
    }
  }
  for (const char* list : effectorListNames()) {
    const std::size_t n0 = effectorCount(nominal, list), n = effectorCount(instance, list);
    if (n != n0) {
      throw InputError(where + ": has " + std::to_string(n) + " " + list + ", the scenario has " +
                       std::to_string(n0) + " (instances share the scenario's structure)");
    }
  }
  if ((nominal.mu == 0) != (instance.mu == 0)) {
    throw InputError(where + ": gravity.mu: turns gravity " + (instance.mu == 0 ? "off" : "on") +
                     " (instances share the scenario's structure)");
  }
}

}  // namespace

int runBatch(const Options& o) {
  // 1. Every instance, built and validated, before the output file exists.
  const Input input = loadInput(o.scenarioPath);
  BatchSettings settings;
  settings.simulation = input.scenario.simulation;
  std::size_t outputs = 0;  // the size is known before any instance exists: refused early
  try {
    outputs = batchOutputCount(settings.simulation);
  } catch (const InputError& e) {
    throw InputError(input.name + ": " + e.what());
  }
  refuseOverlappingFiles({{"--out", o.outPath}},
                         {{"the scenario", o.scenarioPath}, {"--overrides", o.overridesPath}});
  settings.threads = o.threads;
  settings.simd = simdTarget(o, /*kernelsOnly=*/true);
  // Refuse what cannot fit at once.
  const Model nominalModel = buildModel(input.scenario);
  const std::size_t limit = maxResultBytes();
  const auto checkMemory = [&](std::size_t instances) {
    checkBatchMemory(nominalModel, instances, outputs, true, limit, kMaxResultBytesVariable);
  };
  const Json nominal = Json::parse(scenarioToJson(input.scenario));
  std::vector<Json> overrides;
  if (o.overridesPath.empty()) {
    checkMemory(static_cast<std::size_t>(o.count));
    overrides = dispersions(nominal, o.count, o.seed);
  } else {
    overrides = overridesFromFile(o.overridesPath);
    checkMemory(overrides.size());
  }
  const std::string source = o.overridesPath.empty() ? "dispersions" : o.overridesPath;

  BatchModel batch;
  std::vector<std::string> names;  // varied fields, in order of first appearance
  std::vector<std::vector<std::pair<std::string, double>>> values;
  for (std::size_t i = 0; i < overrides.size(); ++i) {
    const std::string where = source + ": instances[" + std::to_string(i) + "]";
    const Json doc = detail::applyOverrides(nominal, overrides[i], where);
    std::optional<Scenario> s;
    std::optional<Model> m;
    try {
      s = parseScenario(doc.dump(), where);
      m = buildModel(*s);
    } catch (const InputError& e) {
      throw InputError(where + ": " + e.what());
    }
    checkInstance(overrides[i], input.scenario, *s, where);
    try {
      batch.add(*m, initialState(*s, *m), s->control);
    } catch (const InputError& e) {  // names instances[i] itself
      throw InputError(source + ": " + e.what());
    }
    values.emplace_back();
    for (const auto& [path, value] : overrides[i].items()) {
      for (const auto& entry : detail::flattenNumbers(doc[detail::pointerOf(path, where)], path)) values.back().push_back(entry);
    }
    for (const auto& [name, v] : values.back()) {
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    }
  }

  const BatchShape shape = batchShape(batch, settings);
  try {
    checkBatchControls(batch, settings);
  } catch (const InputError& e) {  // names instances[i].control
    throw InputError(source + ": " + e.what());
  }

  // 2. The run, with the output under a temporary name.
  const InterruptGuard interruptGuard;
  AtomicOutputFile out(o.outPath);
  std::vector<double> states(shape.instances * shape.outputs * shape.states);
  std::vector<double> diags(shape.instances * shape.outputs * BatchShape::kDiagnostics);
  std::vector<double> finals(shape.instances * shape.states);
  std::vector<std::int64_t> failed(shape.instances);
  std::vector<double> inputs(shape.instances * shape.outputs * shape.inputs), saturated(shape.instances * shape.inputs);
  settings.stopRequested = &gInterrupted;
  BatchFileContents c;
  BatchOutputs arrays;
  arrays.states = states.data();
  arrays.diagnostics = diags.data();
  arrays.inputs = inputs.data();
  arrays.saturatedTime = saturated.data();
  arrays.finalStates = finals.data();
  arrays.failedStep = failed.data();
  c.stats = batchRollout(batch, settings, arrays);
  if (c.stats.stopped || gInterrupted) throw std::runtime_error("interrupted; no output written");

  // 3. The file.
  c.model = &batch;
  c.settings = settings;
  c.times = batchOutputTimes(settings);
  c.states = &states;
  c.diagnostics = &diags;
  c.finalStates = &finals;
  c.failedStep = &failed;
  c.inputs = &inputs;
  c.saturatedTime = &saturated;
  c.parameterNames = names;
  c.parameters.assign(shape.instances * names.size(), std::nan(""));
  for (std::size_t i = 0; i < values.size(); ++i) {
    for (const auto& [name, v] : values[i]) {
      const auto k = static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
      c.parameters[i * names.size() + k] = v;
    }
  }
  c.attributes["scenario"] = scenarioToJson(input.scenario);
  c.attributes["scenario_source"] = input.name;
  c.attributes["instances_source"] =
      o.overridesPath.empty() ? "dispersions, seed " + std::to_string(o.seed) : o.overridesPath;
  out.write(batchFileBytes(c));
  AtomicOutputFile::commitAll({&out});

  std::cout << "batch       " << shape.instances << " instances of " << input.name << "\n"
            << "simd        " << simdTargetName(c.stats.simd) << ", " << c.stats.threads << " threads\n"
            << "control     " << c.stats.controlled << " instances closed loop\n"
            << "steps       " << c.stats.steps << " RK4 steps per instance, " << shape.outputs << " outputs\n"
            << "failed      " << c.stats.failed << " instances (non-finite, frozen)\n"
            << "written     " << o.outPath << "\n";
  return 0;
}

}  // namespace backsub::cli
