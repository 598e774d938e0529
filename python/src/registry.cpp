// The registry as Python data: every generated type's name, list name, coordinates and
// parameters, read from the generated headers (visitParams, kCoordNames), so a new type needs
// no binding code. The Python side builds add(), docstrings and the .pyi stub from this.

#include "core.h"

#include <type_traits>

#include <backsub/diagnostics.h>
#include <backsub/integrators.h>
#include <backsub/model.h>

namespace backsub::python {
namespace {

const char* ruleName(gen::ParamRule rule) {
  switch (rule) {
    case gen::ParamRule::kAny: return "any finite value";
    case gen::ParamRule::kPositive: return "> 0";
    case gen::ParamRule::kNonNegative: return ">= 0";
    case gen::ParamRule::kUnitVector: return "unit vector";
    case gen::ParamRule::kRotation: return "rotation matrix";
    case gen::ParamRule::kInertia: return "inertia matrix";
  }
  return "?";
}

const char* roleName(gen::ParamRole role) {
  switch (role) {
    case gen::ParamRole::kNone: return "";
    case gen::ParamRole::kDamper: return "damper";
    case gen::ParamRole::kActuator: return "actuator";
  }
  return "?";
}

// [{"name", "shape" (() scalar, (3,) vector, (3, 3) matrix), "rule", "role"}] in visitParams order.
template <class Type>
py::list paramList() {
  typename Type::Params params;
  py::dict roles;
  if constexpr (std::is_same_v<Type, gen::Hub<double>>) {
    // the hub has no loads
  } else {
    Type::visitLoadParams(params, [&](const char* name, gen::ParamRole role, const auto&) {
      roles[name] = roleName(role);
    });
  }
  py::list out;
  Type::visitParams(params, [&](const char* name, gen::ParamRule rule, const auto& value) {
    using V = std::decay_t<decltype(value)>;
    py::tuple shape;
    if constexpr (std::is_arithmetic_v<V>) {
      shape = py::tuple();
    } else if constexpr (V::ColsAtCompileTime == 1) {
      shape = py::make_tuple(int{V::RowsAtCompileTime});
    } else {
      shape = py::make_tuple(int{V::RowsAtCompileTime}, int{V::ColsAtCompileTime});
    }
    py::dict p;
    p["name"] = name;
    p["shape"] = shape;
    p["rule"] = ruleName(rule);
    p["role"] = roles.contains(name) ? py::object(roles[name]) : py::object(py::str(""));
    out.append(p);
  });
  return out;
}

}  // namespace

void bindRegistry(py::module_& m) {
  m.def(
      "effector_types",
      [] {
        py::list out;
        forEachEffectorType([&](auto tag) {
          using Type = typename decltype(tag)::Effector;
          py::list coords;
          for (const char* c : Type::kCoordNames) coords.append(c);
          py::dict t;
          t["type_name"] = Type::kTypeName;
          t["list_name"] = Type::kListName;
          t["coordinates"] = coords;
          t["params"] = paramList<Type>();
          out.append(t);
        });
        return out;
      },
      "Every registered effector type, in state order: dicts with type_name (what add() takes), "
      "list_name (its scenario-file list), coordinates and params (name, shape, rule, role).");
  m.def(
      "hub_fields",
      [] {
        py::list states;
        for (const auto& [name, offset] : StateLayout::hubStates()) states.append(name);
        py::dict hub;
        hub["params"] = paramList<gen::Hub<double>>();
        hub["states"] = states;
        return hub;
      },
      "The scenario file's hub section: params (as in effector_types()) and the state vectors.");
  m.def(
      "simulation_fields",
      [] {
        py::list out;
        const SimulationSettings defaults;
        visitSimulationFields(defaults, [&](const FieldSpec& spec, const auto&) {
          py::dict f;
          f["name"] = spec.name;
          f["shape"] = fieldShapeName(spec.shape);
          f["rule"] = spec.shape == FieldShape::kNumber ? ruleName(spec.rule) : "";
          f["units"] = spec.units;
          f["doc"] = spec.doc;
          out.append(f);
        });
        return out;
      },
      "The scenario file's simulation section, field by field in file order: dicts with name, "
      "shape (number, integer, string), rule, units and doc (what Spacecraft.simulate() takes).");
  m.def(
      "diagnostic_names",
      [] {
        py::list out;
        for (const char* name : diagnosticColumnNames()) out.append(name);
        return out;
      },
      "Names of the diagnostics columns of a simulation (as in the CLI's history CSV).");
}

}  // namespace backsub::python
