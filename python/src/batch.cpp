// batch_rollout(): many Systems of one structure through the C++ batch rollout (docs/batch.md)
// with the GIL released, into NumPy arrays. with_overrides(): a System with scenario field paths
// overridden, by the same code as `backsub batch --overrides` (detail/overrides.h). The path
// functions (path_steps, expand_path, entry_paths, state_paths) are the library's (paths.h), so
// that campaigns read the same path language.
//
// The applied parameters are read back from the BatchModel's own rows (the values the lanes
// integrate), not from the scenarios: a dispersion that never reached the model shows up there.

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include <backsub/batch.h>
#include <backsub/detail/json_document.h>
#include <backsub/detail/overrides.h>
#include <backsub/detail/scenario_document.h>
#include <backsub/errors.h>
#include <backsub/limits.h>
#include <backsub/paths.h>
#include <backsub/scenario.h>
#include <backsub/simd.h>

#include "core.h"
#include "interrupt.h"

namespace backsub::python {
namespace {

using Json = nlohmann::json;

template <typename T>
py::array_t<T> zeros(std::vector<py::ssize_t> shape) {
  py::array_t<T> a(shape);
  std::fill(a.mutable_data(), a.mutable_data() + a.size(), T{});
  return a;
}

// What results may take in memory: BACKSUB_MAX_RESULT_BYTES, or half of the smaller of the
// physical memory and the address-space limit (as the CLI).
std::size_t maxResultBytes() {
  return resultByteLimit(std::getenv(kMaxResultBytesVariable));
}


// The metrics requests of a list of dicts {"kind": name, "input": name, "coordinate": state name
// or path, "band_deg": number}, checked against the first system's structure.
std::vector<MetricRequest> metricRequests(const py::list& metrics, const Model& model) {
  std::vector<MetricRequest> out;
  const std::vector<std::string> names = model.layout().stateNames();
  const std::vector<std::string> paths = statePaths(model.layout());
  for (std::size_t k = 0; k < metrics.size(); ++k) {
    const std::string where = "metrics[" + std::to_string(k) + "]";
    if (!py::isinstance<py::dict>(metrics[k])) throw InputError(where + ": must be a dict");
    const py::dict d = metrics[k].cast<py::dict>();
    for (const auto& [key, value] : d) {
      const std::string name = py::str(key);
      if (name != "kind" && name != "input" && name != "coordinate" && name != "band_deg") {
        throw InputError(where + "." + name + ": unknown field (kind, input, coordinate, band_deg)");
      }
    }
    MetricRequest r;
    if (!d.contains("kind")) throw InputError(where + ".kind: missing");
    const std::string kind = py::str(d["kind"]);
    if (!parseMetricKindName(kind, &r.kind)) {
      std::string known;
      for (int i = 0; i < kNumMetricKinds; ++i) known += std::string(i ? ", " : "") + metricKindName(static_cast<MetricKind>(i));
      throw InputError(where + ".kind: unknown metric \"" + kind + "\" (known: " + known + ")");
    }
    const char* subject = metricSubject(r.kind);
    for (const char* field : {"input", "coordinate"}) {
      if (d.contains(field) && (!subject || std::string(subject) != field)) {
        throw InputError(where + "." + field + ": " + kind + " takes no " + field);
      }
    }
    if (subject && !d.contains(subject)) throw InputError(where + "." + subject + ": missing (" + kind + " needs one)");
    if (subject && std::string(subject) == "input") {
      const std::string name = py::str(d["input"]);
      r.index = model.inputs().find(name);
      if (r.index < 0) throw InputError(where + ".input: unknown input \"" + name + "\" (System.input_names)");
    } else if (subject) {
      const std::string name = py::str(d["coordinate"]);
      for (std::size_t j = 0; j < names.size(); ++j) {
        if (names[j] == name || paths[j] == name) r.index = static_cast<Eigen::Index>(j);
      }
      if (r.index < 0) throw InputError(where + ".coordinate: unknown state \"" + name + "\"");
    }
    if (r.kind == MetricKind::kSettlingTime) {
      if (!d.contains("band_deg")) throw InputError(where + ".band_deg: missing (settling_time needs the band)");
      r.band = d["band_deg"].cast<double>();
    } else if (d.contains("band_deg")) {
      throw InputError(where + ".band_deg: " + kind + " takes no band");
    }
    checkMetricRequest(r, model.layout(), model.inputs().size(), where);
    out.push_back(r);
  }
  return out;
}

py::dict batchRollout(const std::vector<std::shared_ptr<System>>& systems, unsigned threads,
                      const std::optional<std::string>& simd, bool histories, const py::list& metrics,
                      bool summaries) {
  if (systems.empty()) throw InputError("systems: must not be empty");
  for (std::size_t i = 0; i < systems.size(); ++i) {
    if (!systems[i]) throw InputError("systems[" + std::to_string(i) + "]: must be a System, is None");
  }
  const SimulationSettings& sim = systems.front()->scenario.simulation;
  BatchModel batch;
  checkBatchMemory(*systems.front()->model, systems.size(), batchOutputCount(sim), histories, maxResultBytes(),
                   kMaxResultBytesVariable, summaries);
  for (std::size_t i = 0; i < systems.size(); ++i) {
    const System& s = *systems[i];
    const SimulationSettings& own = s.scenario.simulation;
    if (own.integrator.kind != sim.integrator.kind || own.integrator.dt != sim.integrator.dt ||
        own.duration != sim.duration || own.outputEvery != sim.outputEvery) {
      throw InputError("systems[" + std::to_string(i) +
                       "].simulation: integrator, dt, duration and output_every must be those of systems[0]");
    }
    batch.add(*s.model, initialState(s.scenario, *s.model), s.scenario.control);  // InputError names instances[i]
  }
  BatchSettings settings;
  settings.simulation = sim;
  settings.threads = threads;
  settings.metrics = metricRequests(metrics, batch.instance(0));
  settings.simd = simd ? parseSimdTarget(*simd, "simd", /*kernelsOnly=*/true) : environmentSimdTarget(true);
  const BatchShape shape = batchShape(batch, settings);
  const auto n = static_cast<py::ssize_t>(shape.instances);
  const auto outputs = static_cast<py::ssize_t>(shape.outputs);
  const auto states = static_cast<py::ssize_t>(shape.states);

  py::dict out;
  auto finals = zeros<double>({n, states});
  auto failed = zeros<std::int64_t>({n});
  const auto inputs = static_cast<py::ssize_t>(shape.inputs);
  auto saturated = zeros<double>({n, inputs});
  BatchOutputs arrays;
  arrays.finalStates = finals.mutable_data();
  arrays.failedStep = failed.mutable_data();
  arrays.saturatedTime = saturated.mutable_data();
  if (histories) {
    auto x = zeros<double>({n, outputs, states});
    auto d = zeros<double>({n, outputs, static_cast<py::ssize_t>(BatchShape::kDiagnostics)});
    auto u = zeros<double>({n, outputs, inputs});
    arrays.states = x.mutable_data();
    arrays.diagnostics = d.mutable_data();
    arrays.inputs = u.mutable_data();
    out["states"] = x;
    out["diagnostics"] = d;
    out["inputs"] = u;
  }
  if (histories || summaries) {
    auto e = zeros<double>({n, outputs});
    arrays.pointingError = e.mutable_data();
    out["pointing_error"] = e;
  }
  if (summaries) {
    auto peak = zeros<double>({n, states});
    auto energy = zeros<double>({n});
    auto momentum = zeros<double>({n});
    arrays.peakAbsStates = peak.mutable_data();
    arrays.energyDrift = energy.mutable_data();
    arrays.momentumDrift = momentum.mutable_data();
    out["peak_abs_states"] = peak;
    out["energy_drift"] = energy;
    out["momentum_drift"] = momentum;
  }
  auto metricValues = zeros<double>({n, static_cast<py::ssize_t>(shape.metrics)});
  arrays.metrics = metricValues.mutable_data();
  out["metrics"] = metricValues;
  checkBatchControls(batch, settings);  // InputError names instances[i].control, before the GIL goes
  // Python's own SIGINT handler cannot run while the GIL is released, so on the main thread the
  // CLI's handler stops the rollout at its next step (as `backsub batch`) and KeyboardInterrupt
  // follows. Other threads (a Dask worker's) leave the process's handlers alone.
  py::object threading = py::module_::import("threading");
  std::optional<cli::InterruptGuard> guard;
  if (threading.attr("current_thread")().is(threading.attr("main_thread")())) {
    guard.emplace();
    settings.stopRequested = &cli::gInterrupted;
  }
  BatchStats stats;
  {
    py::gil_scoped_release release;  // the arrays' buffers stay owned by `out`
    stats = batchRollout(batch, settings, arrays);
  }
  guard.reset();
  if (stats.stopped) {
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }
  out["t"] = batchOutputTimes(settings);
  out["final_states"] = finals;
  out["failed_step"] = failed;
  out["state_names"] = statePaths(batch.layout());
  out["input_names"] = batch.instance(0).inputs().names();
  out["saturated_time"] = saturated;
  out["controlled"] = stats.controlled;

  // Read back: every parameter row and load row and the initial state, per instance.
  const std::vector<std::string> names = parameterPaths(batch.instance(0));
  std::vector<const std::vector<double>*> rows;
  for (int b = 0; b < detail::kNumBlocks; ++b) {
    for (const auto& r : batch.params(b)) rows.push_back(&r);
  }
  for (const auto& r : batch.loads()) rows.push_back(&r);
  if (rows.size() != names.size()) throw std::logic_error("batch_rollout: parameter rows and names differ");
  auto params = zeros<double>({n, static_cast<py::ssize_t>(rows.size())});
  auto p = params.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < rows.size(); ++k) p(i, static_cast<py::ssize_t>(k)) = (*rows[k])[static_cast<std::size_t>(i)];
  }
  auto x0 = zeros<double>({n, states});
  auto x = x0.mutable_unchecked<2>();
  for (py::ssize_t j = 0; j < states; ++j) {
    for (py::ssize_t i = 0; i < n; ++i) x(i, j) = batch.initialStates()[static_cast<std::size_t>(j)][static_cast<std::size_t>(i)];
  }
  out["parameter_names"] = names;
  out["parameters"] = params;
  out["initial_states"] = x0;
  out["simd"] = simdTargetName(stats.simd);
  out["threads"] = stats.threads;
  out["steps"] = stats.steps;
  return out;
}

// The system's scenario as a document, made on first use and kept (System::document), with the GIL
// held: nothing else writes it; the caller keeps its own shared_ptr copy once the GIL is released.
std::shared_ptr<const Json> nominalDocument(const System& s) {
  if (!s.document) s.document = std::make_shared<const Json>(Json::parse(scenarioToJson(s.scenario)));
  return s.document;
}

std::shared_ptr<System> withOverrides(const System& s, const std::string& overrides, const std::string& where) {
  const std::shared_ptr<const Json> nominal = nominalDocument(s);
  // The parse, validation and build touch no Python object: other threads of this process (a
  // LocalCluster's event loop) run meanwhile. A campaign's start-up did not get measurably faster
  // for it: the check and the workers' imports are CPU-bound on two cores (docs/benchmarks.md).
  py::gil_scoped_release release;
  const Json o = backsub::detail::parseDocument(overrides, where + ": overrides");
  const Json doc = detail::applyOverrides(*nominal, o, where);
  try {
    auto [scenario, model] = detail::parseScenarioAndModel(doc, where);
    return std::make_shared<System>(std::move(scenario), std::move(model));
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
}

// with_overrides' checks of the control section alone, for overrides of control fields only: the
// nominal control section with them applied, read into a copy of the scenario and checked against
// the system's model (detail::validateControl), the same messages; no System is built. A campaign
// whose controller is dispersed checks every run so before the first starts.
void checkControlOverrides(const System& s, const std::string& overrides, const std::string& where) {
  const std::shared_ptr<const Json> nominal = nominalDocument(s);
  py::gil_scoped_release release;
  const Json o = backsub::detail::parseDocument(overrides, where + ": overrides");
  Json section = Json::object();
  if (const auto c = nominal->find("control"); c != nominal->end()) section["control"] = *c;
  const Json doc = detail::applyOverrides(section, o, where);
  Scenario scenario = s.scenario;
  try {
    if (const auto c = doc.find("control"); c != doc.end()) detail::readSectionFields(*c, "control", &scenario);
    detail::validateControl(scenario, *s.model);
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
}

}  // namespace

void bindBatch(py::module_& m) {
  m.def("batch_rollout", &batchRollout, py::arg("systems"), py::arg("threads") = 1,
        py::arg("simd") = py::none(), py::arg("histories") = true, py::arg("metrics") = py::list(),
        py::arg("summaries") = false,
        "Integrates every System (one structure, rk4, the simulation settings of systems[0]) in one "
        "C++ batch rollout with the GIL released, each closed loop under its scenario's control "
        "section. Returns a dict of NumPy arrays: t (outputs), states, diagnostics and inputs "
        "(instance, output, ...; only with histories), final_states, failed_step, saturated_time "
        "(instance, input), initial_states, parameters (instance, parameter: read back from the "
        "batch model), parameter_names and state_names (scenario paths), input_names, controlled "
        "(instances with a controller), simd, threads, steps; pointing_error (instance, output; "
        "degrees, with histories or summaries) and metrics (instance, metric): the values of `metrics`, a "
        "list of {kind, input | coordinate, band_deg} dicts (docs/batch.md, Metrics) accumulated at "
        "every step, NaN for a failed instance. With summaries, over the outputs without keeping "
        "them (NaN for a failed instance): peak_abs_states (instance, state: the largest |value|), "
        "energy_drift and momentum_drift (instance: the largest |E(t) - E(0)| and |H_N(t) - H_N(0)|).");
  m.def("metric_kinds", [] {
          py::dict out;
          for (int i = 0; i < kNumMetricKinds; ++i) {
            const auto kind = static_cast<MetricKind>(i);
            const char* subject = metricSubject(kind);
            const char* units = metricUnits(kind);
            out[metricKindName(kind)] = py::make_tuple(subject ? py::object(py::str(subject)) : py::object(py::none()),
                                                       units ? py::object(py::str(units)) : py::object(py::none()));
          }
          return out;
        },
        "The metrics batch_rollout computes: {kind: (what it names: \"input\", \"coordinate\" or None, "
        "units or None for those of its input or coordinate)}.");
  m.def("check_batch_memory", [](const System& s, std::size_t instances, bool histories, bool summaries) {
          checkBatchMemory(*s.model, instances, batchOutputCount(s.scenario.simulation), histories, maxResultBytes(),
                           kMaxResultBytesVariable, summaries);
        }, py::arg("system"), py::arg("instances"), py::arg("histories") = true, py::arg("summaries") = false,
        "Raises InputError, with the figure, when a batch_rollout of `instances` Systems like `system` "
        "(with those histories and summaries) would take more memory than BACKSUB_MAX_RESULT_BYTES "
        "(default: half of the machine's).");
  m.def("output_count", [](const System& s) { return batchOutputCount(s.scenario.simulation); }, py::arg("system"),
        "How many outputs a batch_rollout of `system` keeps (its simulation settings).");
  m.def("check_json_file", [](const std::string& path) {
          const char* limit = std::getenv("BACKSUB_MAX_SCENARIO_BYTES");
          std::string text = backsub::detail::readDocumentText(
              path, parseByteLimit(limit, "BACKSUB_MAX_SCENARIO_BYTES", kDefaultMaxScenarioBytes));
          backsub::detail::parseDocument(text, path);
          return text;
        }, py::arg("path"),
        "The text of a JSON file that passes the scenario loader's limits (size: "
        "BACKSUB_MAX_SCENARIO_BYTES, NUL bytes, nesting depth, duplicate keys); InputError naming "
        "the file and the problem otherwise.");
  m.def("max_result_bytes", &maxResultBytes,
        "What results may take in memory: BACKSUB_MAX_RESULT_BYTES, or half of the smaller of the "
        "physical memory and the address-space limit.");
  m.def("state_paths", [](const System& s) { return statePaths(s.model->layout()); }, py::arg("system"),
        "The scenario paths of the state entries (as batch_rollout's state_names).");
  m.def("path_steps", [](const std::string& path, const std::string& where, bool everyIndex) {
          py::list out;
          for (const PathStep& step : parsePath(path, where, everyIndex)) {
            switch (step.kind) {
              case PathStep::Kind::kMember: out.append(py::str(step.member)); break;
              case PathStep::Kind::kIndex: out.append(py::int_(step.index)); break;
              case PathStep::Kind::kEveryIndex: out.append(py::none()); break;
            }
          }
          return out;
        }, py::arg("path"), py::arg("where"), py::arg("every_index") = false,
        "The steps of a scenario field path (\"hinged_rigid_bodies[0].k\" -> "
        "[\"hinged_rigid_bodies\", 0, \"k\"]; [*] is None where every_index allows it); InputError "
        "starting with `where` for anything that is not a field path.");
  m.def("expand_path", [](const std::string& scenario, const std::string& path, const std::string& where) {
          return detail::expandPath(backsub::detail::parseDocument(scenario, where), path, where);
        }, py::arg("scenario"), py::arg("path"), py::arg("where"),
        "The concrete field paths `path` stands for in a scenario (JSON text): each [*] expanded over "
        "the elements of its array; InputError starting with `where` when what a [*] follows is "
        "missing or not an array.");
  m.def("entry_paths", [](const std::string& path, const std::vector<std::size_t>& shape) {
          return entryPaths(path, shape);
        }, py::arg("path"), py::arg("shape"),
        "The field paths of every entry of a value of `shape` at `path`, in C order: path, "
        "path[i] or path[i][j] (the names of batch and campaign parameters).");
  // The widest lane group of any batch target (AVX-512: 8 instances): a campaign's batches are
  // multiples of it, so that no lane group is padded on any worker.
  int lanes = 1;
  for (SimdTarget t : simdTargets()) lanes = std::max(lanes, simdLanes(t));
  m.attr("BATCH_LANES_MAX") = lanes;
  m.def("check_control_overrides", &checkControlOverrides, py::arg("system"), py::arg("overrides"),
        py::arg("where"),
        "Raises InputError as with_overrides(system, overrides, where) would for its control section, "
        "where `overrides` (JSON text) sets control fields only; builds no System.");
  m.def("with_overrides", &withOverrides, py::arg("system"), py::arg("overrides"), py::arg("where"),
        "A new System: `system`'s scenario with overrides (JSON text: an object of field paths, "
        "as `backsub batch --overrides`) applied and validated; InputError messages start with `where`.");
}

}  // namespace backsub::python
