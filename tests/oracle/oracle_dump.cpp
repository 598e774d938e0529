// oracle_dump: reads a system description (JSON) on stdin, builds a backsub::Model from it and
// prints, as one JSON object with 17 significant digits, what the independent SymPy derivations in
// test_kanes_method.py and test_generic_kanes_method.py compare against:
//   M, f          Model::massMatrix (x = [rDDot_BN_B; omegaDot_BN_B; qDDot], no gravity)
//   acc           Model::accelerations per method ("backsub", "householder-qr", ...)
//   diagnostics   Model::diagnostics
//   state         the packed state vector (for debugging the layout)
//
// Input (SPEC parameter names; effector lists and "external" optional), generic over every
// generated type (gen::EffectorTypes): one list per type, named by its kListName, each entry its
// Params fields (visitParams names) plus, per coordinate name c in kCoordNames, "c" and "c_dot":
//   {"hub": {<RigidHub params>, "r_BN_N", "v_BN_N", "sigma_BN", "omega_BN_B"},
//    "<kListName>": [{<params>, "<coord>", "<coord>_dot", ...}, ...], ...,
//    "external": {"force_B", "torque_B"}}
// Unknown top-level keys are rejected (a misspelt list would otherwise be silently empty).
// Deliberately no validation of values beyond shapes: this is a test tool, not the scenario loader.
//
// `oracle_dump --list-types` prints the registry instead: the hub's and every effector type's
// type name, list name, coordinate names and parameters (name, rule, shape), in state order.

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <backsub/backsub.h>
#include "method_names.h"
#include <backsub/full_matrix.h>

namespace {

using nlohmann::json;

double num(const json& j, const std::string& what) {
  if (!j.is_number()) throw std::runtime_error(what + ": expected a number");
  return j.get<double>();
}

backsub::Vec3 vec3(const json& j, const std::string& what) {
  if (!j.is_array() || j.size() != 3) throw std::runtime_error(what + ": expected 3 numbers");
  backsub::Vec3 v;
  for (int i = 0; i < 3; ++i) v(i) = num(j[static_cast<std::size_t>(i)], what);
  return v;
}

backsub::Mat3 mat3(const json& j, const std::string& what) {
  if (!j.is_array() || j.size() != 3) throw std::runtime_error(what + ": expected 3 rows");
  backsub::Mat3 m;
  for (int i = 0; i < 3; ++i) m.row(i) = vec3(j[static_cast<std::size_t>(i)], what).transpose();
  return m;
}

const json& field(const json& obj, const std::string& name, const std::string& path) {
  if (!obj.is_object() || !obj.contains(name)) throw std::runtime_error(path + "." + name + ": missing");
  return obj.at(name);
}

// Fills a generated Params struct from a JSON object through visitParams.
template <template <typename> class T>
typename T<double>::Params readParams(const json& obj, const std::string& path) {
  typename T<double>::Params p;
  T<double>::visitParams(p, [&](const char* name, backsub::gen::ParamRule /*rule*/, auto& member) {
    using M = std::decay_t<decltype(member)>;
    const std::string where = path + "." + name;
    const json& j = field(obj, name, path);
    if constexpr (std::is_same_v<M, double>) {
      member = num(j, where);
    } else if constexpr (std::is_same_v<M, backsub::Vec3>) {
      member = vec3(j, where);
    } else if constexpr (std::is_same_v<M, backsub::Mat3>) {
      member = mat3(j, where);
    } else {
      static_assert(sizeof(M) == 0, "oracle_dump: unsupported parameter type");
    }
  });
  return p;
}

std::string fmt(double x) {
  if (!std::isfinite(x)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string vecJson(const Eigen::VectorXd& v) {
  std::ostringstream os;
  os << '[';
  for (Eigen::Index i = 0; i < v.size(); ++i) os << (i ? ", " : "") << fmt(v(i));
  os << ']';
  return os.str();
}

std::string matJson(const Eigen::MatrixXd& m) {
  std::ostringstream os;
  os << '[';
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    os << (i ? ",\n    " : "") << vecJson(m.row(i).transpose());
  }
  os << ']';
  return os.str();
}

const char* ruleName(backsub::gen::ParamRule rule) {
  using R = backsub::gen::ParamRule;
  switch (rule) {
    case R::kAny: return "kAny";
    case R::kPositive: return "kPositive";
    case R::kNonNegative: return "kNonNegative";
    case R::kUnitVector: return "kUnitVector";
    case R::kRotation: return "kRotation";
    case R::kInertia: return "kInertia";
  }
  return "unknown";
}

template <typename M>
const char* shapeName() {
  if constexpr (std::is_same_v<M, double>) {
    return "scalar";
  } else if constexpr (std::is_same_v<M, backsub::Vec3>) {
    return "vector3";
  } else {
    static_assert(std::is_same_v<M, backsub::Mat3>, "oracle_dump: unsupported parameter type");
    return "matrix3";
  }
}

// {"type_name", "list_name", "coords", "params": [{"name", "rule", "shape"}]} of generated type E.
template <class E>
json describeType() {
  json params = json::array();
  typename E::Params p;
  E::visitParams(p, [&](const char* name, backsub::gen::ParamRule rule, auto& member) {
    params.push_back({{"name", name},
                      {"rule", ruleName(rule)},
                      {"shape", shapeName<std::decay_t<decltype(member)>>()}});
  });
  json coords = json::array();
  if constexpr (E::kNumCoords > 0) {
    for (const char* c : E::kCoordNames) coords.push_back(c);
  }
  return {{"type_name", E::kTypeName}, {"list_name", E::kListName}, {"coords", coords},
          {"params", params}};
}

int listTypes() {
  json types = json::array();
  backsub::forEachEffectorType(
      [&](auto tag) { types.push_back(describeType<typename decltype(tag)::Effector>()); });
  const json out = {{"hub", describeType<backsub::gen::Hub<double>>()}, {"types", types}};
  std::cout << out.dump(2) << '\n';
  return 0;
}

int run() {
  const json in = json::parse(std::cin);
  const json& hubJ = field(in, "hub", "input");

  // Every top-level key must be known: "hub", "external" or some type's list.
  for (const auto& item : in.items()) {
    bool known = item.key() == "hub" || item.key() == "external";
    backsub::forEachEffectorType(
        [&](auto tag) { known = known || item.key() == decltype(tag)::Effector::kListName; });
    if (!known) throw std::runtime_error("input." + item.key() + ": unknown key");
  }

  backsub::HubParams hubParams = readParams<backsub::gen::RigidHub>(hubJ, "hub");
  backsub::Model sc(hubParams);

  const json empty = json::array();
  auto listOf = [&](const char* name) -> const json& {
    if (!in.contains(name)) return empty;
    if (!in.at(name).is_array()) throw std::runtime_error(std::string("input.") + name + ": expected a list");
    return in.at(name);
  };
  backsub::forEachEffectorType([&](auto tag) {
    using E = typename decltype(tag)::Effector;
    const json& list = listOf(E::kListName);
    for (std::size_t i = 0; i < list.size(); ++i) {
      sc.add(tag, readParams<decltype(tag)::template Type>(
                      list[i], std::string(E::kListName) + "[" + std::to_string(i) + "]"));
    }
  });
  if (in.contains("external")) {
    const json& ext = in.at("external");
    sc.setExternalLoads(vec3(field(ext, "force_B", "external"), "external.force_B"),
                        vec3(field(ext, "torque_B", "external"), "external.torque_B"));
  }

  backsub::HubState hs;
  hs.r_BN_N = vec3(field(hubJ, "r_BN_N", "hub"), "hub.r_BN_N");
  hs.v_BN_N = vec3(field(hubJ, "v_BN_N", "hub"), "hub.v_BN_N");
  hs.sigma_BN = vec3(field(hubJ, "sigma_BN", "hub"), "hub.sigma_BN");
  hs.omega_BN_B = vec3(field(hubJ, "omega_BN_B", "hub"), "hub.omega_BN_B");
  Eigen::VectorXd x = sc.layout().pack(hs);
  if (static_cast<std::size_t>(x.size()) != static_cast<std::size_t>(sc.layout().size())) {
    throw std::runtime_error("pack(hub) size differs from the layout size");
  }
  // State layout (state_layout.h): per effector its kNumCoords coordinates, then their rates.
  backsub::forEachEffectorType([&](auto tag) {
    using E = typename decltype(tag)::Effector;
    const json& list = listOf(E::kListName);
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string path = std::string(E::kListName) + "[" + std::to_string(i) + "]";
      const auto off = static_cast<Eigen::Index>(sc.layout().coordinates(tag, i));
      for (int c = 0; c < E::kNumCoords; ++c) {
        const std::string coord = E::kCoordNames[static_cast<std::size_t>(c)];
        const std::string rate = coord + "_dot";
        x(off + c) = num(field(list[i], coord, path), path + "." + coord);
        x(off + E::kNumCoords + c) = num(field(list[i], rate, path), path + "." + rate);
      }
    }
  });

  Eigen::MatrixXd M;
  Eigen::VectorXd f;
  massMatrix(sc, x, &M, &f);

  std::ostringstream os;
  os << "{\n  \"state\": " << vecJson(x) << ",\n  \"M\": " << matJson(M) << ",\n  \"f\": "
     << vecJson(f) << ",\n  \"acc\": {";
  std::size_t numMethods = 0;
  const backsub::Method* methods = backsub::cli::allMethods(&numMethods);
  bool first = true;
  for (std::size_t k = 0; k < numMethods; ++k) {
    const Eigen::VectorXd acc = backsub::Evaluator(sc, methods[k]).accelerations(x);
    os << (first ? "\n" : ",\n") << "    \"" << backsub::cli::methodName(methods[k]) << "\": " << vecJson(acc);
    first = false;
  }
  const backsub::Diagnostics d = diagnostics(sc, x);
  os << "\n  },\n  \"diagnostics\": {\n"
     << "    \"totalEnergy\": " << fmt(d.totalEnergy) << ",\n"
     << "    \"angularMomentum_N\": " << vecJson(d.angularMomentum_N) << ",\n"
     << "    \"rotationalEnergy\": " << fmt(d.rotationalEnergy) << ",\n"
     << "    \"rotationalAngularMomentum_N\": " << vecJson(d.rotationalAngularMomentum_N) << ",\n"
     << "    \"orbitalEnergy\": " << fmt(d.orbitalEnergy) << ",\n"
     << "    \"orbitalAngularMomentum_N\": " << vecJson(d.orbitalAngularMomentum_N) << ",\n"
     << "    \"mass\": " << fmt(d.mass) << ",\n"
     << "    \"r_CN_N\": " << vecJson(d.r_CN_N) << "\n  }\n}\n";
  std::cout << os.str();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc == 2 && std::string(argv[1]) == "--list-types") return listTypes();
    if (argc != 1) throw std::runtime_error("usage: oracle_dump [--list-types] < description.json");
    return run();
  } catch (const std::exception& e) {
    std::cerr << "oracle_dump: " << e.what() << '\n';
    return 1;
  }
}
