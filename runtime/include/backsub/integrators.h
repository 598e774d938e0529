#pragma once
// Integrators on the flat state vector (state_layout.h), through an Evaluator. MRP shadow-set switch after each full step.

#include <Eigen/Core>
#include <csignal>
#include <functional>
#include <string_view>

#include <backsub/control.h>
#include <backsub/evaluator.h>
#include <backsub/fields.h>

namespace backsub {

// The defaults are those of a scenario file that omits the field (visitSimulationFields).
struct IntegratorSettings {
  enum class Kind { kRK4, kRKF45 } kind = Kind::kRK4;
  double dt = 0.01;         // RK4 step; for RKF45 the output interval
  double relTol = 1e-10;    // RKF45 only
  double absTol = 1e-12;    // RKF45 only
};

// The integrators' names in scenario files and messages: "rk4", "rkf45".
const char* integratorName(IntegratorSettings::Kind kind);
// False when no integrator is called `name`.
bool parseIntegratorName(std::string_view name, IntegratorSettings::Kind* kind);

// A run's settings: the scenario file's "simulation" section. The defaults are those of a file
// that omits the optional fields.
struct SimulationSettings {
  IntegratorSettings integrator;
  double duration = 10.0;
  int outputEvery = 1;
};

// Calls f(FieldSpec, member) for every field of the "simulation" section, in file order.
template <class Simulation, class F>  // SimulationSettings, const or not
void visitSimulationFields(Simulation& s, F&& f) {
  using gen::ParamRule;
  f(FieldSpec{"integrator", FieldShape::kName, ParamRule::kAny, "", false,
              "rk4: fixed step dt; rkf45: adaptive Runge-Kutta-Fehlberg 4(5)"},
    s.integrator.kind);
  f(FieldSpec{"dt", FieldShape::kNumber, ParamRule::kPositive, "s", true,
              "rk4: the step; rkf45: the output interval (the step size is chosen by the error control)"},
    s.integrator.dt);
  f(FieldSpec{"duration", FieldShape::kNumber, ParamRule::kNonNegative, "s", true, "simulated time from t = 0; 0 gives the initial state only"},
    s.duration);
  f(FieldSpec{"output_every", FieldShape::kCount, ParamRule::kAny, "", false,
              "rk4: record every n-th step (the last step is always recorded); not used by rkf45"},
    s.outputEvery);
  f(FieldSpec{"rel_tol", FieldShape::kNumber, ParamRule::kPositive, "", false,
              "rkf45: relative error tolerance per state entry"},
    s.integrator.relTol);
  f(FieldSpec{"abs_tol", FieldShape::kNumber, ParamRule::kPositive, "", false,
              "rkf45: absolute error tolerance per state entry, in that entry's units"},
    s.integrator.absTol);
}

// The rules of the simulation fields, and the step count's bound (stepCount). Throws InputError
// naming the field ("simulation.dt: must be > 0, is 0"). integrate() applies the same check.
void validateSimulationSettings(const SimulationSettings& settings);

// The outputs a run of valid settings records: t = 0, then for RK4 every output_every-th step and
// the last one, for RKF45 every dt. Validates them first (validateSimulationSettings).
std::size_t outputCount(const SimulationSettings& settings);

// Called at t = 0 and at every output time with the state there. Return false to stop early.
using OutputCallback = std::function<bool(double t, const Eigen::VectorXd& x)>;

struct IntegrationStats {
  long steps = 0;           // accepted steps
  long rejectedSteps = 0;   // RKF45 only
  long derivativeCalls = 0;
  bool stopped = false;     // *stopRequested became nonzero before the end
  // Closed loop only: controller samples, and per input the time its sampled value was beyond
  // the loop's limits (and held at them); empty without limits.
  long samples = 0;
  std::vector<double> saturatedTime;
};

// The most steps (RK4) or output intervals (RKF45) one run may take: ceil(duration / dt) is
// counted in integers, and a ratio beyond this (or an infinite one) is refused rather than cast.
inline constexpr long kMaxSteps = 1'000'000'000'000;  // 1e12

// ceil(duration / dt), without the sliver of a step that rounding of duration = n dt would add.
// Throws InputError naming simulation.duration and simulation.dt when it exceeds kMaxSteps.
long stepCount(double duration, double dt);

// Integrates from t = 0 to `duration`; output every `outputEvery`-th step for RK4 (and at the end),
// every dt for RKF45 (never stepping past an output time; outputEvery is not used).
// RK4 takes ceil(duration / dt) steps, the last one shortened to end exactly at `duration`.
// RKF45 controls the 4th-order error estimate per component against absTol + relTol |x_i| and
// advances with the 5th-order solution. Throws InputError for invalid settings (naming the
// scenario field, e.g. "simulation.dt"), std::runtime_error if the state becomes non-finite or
// the RKF45 step size underflows. An empty `output` is allowed. `stopRequested` (a signal
// handler's flag, say) is read before every step: once nonzero, integrate returns with
// stats.stopped set and x at the last completed step.
IntegrationStats integrate(Evaluator& f, const IntegratorSettings& settings,
                           double duration, int outputEvery, Eigen::VectorXd* x,
                           const OutputCallback& output,
                           const volatile std::sig_atomic_t* stopRequested = nullptr);

// The same in closed loop: control.controller is sampled at t = 0, period, 2 period, ... (before
// the output at that time) and its inputs, clipped to the limits, are set on f and held until
// the next sample. RK4 needs a period of a whole number of steps (InputError naming
// control.period and simulation.dt otherwise), RKF45 cuts its steps at the sample times. A
// non-finite input stops the run with InputError naming the input and t.
IntegrationStats integrate(Evaluator& f, const IntegratorSettings& settings,
                           double duration, int outputEvery, Eigen::VectorXd* x,
                           const OutputCallback& output, const ControlLoop& control,
                           const volatile std::sig_atomic_t* stopRequested = nullptr);

// RK4 steps per control sample: period / dt when it is a whole number (to 1e-9), else InputError
// naming control.period and simulation.dt.
long stepsPerSample(double period, double dt);

// The same with an evaluator of its own.
IntegrationStats integrate(const Model& model, Method method, const IntegratorSettings& settings,
                           double duration, int outputEvery, Eigen::VectorXd* x,
                           const OutputCallback& output,
                           const volatile std::sig_atomic_t* stopRequested = nullptr);

// One RK4 step of size h in place (with the shadow-set switch). Allocation-free given workspace
// (it is resized on first use, or when the state size changes).
struct RK4Workspace {
  Eigen::VectorXd k1, k2, k3, k4, tmp;
};
void rk4Step(Evaluator& f, double h, Eigen::VectorXd* x, RK4Workspace* ws);

// One attempted RKF45 step of size h: on acceptance (returns true) x advances and gets the
// shadow-set switch; either way *hNext is the step size the controller proposes next.
struct RKF45Workspace {
  Eigen::VectorXd k1, k2, k3, k4, k5, k6, tmp, xNew;
};
bool rkf45Step(Evaluator& f, const IntegratorSettings& settings, double h,
               Eigen::VectorXd* x, double* hNext, RKF45Workspace* ws);

// Stepping for applications that own their loop (flight software in the loop): one RK4 step of
// size dt from x with the inputs u held over it (input_layout.h), with the shadow-set switch.
// The model must outlive the stepper. Allocation-free for back-substitution once constructed.
class Stepper {
 public:
  explicit Stepper(const Model& model, Method method = Method::kBackSubstitution) : f_(model, method) {}
  // Throws std::invalid_argument when x or u does not fit the model.
  void step(Eigen::VectorXd* x, const Eigen::VectorXd& u, double dt) {
    f_.setInputs(u);
    rk4Step(f_, dt, x, &ws_);
  }
  Evaluator& evaluator() { return f_; }

 private:
  Evaluator f_;
  RK4Workspace ws_;
};

// s <- -s / (s^T s) when |s| > 1 on the state's MRP, and nothing else.
void switchMrpShadowSet(Eigen::VectorXd* x);

}  // namespace backsub
