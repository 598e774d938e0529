// The value rules of docs/scenario-format.md, applied to a Scenario however it was made. The parameter
// rules are checked by param_rules.h, the same code Model::add uses.

#include <memory>
#include <string>

#include <backsub/diagnostics.h>
#include <backsub/param_rules.h>
#include <backsub/paths.h>
#include <backsub/scenario.h>

namespace backsub {
namespace {

using gen::ParamRule;

[[noreturn]] void fail(const std::string& path, const std::string& why) {
  throw InputError(path + ": " + why);
}

template <template <typename> class T>
void checkList(const std::vector<EffectorState<T>>& list) {
  using Type = T<double>;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = elementPath(Type::kListName, i);
    validateParams<Type>(list[i].params, path);
    for (int c = 0; c < Type::kNumCoords; ++c) {
      const std::string coord = memberPath(path, Type::kCoordNames[static_cast<std::size_t>(c)]);
      checkParamRule(coord, ParamRule::kAny, list[i].q(c));
      checkParamRule(coord + "_dot", ParamRule::kAny, list[i].qDot(c));
    }
  }
}

std::string vec(const Vec3& v) {
  return "[" + formatRoundTrip(v(0)) + ", " + formatRoundTrip(v(1)) + ", " + formatRoundTrip(v(2)) +
         "]";
}

// Point-mass gravity is singular at the central body, where the derivative path throws (a run failure,
// exit 1) on the first derivative. Only the initial state can be checked up front; the center of
// mass comes from the runtime itself, so this is the runtime's own test on the same arithmetic.
void checkCenterOfMass(const Scenario& s) {
  if (s.mu == 0) return;
  const Model model = buildModel(s);
  const Vec3 r_CN_N = diagnostics(model, initialState(s, model)).r_CN_N;
  if (!(r_CN_N.norm() > 0)) {
    fail("hub.r_BN_N", "puts the system center of mass at the central body (r_CN_N = " +
                           vec(r_CN_N) + ") while gravity is on (gravity.mu = " +
                           formatRoundTrip(s.mu) + ")");
  }
}

// The control section against the model: names, shapes, the period in RK4 steps.
void checkControl(const Scenario& s) {
  if (s.control.type == ControlSettings::Kind::kNone) return;
  if (s.simulation.integrator.kind == IntegratorSettings::Kind::kRK4) {
    stepsPerSample(s.control.period, s.simulation.integrator.dt);
  }
  makeControl(s.control, buildModel(s));
}

}  // namespace

void validateScenario(const Scenario& s) {
  validateParams<gen::Hub<double>>(s.hub, "hub");
  visitHubStateFields(s.hubState, [](const FieldSpec& spec, const Vec3& value, Eigen::Index) {
    checkField("hub", spec, value);
  });
  s.forEachList([](const auto& list) { checkList(list); });
  visitScenarioSections(s, [&s](const SectionSpec& section, auto&& visit) {
    // An omitted section holds its defaults (an absent control section has no period to check).
    if (section.omitted && section.omitted(s)) return;
    visit([&](const FieldSpec& spec, const auto& value) { checkField(section.name, spec, value); });
  });
  stepCount(s.simulation.duration, s.simulation.integrator.dt);
  checkCenterOfMass(s);
  checkControl(s);
}

}  // namespace backsub
