// System: one scenario and its const model, evaluated on NumPy arrays. simulate() releases the
// GIL for the whole integration (the model is shared read-only, the evaluator is its own) and
// polls for Ctrl-C from the output callback.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <backsub/backsub.h>
#include <backsub/full_matrix.h>
#include <backsub/limits.h>
#include <backsub/linearize.h>
#include <backsub/methods.h>
#include <backsub/scenario.h>
#include <backsub/detail/scenario_document.h>

#include "core.h"
#include "interrupt.h"

namespace backsub::python {
namespace {

// A built-in controller's settings, resolved against a System's model by simulate().
struct BuiltinController {
  ControlSettings settings;
  bool allNames = false;  // LinearStateFeedback without states/inputs: every one of the model's
};

using Clock = std::chrono::steady_clock;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// The run's outputs, row by row; History's arrays are views of these buffers.
struct History {
  std::vector<double> t, states, diagnostics, inputs;
  Eigen::Index stateSize = 0, inputSize = 0;
  std::vector<std::string> inputNames;
  IntegrationStats stats;
  double wallStart = 0, wallEnd = 0;  // time.monotonic() clock (steady_clock), inside the run
};

double monotonicSeconds() {
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

Method methodFromName(const std::string& name) {
  Method method;
  if (!parseMethodName(name, &method)) {
    throw InputError("method: unknown method '" + name + "' (expected " + methodChoices() + ")");
  }
  return method;
}

Eigen::VectorXd stateFrom(const System& s, const Array& x) {
  const auto expected = static_cast<py::ssize_t>(s.model->layout().size());
  if (x.ndim() != 1 || x.shape(0) != expected) {
    std::string shape;
    for (py::ssize_t i = 0; i < x.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(x.shape(i));
    throw InputError("x: must have shape (" + std::to_string(expected) + ",), has (" + shape + ")");
  }
  return Eigen::Map<const Eigen::VectorXd>(x.data(), expected);
}

Eigen::VectorXd inputsFrom(const System& s, const Array& u) {
  const auto expected = static_cast<py::ssize_t>(s.model->inputs().size());
  if (u.ndim() != 1 || u.shape(0) != expected) {
    std::string shape;
    for (py::ssize_t i = 0; i < u.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(u.shape(i));
    throw InputError("u: must have shape (" + std::to_string(expected) + ",) (input_names), has (" + shape + ")");
  }
  return Eigen::Map<const Eigen::VectorXd>(u.data(), expected);
}

// A Python exception raised by a controller callback while the GIL was released: the error
// indicator stays set on this thread; simulate() raises it once it holds the GIL again.
struct PythonCallbackError {};

// A Python callable (t, x) -> u as a Controller: the GIL is taken for the call only. u is the
// whole input vector (input_names order).
class PythonController : public Controller {
 public:
  PythonController(py::object f, std::vector<std::string> names) : f_(std::move(f)), names_(std::move(names)) {}
  void sample(double t, const Eigen::VectorXd& x, Eigen::VectorXd* u) override {
    py::gil_scoped_acquire gil;
    try {
      const py::array_t<double> state(x.size(), x.data());
      const py::object result = f_(t, state);
      const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(result);
      if (!a || a.ndim() != 1 || a.shape(0) != u->size()) {
        throw InputError("controller: returned " +
                         (a ? "an array of shape (" + shapeText(a) + ")" : std::string("something that is not an array")) +
                         " at t = " + formatRoundTrip(t) + " s, expected " + std::to_string(u->size()) +
                         " inputs (input_names)");
      }
      for (Eigen::Index i = 0; i < u->size(); ++i) (*u)(i) = a.at(i);
    } catch (py::error_already_set& e) {
      e.restore();
      throw PythonCallbackError{};
    }
  }

 private:
  static std::string shapeText(const py::array& a) {
    std::string shape;
    for (py::ssize_t i = 0; i < a.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(a.shape(i));
    return shape;
  }
  py::object f_;
  std::vector<std::string> names_;
};

py::dict diagnosticsDict(const Diagnostics& d) {
  py::dict out;
  out["total_energy"] = d.totalEnergy;
  out["angular_momentum_N"] = Eigen::Vector3d(d.angularMomentum_N);
  out["rotational_energy"] = d.rotationalEnergy;
  out["rotational_angular_momentum_N"] = Eigen::Vector3d(d.rotationalAngularMomentum_N);
  out["orbital_energy"] = d.orbitalEnergy;
  out["orbital_angular_momentum_N"] = Eigen::Vector3d(d.orbitalAngularMomentum_N);
  out["mass"] = d.mass;
  out["r_CN_N"] = Eigen::Vector3d(d.r_CN_N);
  out["v_CN_N"] = Eigen::Vector3d(d.v_CN_N);
  out["linear_momentum_N"] = Eigen::Vector3d(d.linearMomentum_N);
  return out;
}

py::array view(py::object owner, std::vector<double>& data, std::vector<py::ssize_t> shape) {
  std::vector<py::ssize_t> strides(shape.size(), sizeof(double));
  for (std::size_t i = shape.size(); i-- > 1;) strides[i - 1] = strides[i] * shape[i];
  py::array a(py::dtype::of<double>(), shape, strides, data.data(), owner);
  // Read-only: the history is a record of the run.
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

// A keyword argument as the JSON value a scenario file would hold.
nlohmann::json jsonOf(py::handle value) {
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>();
  if (!PyFloat_Check(value.ptr()) && PyIndex_Check(value.ptr())) return value.cast<long long>();  // int, numpy integers
  return py::float_(py::reinterpret_borrow<py::object>(value)).cast<double>();  // TypeError for what is not a number
}

// The keyword settings (simulation field names; None: the scenario's) over the scenario's
// simulation section, each read by the scenario file's own reader, so named and refused as in a
// file ("simulation.integrator: unknown integrator ...").
SimulationSettings simulationWith(const SimulationSettings& base, const py::dict& fields) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [key, value] : fields) {
    if (!value.is_none()) j[key.cast<std::string>()] = jsonOf(value);
  }
  Scenario scratch;
  scratch.simulation = base;
  detail::readSectionFields(j, "simulation", &scratch);
  return scratch.simulation;
}

std::unique_ptr<History> simulate(const System& s, const py::dict& fields, const std::string& methodName,
                                  std::optional<Array> x0, py::object controller,
                                  std::optional<double> controlPeriod) {
  const SimulationSettings sim = simulationWith(s.scenario.simulation, fields);
  const IntegratorSettings& settings = sim.integrator;
  const double T = sim.duration;
  const int every = sim.outputEvery;
  const Method method = methodFromName(methodName);
  Eigen::VectorXd x = x0 ? stateFrom(s, *x0) : initialState(s.scenario, *s.model);

  // The history's size is known before the run: refuse what cannot fit at once.
  const std::size_t outputs = outputCount(sim);
  const std::size_t perOutput =
      (1 + static_cast<std::size_t>(x.size() + s.model->inputs().size()) + kNumDiagnosticColumns) * sizeof(double);
  const std::size_t bytes = saturatingProduct(outputs, perOutput);
  const std::size_t limit = resultByteLimit(std::getenv(kMaxResultBytesVariable));
  if (bytes > limit) {
    throw InputError("output_every: the history would take " + formatBytes(static_cast<double>(bytes)) + " (" +
                     std::to_string(outputs) + " outputs of " + std::to_string(x.size()) +
                     " states), more than the limit of " + formatBytes(static_cast<double>(limit)) +
                     "; output less often or raise the limit with " + kMaxResultBytesVariable);
  }

  // The controller: a callable, a built-in, or (None) the scenario's control section.
  ScenarioControl control;
  std::unique_ptr<PythonController> callback;
  if (controller.is_none()) {
    if (controlPeriod) throw InputError("control_period: given without a controller");
    control = makeControl(s.scenario.control, *s.model);
  } else if (py::isinstance<BuiltinController>(controller)) {
    const BuiltinController& builtin = controller.cast<const BuiltinController&>();
    ControlSettings c = builtin.settings;
    if (builtin.allNames) {
      c.states = s.model->layout().stateNames();
      c.inputs = s.model->inputs().names();
    }
    if (!controlPeriod) throw InputError("control_period: a controller needs its sample period");
    c.period = *controlPeriod;
    checkField("control", FieldSpec{"period", FieldShape::kNumber, gen::ParamRule::kPositive, "s", true, ""}, c.period);
    control = makeControl(c, *s.model);
  } else if (PyCallable_Check(controller.ptr())) {
    if (!controlPeriod) throw InputError("control_period: a controller needs its sample period");
    checkField("control", FieldSpec{"period", FieldShape::kNumber, gen::ParamRule::kPositive, "s", true, ""}, *controlPeriod);
    callback = std::make_unique<PythonController>(controller, s.model->inputs().names());
    control.loop.controller = callback.get();
    control.loop.period = *controlPeriod;
    control.loop.names = s.model->inputs().names();
  } else {
    throw InputError("controller: must be a callable (t, x) -> u, backsub.LinearStateFeedback or backsub.MrpPd");
  }
  if (control.loop.controller && settings.kind == IntegratorSettings::Kind::kRK4) {
    stepsPerSample(control.loop.period, settings.dt);  // InputError before the run starts
  }

  const SimdTarget simd = environmentSimdTarget();
  // Keeps the model alive even if Python drops the System while the GIL is released.
  const std::shared_ptr<const Model> model = s.model;
  auto h = std::make_unique<History>();
  h->stateSize = x.size();
  h->t.reserve(outputs);
  h->inputSize = model->inputs().size();
  h->inputNames = model->inputs().names();
  bool interrupted = false;
  bool callbackFailed = false;
  // Python's own SIGINT handler cannot run while the GIL is released, so on the main thread the
  // CLI's handler stops the run at its next step, and KeyboardInterrupt follows (as batch_rollout).
  py::object threading = py::module_::import("threading");
  std::optional<cli::InterruptGuard> guard;
  if (threading.attr("current_thread")().is(threading.attr("main_thread")())) guard.emplace();
  {
    py::gil_scoped_release release;
    h->wallStart = monotonicSeconds();
    Evaluator evaluator(*model, method, simd);
    auto lastSignalCheck = Clock::now();
    const OutputCallback output = [&](double t, const Eigen::VectorXd& state) {
      h->t.push_back(t);
      h->states.insert(h->states.end(), state.data(), state.data() + state.size());
      h->inputs.insert(h->inputs.end(), evaluator.inputs().data(), evaluator.inputs().data() + evaluator.inputs().size());
      const auto d = diagnosticColumns(diagnostics(*model, state));
      h->diagnostics.insert(h->diagnostics.end(), d.begin(), d.end());
      // Python runs signal handlers on the main thread only (PyErr_CheckSignals does nothing
      // elsewhere), so a run on another thread never takes the GIL: nothing waits for it there.
      if (guard && Clock::now() - lastSignalCheck > std::chrono::milliseconds(20)) {
        lastSignalCheck = Clock::now();
        py::gil_scoped_acquire gil;
        // Leaves KeyboardInterrupt (or whatever the handler raised) set for the throw below.
        if (PyErr_CheckSignals() != 0) interrupted = true;
      }
      return !interrupted;
    };
    const volatile std::sig_atomic_t* stop = guard ? &cli::gInterrupted : nullptr;
    try {
      if (control.loop.controller) {
        h->stats = integrate(evaluator, settings, T, every, &x, output, control.loop, stop);
      } else {
        h->stats = integrate(evaluator, settings, T, every, &x, output, stop);
      }
    } catch (const PythonCallbackError&) {
      callbackFailed = true;
    }
    h->wallEnd = monotonicSeconds();
  }
  guard.reset();
  if (interrupted || callbackFailed) throw py::error_already_set();
  if (h->stats.stopped) {
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }
  return h;
}

}  // namespace

SimdTarget environmentSimdTarget(bool kernelsOnly) {
  return simdTargetFromVariable(std::getenv(kSimdVariable), kernelsOnly).value_or(widestSimdTarget());
}

void bindSystem(py::module_& m) {
  py::class_<History>(m, "History", "A simulation's outputs; its arrays are read-only views of "
                                    "its buffers and keep it alive.")
      .def_property_readonly(
          "t", [](py::object self) {
            auto& h = self.cast<History&>();
            return view(self, h.t, {static_cast<py::ssize_t>(h.t.size())});
          }, "Output times, s: shape (outputs,).")
      .def_property_readonly(
          "states", [](py::object self) {
            auto& h = self.cast<History&>();
            return view(self, h.states, {static_cast<py::ssize_t>(h.t.size()), h.stateSize});
          }, "States at the output times: shape (outputs, state size), columns as state_names.")
      .def_property_readonly(
          "diagnostics", [](py::object self) {
            auto& h = self.cast<History&>();
            return view(self, h.diagnostics,
                        {static_cast<py::ssize_t>(h.t.size()), kNumDiagnosticColumns});
          }, "Conserved quantities at the output times: shape (outputs, 12), columns as diagnostic_names().")
      .def_property_readonly(
          "inputs", [](py::object self) {
            auto& h = self.cast<History&>();
            return view(self, h.inputs, {static_cast<py::ssize_t>(h.t.size()), h.inputSize});
          }, "Inputs in force from each output time on (at a sample time: that sample's): shape "
             "(outputs, inputs), columns as input_names.")
      .def_readonly("input_names", &History::inputNames, "The inputs' names (System.input_names).")
      .def_property_readonly("control_samples", [](const History& h) { return h.stats.samples; },
                             "Controller samples (0 open loop).")
      .def_property_readonly("saturated_time", [](const History& h) {
            py::dict out;
            for (std::size_t i = 0; i < h.stats.saturatedTime.size(); ++i) {
              if (h.stats.saturatedTime[i] > 0) out[py::str(h.inputNames[i])] = h.stats.saturatedTime[i];
            }
            return out;
          }, "Seconds each input spent held at its limit (inputs that never saturated are left out).")
      .def_property_readonly("steps", [](const History& h) { return h.stats.steps; }, "Accepted steps.")
      .def_property_readonly("rejected_steps", [](const History& h) { return h.stats.rejectedSteps; },
                             "Rejected steps (RKF45).")
      .def_property_readonly("derivative_calls", [](const History& h) { return h.stats.derivativeCalls; },
                             "Derivative evaluations.")
      .def_property_readonly("wall_interval", [](const History& h) { return py::make_tuple(h.wallStart, h.wallEnd); },
                             "(start, end) of the integration on the time.monotonic() clock, s.");

  py::class_<System, std::shared_ptr<System>>(m, "System", "A validated scenario and its model.")
      .def_static(
          "from_json", [](const std::string& text, const std::string& source) {
            return std::make_shared<System>(parseScenario(text, source));
          }, py::arg("text"), py::arg("source") = "<python>", "Parses scenario JSON text.")
      .def_static(
          "load", [](const std::string& path) { return std::make_shared<System>(loadScenario(path)); },
          py::arg("path"), "Reads a scenario file.")
      .def("to_json", [](const System& s) { return scenarioToJson(s.scenario); },
           "The scenario in the file format (numbers round-trip exactly).")
      .def_property_readonly("state_size", [](const System& s) { return s.model->layout().size(); })
      .def_property_readonly(
          "state_names", [](const System& s) { return s.model->layout().stateNames(); },
          "A name for every state entry, as the CLI's CSV columns.")
      .def_property_readonly(
          "layout",
          [](const System& s) {
            const StateLayout& layout = s.model->layout();
            const std::vector<std::string> names = layout.stateNames();
            py::dict out;
            for (const auto& [name, offset] : StateLayout::hubStates()) {
              out[name] = py::slice(offset, offset + 3, 1);
            }
            for (const CoordinateSlot& slot : layout.coordinateSlots()) {
              for (const Eigen::Index i : {slot.offset, slot.rateOffset}) {
                out[py::str(names[static_cast<std::size_t>(i)])] = py::slice(i, i + 1, 1);
              }
            }
            return out;
          },
          "Named slices of the state vector: the hub's r_BN_N, v_BN_N, sigma_BN, omega_BN_B, then "
          "every effector coordinate and rate under its state_names entry.")
      .def("initial_state", [](const System& s) -> Eigen::VectorXd { return initialState(s.scenario, *s.model); },
           "The scenario's initial state vector.")
      .def_property_readonly(
          "input_names", [](const System& s) { return s.model->inputs().names(); },
          "A name for every input entry u: force_B[0..2], torque_B[0..2], then every actuator "
          "parameter (linearize's inputs).")
      .def_property_readonly(
          "input_units", [](const System& s) { return s.model->inputs().units(); },
          "The units of every input entry (input_names order) where the declarations give them, else \"\".")
      .def("default_inputs", [](const System& s) -> Eigen::VectorXd { return s.model->inputDefaults(); },
           "The scenario's own input values u0.")
      .def(
          "derivatives",
          [](const System& s, const Array& x, std::optional<Array> u, const std::string& method) -> Eigen::VectorXd {
            const Eigen::VectorXd state = stateFrom(s, x);
            Eigen::VectorXd xDot(state.size());
            Evaluator evaluator(*s.model, methodFromName(method), environmentSimdTarget());
            if (u) {
              evaluator.derivatives(state, inputsFrom(s, *u), &xDot);
            } else {
              evaluator.derivatives(state, &xDot);
            }
            return xDot;
          },
          py::arg("x"), py::arg("u") = py::none(), py::arg("method") = "backsub",
          "dx/dt at state x and inputs u (input_names order; default: the scenario's values).")
      .def(
          "mass_matrix",
          [](const System& s, const Array& x) {
            Eigen::MatrixXd M;
            Eigen::VectorXd f;
            massMatrix(*s.model, stateFrom(s, x), &M, &f);
            return py::make_tuple(M, f);
          },
          py::arg("x"), "(M, f) of M a = f, a = [rDDot_BN_B; omegaDot_BN_B; qDDot], B components, without gravity.")
      .def(
          "diagnostics", [](const System& s, const Array& x) {
            return diagnosticsDict(diagnostics(*s.model, stateFrom(s, x)));
          }, py::arg("x"), "Conserved quantities of state x (N components).")
      .def("simulate", &simulate, py::arg("settings") = py::dict(), py::arg("method") = "backsub", py::arg("x0") = py::none(),
           py::arg("controller") = py::none(), py::arg("control_period") = py::none(),
           "Integrates from x0 (default: the initial state) with the GIL released; settings: "
           "simulation fields (simulation_fields()) over the scenario's simulation section. controller: a callable (t, x) -> u "
           "(the whole input vector; the GIL is taken for each call), backsub.LinearStateFeedback "
           "or backsub.MrpPd (no GIL; off the main thread none at all), or None for the scenario's control section; it is "
           "sampled every control_period s with a zero-order hold.");
  py::class_<BuiltinController>(m, "Controller", "A built-in controller's settings (LinearStateFeedback, MrpPd).")
      .def_property_readonly("type", [](const BuiltinController& c) { return std::string(controlTypeName(c.settings.type)); });
  m.def(
      "LinearStateFeedback",
      [](const Eigen::MatrixXd& K, std::optional<std::vector<std::string>> states,
         std::optional<std::vector<std::string>> inputs, std::optional<Eigen::VectorXd> x_ref,
         std::optional<Eigen::VectorXd> u_ref, std::optional<Eigen::VectorXd> limits) {
        BuiltinController c;
        c.settings.type = ControlSettings::Kind::kLinearStateFeedback;
        c.settings.K = K;
        if (states) c.settings.states = *states;
        if (inputs) c.settings.inputs = *inputs;
        if (x_ref) c.settings.x_ref = *x_ref;
        if (u_ref) c.settings.u_ref = *u_ref;
        if (limits) {
          checkField("control", FieldSpec{"limits", FieldShape::kVector, gen::ParamRule::kNonNegative, "", false, ""}, *limits);
          c.settings.limits = *limits;
        }
        c.allNames = !states && !inputs;
        return c;
      },
      py::arg("K"), py::arg("states") = py::none(), py::arg("inputs") = py::none(), py::arg("x_ref") = py::none(),
      py::arg("u_ref") = py::none(), py::arg("limits") = py::none(),
      "u = u_ref - K (x - x_ref) over the named states and inputs (default: all of them, "
      "System.state_names and input_names), the attitude error an MRP difference (SPEC 7).");
  m.def(
      "MrpPd",
      [](double K, double P, std::vector<std::string> inputs, const Eigen::Vector3d& sigma_RN,
         const Eigen::Vector3d& omega_RN_N, std::optional<Eigen::VectorXd> limits) {
        BuiltinController c;
        c.settings.type = ControlSettings::Kind::kMrpPd;
        c.settings.gain_K = K;
        c.settings.gain_P = P;
        c.settings.inputs = std::move(inputs);
        c.settings.sigma_RN = sigma_RN;
        c.settings.omega_RN_N = omega_RN_N;
        if (limits) c.settings.limits = *limits;
        return c;
      },
      py::arg("K"), py::arg("P"), py::arg("inputs") = std::vector<std::string>{"torque_B[0]", "torque_B[1]", "torque_B[2]"},
      py::arg("sigma_RN") = Eigen::Vector3d::Zero().eval(), py::arg("omega_RN_N") = Eigen::Vector3d::Zero().eval(),
      py::arg("limits") = py::none(),
      "The MRP PD law -K sigma_BR - P omega_BR + gyroscopic feed-forward, on torque_B or on "
      "spinning bodies' motor torques (reaction wheels).");
  m.def("mrp_difference", [](const Eigen::Vector3d& sigma_BN, const Eigen::Vector3d& sigma_RN) -> Eigen::Vector3d {
        return mrpDifference<double>(sigma_BN, sigma_RN);
      }, py::arg("sigma_BN"), py::arg("sigma_RN"),
      "The MRP set of B relative to R (the attitude error linear_state_feedback uses).");
  m.def("methods", [] {
    std::vector<std::string> out;
    for (const Method m : kAllMethods) out.emplace_back(methodName(m));
    return out;
  }, "Method names derivatives() and simulate() take.");
}

}  // namespace backsub::python
