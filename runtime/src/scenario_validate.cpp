// The value rules of docs/scenario-format.md, applied to a Scenario however it was made. The parameter
// rules are checked by param_rules.h, the same code Model::add uses.

#include <memory>
#include <optional>
#include <string>

#include <backsub/detail/scenario_document.h>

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
      const auto check = [&](const char* suffix, double value) {  // the path spelled only when needed
        const std::string why = ruleViolation(ParamRule::kAny, value);
        if (!why.empty()) {
          fail(memberPath(path, Type::kCoordNames[static_cast<std::size_t>(c)]) + suffix, why);
        }
      };
      check("", list[i].q(c));
      check("_dot", list[i].qDot(c));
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
void checkCenterOfMass(const Scenario& s, const Model& model) {
  const Vec3 r_CN_N = diagnostics(model, initialState(s, model)).r_CN_N;
  if (!(r_CN_N.norm() > 0)) {
    fail("hub.r_BN_N", "puts the system center of mass at the central body (r_CN_N = " +
                           vec(r_CN_N) + ") while gravity is on (gravity.mu = " +
                           formatRoundTrip(s.mu) + ")");
  }
}

// The control section against the model: names, shapes, the period in RK4 steps.
void checkControl(const Scenario& s, const Model& model) {
  if (s.simulation.integrator.kind == IntegratorSettings::Kind::kRK4) {
    stepsPerSample(s.control.period, s.simulation.integrator.dt);
  }
  makeControl(s.control, model);
}

// The field rules of the sections `wanted` names (an omitted section holds its defaults: an absent
// control section has no period to check).
template <class Wanted>
void checkSections(const Scenario& s, Wanted&& wanted) {
  visitScenarioSections(s, [&](const SectionSpec& section, auto&& visit) {
    if (!wanted(section) || (section.omitted && section.omitted(s))) return;
    visit([&](const FieldSpec& spec, const auto& value) { checkField(section.name, spec, value); });
  });
}

bool isControl(const SectionSpec& section) { return std::string_view(section.name) == "control"; }

// validateScenario's rules. The checks that need the model (gravity's center of mass, the control
// section) share one build, made into *model by the first of them.
void validate(const Scenario& s, std::optional<Model>* model) {
  validateParams<gen::Hub<double>>(s.hub, "hub");
  visitHubStateFields(s.hubState, [](const FieldSpec& spec, const Vec3& value, Eigen::Index) {
    checkField("hub", spec, value);
  });
  s.forEachList([](const auto& list) { checkList(list); });
  checkSections(s, [](const SectionSpec&) { return true; });
  stepCount(s.simulation.duration, s.simulation.integrator.dt);
  const auto built = [&]() -> const Model& {
    if (!*model) model->emplace(buildModel(s));
    return **model;
  };
  if (s.mu != 0) checkCenterOfMass(s, built());
  if (s.control.type != ControlSettings::Kind::kNone) checkControl(s, built());
}

}  // namespace

void validateScenario(const Scenario& s) {
  std::optional<Model> model;
  validate(s, &model);
}

Model detail::validatedModel(const Scenario& s) {
  std::optional<Model> model;
  validate(s, &model);
  return model ? std::move(*model) : buildModel(s);
}

void detail::validateControl(const Scenario& s, const Model& model) {
  checkSections(s, isControl);
  if (s.control.type != ControlSettings::Kind::kNone) checkControl(s, model);
}

}  // namespace backsub
