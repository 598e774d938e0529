#pragma once
// Scenario files (docs/scenario-format.md): a hub, lists of generated effectors, loads, gravity and
// simulation settings. Everything here is generic over gen::EffectorTypes, so a newly generated
// effector type is read, validated, written and built without touching this code.

#include <Eigen/Core>
#include <cstddef>
#include <iosfwd>
#include <memory>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include <backsub/control.h>
#include <backsub/eigen_abi.h>
#include <backsub/errors.h>
#include <backsub/integrators.h>
#include <backsub/model.h>
#include <backsub/number_format.h>

namespace backsub {

// One effector of generated type T with its initial coordinates and rates.
template <template <typename> class T>
struct EffectorState {
  using Tag = EffectorTag<T>;
  using Type = T<double>;
  typename Type::Params params;
  typename Type::Coords q = Type::Coords::Zero();
  typename Type::Coords qDot = Type::Coords::Zero();
};

namespace detail {
template <typename List>
struct EffectorListsFor;
template <template <typename> class... Ts>
struct EffectorListsFor<gen::EffectorTypeList<Ts...>> {
  using type = std::tuple<std::vector<EffectorState<Ts>>...>;
};
}  // namespace detail

// One std::vector<EffectorState<T>> per generated type, in gen::EffectorTypes order.
using EffectorLists = typename detail::EffectorListsFor<gen::EffectorTypes>::type;

struct Scenario {
  HubParams hub;
  HubState hubState;
  EffectorLists effectors;
  Vec3 force_B = Vec3::Zero();   // "external"
  Vec3 torque_B = Vec3::Zero();
  double mu = 0;                 // "gravity"; 0 = off (the section is then omitted on write)
  SimulationSettings simulation;
  ControlSettings control;       // "control"; type kNone: open loop (the section is omitted)

  template <template <typename> class T>
  std::vector<EffectorState<T>>& list() {
    return std::get<std::vector<EffectorState<T>>>(effectors);
  }
  template <template <typename> class T>
  const std::vector<EffectorState<T>>& list() const {
    return std::get<std::vector<EffectorState<T>>>(effectors);
  }
  // Calls f(list) for every type's std::vector<EffectorState<T>>, in gen::EffectorTypes order.
  template <typename F>
  void forEachList(F&& f) {
    std::apply([&](auto&... lists) { (f(lists), ...); }, effectors);
  }
  template <typename F>
  void forEachList(F&& f) const {
    std::apply([&](const auto&... lists) { (f(lists), ...); }, effectors);
  }
};

// The scenario's own sections, in file order, after "hub" and the effector lists. A section is
// optional in a file; `inlineFields` is how many fields the writer puts on one line, and the
// writer leaves the section out when `omitted` says so.
struct SectionSpec {
  const char* name;
  int inlineFields;
  bool (*omitted)(const Scenario&);
  const char* doc;
  bool omitDefaults = false;  // the writer leaves out optional fields that are empty or zero
};

// Calls f(SectionSpec, visit) for "external", "gravity", "simulation" and "control", where visit(g)
// calls g(FieldSpec, member) for every field of the section (as visitSimulationFields).
template <class Sc, class F>  // Scenario, const or not
void visitScenarioSections(Sc& s, F&& f) {
  using gen::ParamRule;
  f(SectionSpec{kLoadsSection, 2, nullptr, "constant force and torque on the hub (omitted: none)"}, [&](auto&& g) {
    // The fields are the load inputs' declaration (input_layout.h).
    visitLoadInputFields(s.force_B, s.torque_B, [&](const FieldSpec& spec, auto& v, Eigen::Index) { g(spec, v); });
  });
  f(SectionSpec{"gravity", 1, [](const Scenario& sc) { return sc.mu == 0; }, "point-mass gravity at N's origin (omitted: off; written only when on)"},
    [&](auto&& g) {
      g(FieldSpec{"mu", FieldShape::kNumber, ParamRule::kNonNegative, "m^3/s^2", true,
                  "gravitational parameter of a point mass at N, applied uniformly at the system center of mass; 0 is no gravity (Earth: 3.986004415e14)"},
        s.mu);
    });
  f(SectionSpec{"simulation", 4, nullptr, "integrator settings (omitted: every default)"},
    [&](auto&& g) { visitSimulationFields(s.simulation, g); });
  f(SectionSpec{"control", 1, [](const Scenario& sc) { return sc.control.type == ControlSettings::Kind::kNone; },
                "a controller sampled with a zero-order hold (omitted: open loop; docs/control.md)", true},
    [&](auto&& g) { visitControlFields(s.control, g); });
}

// Limits that keep a hostile or mistaken input cheap to refuse. The format itself nests 5 deep
// (document, list, effector, matrix, row). Reading stops as soon as the text exceeds maxBytes
// (so /dev/zero or /dev/urandom are refused at once, by their NUL bytes, or after maxBytes);
// the CLI takes another limit from the BACKSUB_MAX_SCENARIO_BYTES environment variable.
inline constexpr std::size_t kMaxScenarioDepth = 16;
// Loading takes about 14 bytes of memory per byte of text (1.4 GB for a 100 MB file).
inline constexpr std::size_t kDefaultMaxScenarioBytes = std::size_t{128} << 20;  // 128 MiB

// Reads all of `in` as scenario text. Throws InputError naming `source` when the text is
// longer than maxBytes or contains a NUL byte, or when reading fails.
std::string readScenarioText(std::istream& in, const std::string& source,
                             std::size_t maxBytes = kDefaultMaxScenarioBytes);

// Parses and validates scenario JSON. Every problem throws InputError with one line that starts
// with the field path ("hinged_rigid_bodies[1].dcm_HB: ..."); `source` names the text in
// messages that concern the whole document (parse errors, empty input).
Scenario parseScenario(std::string_view text, const std::string& source = "<string>");
// Reads and parses a file; a missing or unreadable file is an InputError too.
Scenario loadScenario(const std::string& path, std::size_t maxBytes = kDefaultMaxScenarioBytes);
// The value rules of docs/scenario-format.md (positive masses, inertia, unit vectors, rotations,
// simulation settings). parseScenario calls it; call it for scenarios built in code.
void validateScenario(const Scenario& scenario);

// The scenario in the file format. Numbers are written in the shortest form that reads back
// to the same double, so a run continued from a written state reproduces exactly.
std::string scenarioToJson(const Scenario& scenario);

// The model of the scenario's hub, effectors (list order), external loads and gravity.
Model buildModel(const Scenario& scenario);
// The state vector (state_layout.h) of the scenario's initial state.
Eigen::VectorXd initialState(const Scenario& scenario, const Model& model);
// Writes state x (of the model built from this scenario) back as the scenario's initial state.
void setInitialState(Scenario* scenario, const Model& model, const Eigen::VectorXd& x);

// kListName of every generated type, in gen::EffectorTypes order.
std::vector<const char*> effectorListNames();
// Number of effectors in the list named listName (0 for an unknown name).
std::size_t effectorCount(const Scenario& scenario, std::string_view listName);

}  // namespace backsub
