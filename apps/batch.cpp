// `backsub batch`: one scenario, many instances (a file of per-instance overrides, or built-in
// random dispersions), one batch rollout, one NetCDF-4 file (docs/batch.md, docs/batch-file.md).
// Every instance is built and validated before the output file exists.

#include <nlohmann/json.hpp>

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

#include "batch_file.h"
#include "cli.h"
#include "input.h"
#include "interrupt.h"
#include "output_file.h"
#include "overrides.h"

namespace backsub::cli {
namespace {

using Json = nlohmann::json;

// Every number of `value`, named path, path[i] or path[i][j].
void flatten(const Json& value, const std::string& path, std::vector<std::pair<std::string, double>>* out) {
  if (value.is_number()) {
    out->emplace_back(path, value.get<double>());
  } else if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i) flatten(value[i], path + "[" + std::to_string(i) + "]", out);
  }
}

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
        const std::string at = std::string(E::kListName) + "[" + std::to_string(i) + "].";
        if (list[i].contains("mass")) o[at + "mass"] = list[i]["mass"].get<double>() * (1 + on * 0.01 * z(rng));
        for (const char* q : E::kCoordNames) {
          const double q0 = list[i].contains(q) ? list[i][q].get<double>() : 0.0;
          o[at + q] = q0 + on * 0.01 * z(rng);
        }
      }
    });
    all.push_back(std::move(o));
  }
  return all;
}

std::vector<Json> overridesFromFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  Json doc;
  try {
    doc = Json::parse(text.str());
  } catch (const Json::parse_error& e) {
    throw InputError(path + ": not JSON (" + e.what() + ")");
  }
  if (!doc.is_object() || !doc.contains("instances") || !doc["instances"].is_array() || doc["instances"].empty()) {
    throw InputError(path + ": instances: must be a non-empty array of objects of field paths");
  }
  return doc["instances"].get<std::vector<Json>>();
}

}  // namespace

int runBatch(const Options& o) {
  // 1. Every instance, built and validated, before the output file exists.
  const Input input = loadInput(o.scenarioPath);
  if (input.scenario.simulation.integrator.kind != IntegratorSettings::Kind::kRK4) {
    throw InputError(input.name + ": simulation.integrator: batch runs rk4 only");
  }
  const std::optional<FileIdentity> outId = fileIdentity(o.outPath);
  for (const std::string& in : {o.scenarioPath, o.overridesPath}) {
    if (!in.empty() && outId && fileIdentity(in) == outId) {
      throw UsageError("--out names an input file ('" + in + "')");
    }
  }
  const Json nominal = Json::parse(scenarioToJson(input.scenario));
  const std::vector<Json> overrides =
      o.overridesPath.empty() ? dispersions(nominal, o.count, o.seed) : overridesFromFile(o.overridesPath);
  const std::string source = o.overridesPath.empty() ? "dispersions" : o.overridesPath;

  BatchModel batch;
  std::vector<std::string> names;  // varied fields, in order of first appearance
  std::vector<std::vector<std::pair<std::string, double>>> values;
  for (std::size_t i = 0; i < overrides.size(); ++i) {
    const std::string where = source + ": instances[" + std::to_string(i) + "]";
    const Json doc = applyOverrides(nominal, overrides[i], where);
    std::optional<Scenario> s;
    std::optional<Model> m;
    try {
      s = parseScenario(doc.dump(), where);
      m = buildModel(*s);
    } catch (const InputError& e) {
      throw InputError(where + ": " + e.what());
    }
    try {
      batch.add(*m, initialState(*s, *m));
    } catch (const InputError& e) {  // names instances[i] itself
      throw InputError(source + ": " + e.what());
    }
    values.emplace_back();
    for (const auto& [path, value] : overrides[i].items()) flatten(doc[pointerOf(path, where)], path, &values.back());
    for (const auto& [name, v] : values.back()) {
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    }
  }

  BatchSettings settings;
  const SimulationSettings& sim = input.scenario.simulation;
  settings.dt = sim.integrator.dt;
  settings.duration = sim.duration;
  settings.outputEvery = sim.outputEvery;
  settings.threads = o.threads;
  if (!o.simd.empty()) {
    SimdTarget t;
    if (!parseSimdTargetName(o.simd, &t) || t == SimdTarget::kScalar) throw UsageError("--simd: must be sse2 or avx2, is '" + o.simd + "'");
    settings.simd = selectSimdTarget(t, "--simd");
  }
  const BatchShape shape = batchShape(batch, settings);

  // 2. The run, with the output under a temporary name.
  const InterruptGuard interruptGuard;
  AtomicOutputFile out(o.outPath);
  std::vector<double> states(shape.instances * shape.outputs * shape.states);
  std::vector<double> diags(shape.instances * shape.outputs * BatchShape::kDiagnostics);
  std::vector<double> finals(shape.instances * shape.states);
  std::vector<std::int64_t> failed(shape.instances);
  settings.stopRequested = &gInterrupted;
  BatchFileContents c;
  c.stats = batchRollout(batch, settings, {states.data(), diags.data(), finals.data(), failed.data()});
  if (c.stats.stopped || gInterrupted) throw std::runtime_error("interrupted; no output written");

  // 3. The file.
  c.model = &batch;
  c.settings = settings;
  c.times = batchOutputTimes(settings);
  c.states = &states;
  c.diagnostics = &diags;
  c.finalStates = &finals;
  c.failedStep = &failed;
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
            << "steps       " << c.stats.steps << " RK4 steps per instance, " << shape.outputs << " outputs\n"
            << "failed      " << c.stats.failed << " instances (non-finite, frozen)\n"
            << "written     " << o.outPath << "\n";
  return 0;
}

}  // namespace backsub::cli
