// oracle_dump: reads a system description (JSON) on stdin, builds a backsub::Model from it and
// prints, as one JSON object with 17 significant digits, what the independent SymPy derivations in
// test_kanes_method.py and test_generic_kanes_method.py compare against:
//   M, f          Model::massMatrix (x = [rDDot_BN_B; omegaDot_BN_B; qDDot], no gravity)
//   acc           Model::accelerations per method ("backsub", "householder-qr", ...)
//   diagnostics   Model::diagnostics
//   state         the packed state vector (for debugging the layout)
//
// Input: a scenario file's text (docs/scenario-format.md), read, validated and built by the
// library's own loader, so the oracle checks the same path the command line takes.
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
#include <backsub/full_matrix.h>
#include <backsub/scenario.h>
#include <backsub/methods.h>

namespace {

using nlohmann::json;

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
  const backsub::Scenario scenario =
      backsub::parseScenario(backsub::readScenarioText(std::cin, "<stdin>"), "<stdin>");
  const backsub::Model sc = backsub::buildModel(scenario);
  const Eigen::VectorXd x = backsub::initialState(scenario, sc);

  Eigen::MatrixXd M;
  Eigen::VectorXd f;
  massMatrix(sc, x, &M, &f);

  std::ostringstream os;
  os << "{\n  \"state\": " << vecJson(x) << ",\n  \"M\": " << matJson(M) << ",\n  \"f\": "
     << vecJson(f) << ",\n  \"acc\": {";
  bool first = true;
  for (const backsub::Method method : backsub::kAllMethods) {
    const Eigen::VectorXd acc = backsub::Evaluator(sc, method).accelerations(x);
    os << (first ? "\n" : ",\n") << "    \"" << backsub::methodName(method) << "\": " << vecJson(acc);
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
