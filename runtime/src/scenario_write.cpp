// Scenario -> file format, laid out for people: one field per line, matrices as rows.

#include <charconv>
#include <cstdio>
#include <sstream>

#include <backsub/scenario.h>

namespace backsub {
namespace {

std::string vec(const Vec3& v) {
  return "[" + formatRoundTrip(v(0)) + ", " + formatRoundTrip(v(1)) + ", " + formatRoundTrip(v(2)) +
         "]";
}

std::string mat(const Mat3& m) {
  std::string s = "[";
  for (int r = 0; r < 3; ++r) s += (r ? ", " : "") + vec(m.row(r).transpose());
  return s + "]";
}

std::string value(double v) { return formatRoundTrip(v); }
std::string value(const Vec3& v) { return vec(v); }
std::string value(const Mat3& m) { return mat(m); }

// Writes `"name": value` lines of one object, separated by commas.
class ObjectWriter {
 public:
  ObjectWriter(std::ostringstream& out, std::string indent) : out_(out), indent_(std::move(indent)) {}
  void field(const std::string& name, const std::string& text) {
    out_ << (first_ ? "\n" : ",\n") << indent_ << '"' << name << "\": " << text;
    first_ = false;
  }

 private:
  std::ostringstream& out_;
  std::string indent_;
  bool first_ = true;
};

template <typename Type, typename Params>
void writeParams(ObjectWriter& w, const Params& params) {
  Type::visitParams(params, [&](const char* name, gen::ParamRule, const auto& member) {
    w.field(name, value(member));
  });
}

template <template <typename> class T>
void writeList(std::ostringstream& out, const std::vector<EffectorState<T>>& list) {
  using Type = T<double>;
  out << ",\n  \"" << Type::kListName << "\": [";
  for (std::size_t i = 0; i < list.size(); ++i) {
    out << (i ? ",\n    {" : "\n    {");
    ObjectWriter w(out, "      ");
    writeParams<Type>(w, list[i].params);
    for (int c = 0; c < Type::kNumCoords; ++c) {
      const std::string coord = Type::kCoordNames[static_cast<std::size_t>(c)];
      w.field(coord, value(list[i].q(c)));
      w.field(coord + "_dot", value(list[i].qDot(c)));
    }
    out << "\n    }";
  }
  out << (list.empty() ? "]" : "\n  ]");
}

}  // namespace

std::string formatRoundTrip(double v) {
  char buf[64];
  const auto result = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, result.ptr);
}

std::string format17(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string scenarioToJson(const Scenario& s) {
  std::ostringstream out;
  out << "{\n  \"hub\": {";
  {
    ObjectWriter w(out, "    ");
    writeParams<gen::Hub<double>>(w, s.hub);
    w.field("r_BN_N", vec(s.hubState.r_BN_N));
    w.field("v_BN_N", vec(s.hubState.v_BN_N));
    w.field("sigma_BN", vec(s.hubState.sigma_BN));
    w.field("omega_BN_B", vec(s.hubState.omega_BN_B));
  }
  out << "\n  }";
  s.forEachList([&](const auto& list) { writeList(out, list); });
  out << ",\n  \"external\": {\"force_B\": " << vec(s.force_B) << ", \"torque_B\": " << vec(s.torque_B)
      << "}";
  if (s.mu != 0) out << ",\n  \"gravity\": {\"mu\": " << value(s.mu) << "}";
  const SimulationSettings& sim = s.simulation;
  out << ",\n  \"simulation\": {\"integrator\": \"" << integratorName(sim.integrator.kind)
      << "\", \"dt\": "
      << value(sim.integrator.dt) << ", \"duration\": " << value(sim.duration)
      << ", \"output_every\": " << sim.outputEvery << ",\n                 \"rel_tol\": "
      << value(sim.integrator.relTol) << ", \"abs_tol\": " << value(sim.integrator.absTol) << "}";
  out << "\n}\n";
  return out.str();
}

}  // namespace backsub
