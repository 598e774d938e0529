// Successful runs of the binary: the default scenario, CSV and --final outputs, continuing a run,
// and `derivatives` (shape, methods, an independent hand check).

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <backsub/generated/registry.h>
#include <sstream>

#include "cli_runner.h"
#include "test_scenarios.h"

namespace backsub::test {
namespace {

using nlohmann::json;

json parseJson(const std::string& text) {
  return json::parse(text);  // throws (and fails the test) on malformed output
}

void expectSuccess(const RunResult& r) {
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.err, "") << "stderr is not a terminal here, so no progress bar either";
}

// A panel-and-slosh scenario without gravity, with a step that is a power of two so that
// durations are exact multiples of it.
json continuationScenario(double duration) {
  json s = goodScenario();
  s.erase("gravity");
  s["hub"]["r_BN_N"] = {0, 0, 0};
  s["hub"]["v_BN_N"] = {0.1, 0, 0};
  s["external"]["torque_B"] = {0.5, -0.2, 0.1};
  s["simulation"] = {{"integrator", "rk4"}, {"dt", 0.0078125}, {"duration", duration}, {"output_every", 8}};
  return s;
}

// Every state number of a scenario file, in a fixed order.
std::vector<double> stateOf(const json& s) {
  std::vector<double> v;
  for (const char* f : {"r_BN_N", "v_BN_N", "sigma_BN", "omega_BN_B"}) {
    for (double x : s["hub"][f]) v.push_back(x);
  }
  for (const char* list : {"hinged_rigid_bodies", "linear_spring_mass_dampers"}) {
    for (const json& e : s[list]) {
      for (const auto& item : e.items()) {
        const std::string& k = item.key();
        if (k == "theta" || k == "theta_dot" || k == "rho" || k == "rho_dot") v.push_back(item.value());
      }
    }
  }
  return v;
}

TEST(Default, SimulateWithoutArgumentsPrintsTheSummary) {
  const RunResult r = runBacksub({"simulate"});
  expectSuccess(r);
  for (const char* part : {"built-in default", "method      backsub", "rk4", "steps       10000",
                           "wall time", "final time  100 s", "omega_BN_B", "hinged_rigid_bodies (10)",
                           "linear_spring_mass_dampers (10)", "total energy", "angular momentum"}) {
    EXPECT_NE(r.out.find(part), std::string::npos) << part << "\n" << r.out;
  }
}

TEST(Default, JsonSummaryMatchesScenariosDefaultJson) {
  const RunResult builtIn = runBacksub({"simulate", "--json"});
  const RunResult file = runBacksub({"simulate", BACKSUB_SOURCE_DIR "/scenarios/default.json", "--json"});
  expectSuccess(builtIn);
  expectSuccess(file);
  const json a = parseJson(builtIn.out), b = parseJson(file.out);
  EXPECT_EQ(a["steps"], 10000);
  EXPECT_EQ(a["method"], "backsub");
  EXPECT_EQ(a["integrator"], "rk4");
  EXPECT_DOUBLE_EQ(a["final_time"].get<double>(), 100.0);
  EXPECT_GT(a["wall_time_s"].get<double>(), 0.0);
  EXPECT_EQ(a["hinged_rigid_bodies"].size(), 10u);
  EXPECT_EQ(a["linear_spring_mass_dampers"].size(), 10u);
  // Undamped and load-free: both are conserved up to the integration error.
  EXPECT_LT(a["energy"]["relative_drift"].get<double>(), 1e-6);
  EXPECT_LT(a["angular_momentum_N"]["relative_drift"].get<double>(), 1e-6);
  for (const char* key : {"hub", "hinged_rigid_bodies", "linear_spring_mass_dampers", "energy"}) {
    EXPECT_EQ(a[key], b[key]) << key;  // the embedded scenario is the file
  }
}

TEST(Simulate, CsvHasTheDocumentedColumnsAndEveryNthStep) {
  const TempDir dir;
  writeFile(dir.file("s.json"), continuationScenario(0.5).dump());
  const RunResult r = runBacksub({"simulate", dir.file("s.json"), "--out", dir.file("h.csv"), "--final",
                                  dir.file("f.json")});
  expectSuccess(r);
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"f.json", "h.csv", "s.json"}));
  const std::vector<std::string> rows = lines(readFile(dir.file("h.csv")));
  std::vector<std::string> expected = {"t"};
  for (const char* f : {"r_BN_N", "v_BN_N", "sigma_BN", "omega_BN_B"}) {
    for (int i = 0; i < 3; ++i) expected.push_back(std::string(f) + "_" + std::to_string(i));
  }
  for (int i = 0; i < 2; ++i) {
    for (const char* c : {"theta", "theta_dot"}) {
      expected.push_back("hinged_rigid_bodies_" + std::to_string(i) + "_" + c);
    }
  }
  for (int i = 0; i < 2; ++i) {
    for (const char* c : {"rho", "rho_dot"}) {
      expected.push_back("linear_spring_mass_dampers_" + std::to_string(i) + "_" + c);
    }
  }
  for (const char* e : {"total_energy", "H_N_0", "H_N_1", "H_N_2"}) expected.push_back(e);
  std::string header;
  for (const auto& c : expected) header += (header.empty() ? "" : ",") + c;
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows[0].compare(0, header.size(), header), 0) << rows[0];
  const std::size_t columns = static_cast<std::size_t>(std::count(rows[0].begin(), rows[0].end(), ',')) + 1;

  // 64 steps, a row every 8th, plus t = 0.
  ASSERT_EQ(rows.size(), 1u + 1u + 64u / 8u);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    EXPECT_EQ(static_cast<std::size_t>(std::count(rows[i].begin(), rows[i].end(), ',')) + 1, columns);
    EXPECT_DOUBLE_EQ(std::stod(rows[i]), 0.0625 * static_cast<double>(i - 1));
  }
  // The last row is the --final state.
  std::vector<double> last;
  std::stringstream cells(rows.back());
  for (std::string cell; std::getline(cells, cell, ',');) last.push_back(std::stod(cell));
  const json final = parseJson(readFile(dir.file("f.json")));
  const std::vector<double> state = stateOf(final);
  ASSERT_GE(last.size(), 1 + state.size());
  // stateOf lists a panel's theta, theta_dot as the CSV does (state-vector order).
  for (std::size_t i = 0; i < state.size(); ++i) EXPECT_EQ(last[1 + i], state[i]) << i;
}

TEST(Simulate, ContinuingFromFinalEqualsOneLongerRun) {
  const TempDir dir;
  writeFile(dir.file("half.json"), continuationScenario(0.5).dump());
  writeFile(dir.file("whole.json"), continuationScenario(1.0).dump());
  expectSuccess(runBacksub({"simulate", dir.file("half.json"), "--final", dir.file("mid.json")}));
  expectSuccess(runBacksub({"simulate", dir.file("mid.json"), "--final", dir.file("end1.json")}));
  expectSuccess(runBacksub({"simulate", dir.file("whole.json"), "--final", dir.file("end2.json")}));
  const json mid = parseJson(readFile(dir.file("mid.json")));
  EXPECT_EQ(mid["simulation"]["duration"], 0.5);
  EXPECT_EQ(mid["hub"]["mass"], 750);
  const std::vector<double> a = stateOf(parseJson(readFile(dir.file("end1.json"))));
  const std::vector<double> b = stateOf(parseJson(readFile(dir.file("end2.json"))));
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), 12u + 8u);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-12 * std::max(1.0, std::abs(b[i]))) << i;
  EXPECT_NE(stateOf(mid), stateOf(continuationScenario(0.5)));  // it did move
}

// It used to, silently replacing the user's input; no output may be an input.
TEST(Simulate, FinalMayNotReplaceTheScenarioItself) {
  const TempDir dir;
  const std::string original = continuationScenario(0.25).dump();
  writeFile(dir.file("s.json"), original);
  const RunResult r = runBacksub({"simulate", dir.file("s.json"), "--final", dir.file("s.json")});
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("--final would overwrite the scenario"), std::string::npos) << r.err;
  EXPECT_EQ(readFile(dir.file("s.json")), original);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"s.json"});
}

TEST(Simulate, Rkf45AndGravityReportOrbitalAndRotationalDrift) {
  const TempDir dir;
  json s = goodScenario();
  s["simulation"] = {{"integrator", "rkf45"}, {"dt", 0.05}, {"duration", 0.5}, {"rel_tol", 1e-10},
                     {"abs_tol", 1e-12}};
  writeFile(dir.file("s.json"), s.dump());
  const RunResult r = runBacksub({"simulate", dir.file("s.json"), "--json", "--method", "lu"});
  expectSuccess(r);
  const json j = parseJson(r.out);
  EXPECT_EQ(j["integrator"], "rkf45");
  EXPECT_EQ(j["method"], "lu");
  EXPECT_DOUBLE_EQ(j["final_time"].get<double>(), 0.5);
  for (const char* key : {"rotational_energy", "rotational_angular_momentum_N", "orbital_energy",
                          "orbital_angular_momentum_N"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
}

TEST(Simulate, ScenarioFromStandardInput) {
  const RunResult r = runBacksub({"simulate", "-", "--json"}, continuationScenario(0.0625).dump());
  expectSuccess(r);
  EXPECT_EQ(parseJson(r.out)["steps"], 8);
}

TEST(Simulate, ADivergingRunExits1AndLeavesNoFiles) {
  const TempDir dir;
  json s = continuationScenario(1000.0);
  s["hinged_rigid_bodies"][0]["k"] = 1e12;  // RK4 with dt = 1 s is wildly unstable for this
  s["simulation"] = {{"integrator", "rk4"}, {"dt", 1.0}, {"duration", 1000.0}, {"output_every", 1}};
  writeFile(dir.file("s.json"), s.dump());
  const RunResult r = runBacksub({"simulate", dir.file("s.json"), "--out", dir.file("h.csv"), "--final",
                                  dir.file("f.json")});
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"s.json"});
}

TEST(Simulate, UnwritableOutputExits1) {
  const TempDir dir;
  writeFile(dir.file("s.json"), continuationScenario(0.0625).dump());
  const RunResult r = runBacksub({"simulate", dir.file("s.json"), "--out", dir.file("no/such/dir/h.csv")});
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"s.json"});
}

TEST(Derivatives, ShapeAndAgreementOfEveryMethod) {
  const TempDir dir;
  writeFile(dir.file("s.json"), goodScenario().dump());
  const RunResult base = runBacksub({"derivatives", dir.file("s.json")});
  expectSuccess(base);
  const json ref = parseJson(base.out);
  ASSERT_TRUE(ref.is_object());
  EXPECT_EQ(ref.size(), 1u + backsub::gen::EffectorTypes::size);  // hub and one list per type
  EXPECT_EQ(ref["hub"].size(), 2u);
  EXPECT_EQ(ref["hub"]["rDDot_BN_N"].size(), 3u);
  EXPECT_EQ(ref["hub"]["omegaDot_BN_B"].size(), 3u);
  ASSERT_EQ(ref["hinged_rigid_bodies"].size(), 2u);
  ASSERT_EQ(ref["linear_spring_mass_dampers"].size(), 2u);
  for (const char* list : {"hinged_rigid_bodies", "linear_spring_mass_dampers"}) {
    for (const json& e : ref[list]) {
      EXPECT_EQ(e.size(), 1u);
      EXPECT_TRUE(e.begin().value().is_number()) << e;
    }
  }
  EXPECT_TRUE(ref["hinged_rigid_bodies"][0].contains("theta_ddot"));
  EXPECT_TRUE(ref["linear_spring_mass_dampers"][0].contains("rho_ddot"));

  const auto near = [](double a, double b) { return std::abs(a - b) <= 1e-10 * std::max(1.0, std::abs(b)); };
  for (const char* method : {"backsub", "householder-qr", "col-piv-qr", "lu", "ldlt"}) {
    const RunResult r = runBacksub({"derivatives", dir.file("s.json"), "--method", method});
    expectSuccess(r);
    const json j = parseJson(r.out);
    for (const char* v : {"rDDot_BN_N", "omegaDot_BN_B"}) {
      for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_PRED2(near, j["hub"][v][i].get<double>(), ref["hub"][v][i].get<double>()) << method << v << i;
      }
    }
    for (std::size_t i = 0; i < 2; ++i) {
      EXPECT_PRED2(near, j["hinged_rigid_bodies"][i]["theta_ddot"].get<double>(),
                   ref["hinged_rigid_bodies"][i]["theta_ddot"].get<double>()) << method;
      EXPECT_PRED2(near, j["linear_spring_mass_dampers"][i]["rho_ddot"].get<double>(),
                   ref["linear_spring_mass_dampers"][i]["rho_ddot"].get<double>()) << method;
    }
  }
}

// --simd, else BACKSUB_SIMD, picks back-substitution's instruction set (read by the CLI, not the
// library): the same derivative to rounding on every path, and the option wins over the variable.
TEST(Derivatives, SimdOptionAndVariableChooseThePath) {
  const TempDir dir;
  writeFile(dir.file("s.json"), goodScenario().dump());
  const RunResult scalar = runBacksub({"derivatives", dir.file("s.json"), "--simd", "scalar"});
  const RunResult sse2 = runBacksub({"derivatives", dir.file("s.json"), "--simd", "sse2"});
  expectSuccess(scalar);
  expectSuccess(sse2);
  const json a = parseJson(scalar.out), b = parseJson(sse2.out);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(a["hub"]["omegaDot_BN_B"][i].get<double>(), b["hub"]["omegaDot_BN_B"][i].get<double>(), 1e-12);
  }
  expectSuccess(runBacksub({"simulate", dir.file("s.json"), "--simd", "scalar", "--json"}));

  setenv("BACKSUB_SIMD", "neon", 1);
  const RunResult bad = runBacksub({"simulate", dir.file("s.json")});
  const RunResult forced = runBacksub({"derivatives", dir.file("s.json"), "--simd", "scalar"});
  unsetenv("BACKSUB_SIMD");
  EXPECT_EQ(bad.exitCode, 2) << bad.err;
  EXPECT_NE(bad.err.find("BACKSUB_SIMD: must be scalar, sse2, avx2 or avx512, is 'neon'"), std::string::npos) << bad.err;
  expectSuccess(forced);
  EXPECT_EQ(forced.out, scalar.out);
}

TEST(Derivatives, RigidHubMatchesEulerEquationsAndListsEmptyTypes) {
  // No effectors: omegaDot = I^-1 (L - w x I w), rDDot_N = dcm_NB F / m, computed here by hand.
  json s;
  const Eigen::Matrix3d I = (Eigen::Matrix3d() << 900, 5, -3, 5, 800, 2, -3, 2, 600).finished();
  const Eigen::Vector3d w(0.1, -0.2, 0.3), L(1, 2, -3), F(10, -20, 5), sigma(0.1, -0.2, 0.3);
  s["hub"] = {{"mass", 750.0}, {"r_BcB_B", {0, 0, 0}}, {"I_Bc_B", {{900, 5, -3}, {5, 800, 2}, {-3, 2, 600}}},
              {"r_BN_N", {0, 0, 0}}, {"v_BN_N", {0, 0, 0}}, {"sigma_BN", {0.1, -0.2, 0.3}},
              {"omega_BN_B", {0.1, -0.2, 0.3}}};
  s["external"] = {{"force_B", {10, -20, 5}}, {"torque_B", {1, 2, -3}}};
  const TempDir dir;
  writeFile(dir.file("hub.json"), s.dump());
  const RunResult r = runBacksub({"derivatives", dir.file("hub.json")});
  expectSuccess(r);
  const json j = parseJson(r.out);
  EXPECT_EQ(j["hinged_rigid_bodies"], json::array());
  EXPECT_EQ(j["linear_spring_mass_dampers"], json::array());

  const Eigen::Vector3d omegaDot = I.ldlt().solve(L - w.cross(I * w));
  const double s2 = sigma.squaredNorm();
  Eigen::Matrix3d tilde;
  tilde << 0, -sigma(2), sigma(1), sigma(2), 0, -sigma(0), -sigma(1), sigma(0), 0;
  const Eigen::Matrix3d dcm_BN = Eigen::Matrix3d::Identity() + (8 * tilde * tilde - 4 * (1 - s2) * tilde) / ((1 + s2) * (1 + s2));
  const Eigen::Vector3d rDDot = dcm_BN.transpose() * F / 750.0;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(j["hub"]["omegaDot_BN_B"][static_cast<std::size_t>(i)].get<double>(), omegaDot(i), 1e-15);
    EXPECT_NEAR(j["hub"]["rDDot_BN_N"][static_cast<std::size_t>(i)].get<double>(), rDDot(i), 1e-15);
  }
}

TEST(Help, HelpPrintsUsageAndExits0) {
  for (const auto& args : std::vector<std::vector<std::string>>{{"--help"}, {"help"}, {"-h"}, {"simulate", "--help"}}) {
    const RunResult r = runBacksub(args);
    EXPECT_EQ(r.exitCode, 0);
    EXPECT_NE(r.out.find("usage: backsub"), std::string::npos);
    EXPECT_NE(r.out.find("--method"), std::string::npos);
  }
}

TEST(Scenarios, EveryShippedScenarioValidates) {
  for (const char* name : {"default", "one_panel", "one_slosh", "hub_only", "orbit", "damped", "rkf45",
                           "panel_and_slosh"}) {
    const RunResult r = runBacksub({"validate", std::string(BACKSUB_SOURCE_DIR "/scenarios/") + name + ".json"});
    EXPECT_EQ(r.exitCode, 0) << name << ": " << r.err;
    EXPECT_EQ(r.out, "ok\n") << name;
  }
}

}  // namespace
}  // namespace backsub::test
