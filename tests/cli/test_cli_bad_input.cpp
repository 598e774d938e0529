// Every rejection rule of docs/scenario-format.md and every usage error, through the real binary: exit
// status 2, exactly one stderr line that starts with the field path, and no file left behind.

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "test_scenarios.h"

namespace backsub::test {
namespace {

using nlohmann::json;
using Mutation = std::function<void(json&)>;

struct BadCase {
  std::string name;
  std::function<std::string()> text;  // file content; nullptr: no file at all
  std::string path;                   // expected field path; "@FILE@" is the scenario's path
};

// Test names in ctest show the case name instead of the struct's bytes.
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

std::string mutated(const Mutation& m) {
  json j = goodScenario();
  m(j);
  return j.dump(2);
}

// For what JSON cannot hold (NaN, 1e999, duplicate keys): mark the spot, then splice raw text.
std::string spliced(const Mutation& mark, const std::string& raw) {
  std::string text = mutated(mark);
  const std::string marker = "\"@RAW@\"";
  text.replace(text.find(marker), marker.size(), raw);
  return text;
}

json& panel(json& j, int i) { return j["hinged_rigid_bodies"][static_cast<std::size_t>(i)]; }
json& slosh(json& j, int i) { return j["linear_spring_mass_dampers"][static_cast<std::size_t>(i)]; }

std::vector<BadCase> badCases() {
  std::vector<BadCase> c;
  auto add = [&](std::string name, Mutation m, std::string path) {
    c.push_back({std::move(name), [m] { return mutated(m); }, std::move(path)});
  };
  auto addRaw = [&](std::string name, Mutation mark, std::string raw, std::string path) {
    c.push_back({std::move(name), [mark, raw] { return spliced(mark, raw); }, std::move(path)});
  };
  auto addText = [&](std::string name, std::string text, std::string path) {
    c.push_back({std::move(name), [text] { return text; }, std::move(path)});
  };
  const json rotZ90 = {{0, 1, 0}, {-1, 0, 0}, {0, 0, 1}};

  // Missing fields, at every level.
  add("MissingHub", [](json& j) { j.erase("hub"); }, "hub");
  add("MissingHubMass", [](json& j) { j["hub"].erase("mass"); }, "hub.mass");
  add("MissingHubInertia", [](json& j) { j["hub"].erase("I_Bc_B"); }, "hub.I_Bc_B");
  add("MissingHubOmega", [](json& j) { j["hub"].erase("omega_BN_B"); }, "hub.omega_BN_B");
  add("MissingPanelDcm", [](json& j) { panel(j, 1).erase("dcm_HB"); }, "hinged_rigid_bodies[1].dcm_HB");
  add("MissingPanelD", [](json& j) { panel(j, 0).erase("d"); }, "hinged_rigid_bodies[0].d");
  add("MissingPanelThetaDot", [](json& j) { panel(j, 0).erase("theta_dot"); },
      "hinged_rigid_bodies[0].theta_dot");
  add("MissingSloshPHat", [](json& j) { slosh(j, 1).erase("p_hat_B"); },
      "linear_spring_mass_dampers[1].p_hat_B");
  add("MissingSloshRho", [](json& j) { slosh(j, 0).erase("rho"); }, "linear_spring_mass_dampers[0].rho");
  add("MissingGravityMu", [](json& j) { j["gravity"].erase("mu"); }, "gravity.mu");
  add("MissingSimulationDt", [](json& j) { j["simulation"].erase("dt"); }, "simulation.dt");
  add("MissingSimulationDuration", [](json& j) { j["simulation"].erase("duration"); },
      "simulation.duration");

  // Unknown fields, at every level.
  add("UnknownTopLevel", [](json& j) { j["hinged_rigid_body"] = json::array(); }, "hinged_rigid_body");
  add("UnknownHubField", [](json& j) { j["hub"]["Mass"] = 1.0; }, "hub.Mass");
  add("UnknownPanelField", [](json& j) { panel(j, 1)["thetadot"] = 0.0; },
      "hinged_rigid_bodies[1].thetadot");
  add("UnknownSloshField", [](json& j) { slosh(j, 0)["spring"] = 1.0; },
      "linear_spring_mass_dampers[0].spring");
  add("UnknownExternalField", [](json& j) { j["external"]["moment_B"] = {0, 0, 0}; },
      "external.moment_B");
  add("UnknownGravityField", [](json& j) { j["gravity"]["J2"] = 1e-3; }, "gravity.J2");
  add("UnknownSimulationField", [](json& j) { j["simulation"]["step"] = 0.1; }, "simulation.step");

  // Wrong shapes and types.
  add("VectorOfTwo", [](json& j) { j["hub"]["r_BcB_B"] = {0, 0}; }, "hub.r_BcB_B");
  add("VectorOfFour", [](json& j) { panel(j, 0)["r_HB_B"] = {0, 0, 1, 0}; },
      "hinged_rigid_bodies[0].r_HB_B");
  add("VectorAsNumber", [](json& j) { j["hub"]["r_BN_N"] = 0.0; }, "hub.r_BN_N");
  add("VectorElementString", [](json& j) { j["hub"]["v_BN_N"][1] = "7546"; }, "hub.v_BN_N");
  add("MatrixFlat", [](json& j) { j["hub"]["I_Bc_B"] = {900, 0, 0, 0, 800, 0, 0, 0, 600}; },
      "hub.I_Bc_B");
  add("Matrix3x2", [](json& j) { panel(j, 1)["dcm_HB"] = {{1, 0}, {0, 1}, {0, 0}}; },
      "hinged_rigid_bodies[1].dcm_HB");
  add("MatrixRowOfFour", [](json& j) { panel(j, 0)["I_Sc_S"][2] = {0, 0, 50, 0}; },
      "hinged_rigid_bodies[0].I_Sc_S");
  add("MatrixTwoRows", [](json& j) { panel(j, 0)["I_Sc_S"].erase(2); }, "hinged_rigid_bodies[0].I_Sc_S");
  add("NumberAsString", [](json& j) { j["hub"]["mass"] = "750"; }, "hub.mass");
  add("NumberAsArray", [](json& j) { j["hub"]["mass"] = {750}; }, "hub.mass");
  add("NumberAsBoolean", [](json& j) { panel(j, 0)["k"] = true; }, "hinged_rigid_bodies[0].k");
  add("NumberAsNull", [](json& j) { slosh(j, 1)["rho_dot"] = nullptr; },
      "linear_spring_mass_dampers[1].rho_dot");
  add("ListAsObject", [](json& j) { j["hinged_rigid_bodies"] = json::object(); }, "hinged_rigid_bodies");
  add("ListElementNumber", [](json& j) { slosh(j, 1) = 3; }, "linear_spring_mass_dampers[1]");
  add("HubAsArray", [](json& j) { j["hub"] = json::array(); }, "hub");
  add("ExternalAsNumber", [](json& j) { j["external"] = 0; }, "external");
  add("SimulationAsString", [](json& j) { j["simulation"] = "rk4"; }, "simulation");
  add("IntegratorAsNumber", [](json& j) { j["simulation"]["integrator"] = 4; }, "simulation.integrator");

  // Non-finite numbers: JSON cannot spell them, but Python writes NaN and Infinity.
  addRaw("OverflowingNumber", [](json& j) { j["hub"]["mass"] = "@RAW@"; }, "1e999", "hub.mass");
  addRaw("NaNLiteral", [](json& j) { panel(j, 1)["theta"] = "@RAW@"; }, "NaN",
         "hinged_rigid_bodies[1].theta");
  addRaw("NegativeInfinityInVector", [](json& j) { slosh(j, 0)["r_PB_B"][2] = "@RAW@"; },
         "-Infinity", "linear_spring_mass_dampers[0].r_PB_B");
  addRaw("InfinityInMatrix", [](json& j) { j["hub"]["I_Bc_B"][1][1] = "@RAW@"; }, "Infinity",
         "hub.I_Bc_B");
  addRaw("NaNDt", [](json& j) { j["simulation"]["dt"] = "@RAW@"; }, "NaN", "simulation.dt");
  addRaw("NegativeOverflowMu", [](json& j) { j["gravity"]["mu"] = "@RAW@"; }, "-1e400", "gravity.mu");

  // Masses.
  add("HubMassZero", [](json& j) { j["hub"]["mass"] = 0.0; }, "hub.mass");
  add("HubMassNegative", [](json& j) { j["hub"]["mass"] = -750.0; }, "hub.mass");
  add("PanelMassZero", [](json& j) { panel(j, 1)["mass"] = 0; }, "hinged_rigid_bodies[1].mass");
  add("SloshMassNegative", [](json& j) { slosh(j, 1)["mass"] = -1.0; },
      "linear_spring_mass_dampers[1].mass");

  // Inertias: symmetric, positive-definite, triangle inequality.
  add("HubInertiaAsymmetric", [](json& j) { j["hub"]["I_Bc_B"][0][1] = 6; }, "hub.I_Bc_B");
  add("HubInertiaTriangle", [](json& j) { j["hub"]["I_Bc_B"] = {{100, 0, 0}, {0, 100, 0}, {0, 0, 300}}; },
      "hub.I_Bc_B");
  add("HubInertiaZero", [](json& j) { j["hub"]["I_Bc_B"] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}; },
      "hub.I_Bc_B");
  add("PanelInertiaNotPositiveDefinite",
      [](json& j) { panel(j, 0)["I_Sc_S"] = {{-100, 0, 0}, {0, 50, 0}, {0, 0, 50}}; },
      "hinged_rigid_bodies[0].I_Sc_S");
  add("PanelInertiaIndefiniteOffDiagonal",
      [](json& j) { panel(j, 1)["I_Sc_S"] = {{50, 60, 0}, {60, 50, 0}, {0, 0, 80}}; },
      "hinged_rigid_bodies[1].I_Sc_S");
  add("PanelInertiaTriangle",
      [](json& j) { panel(j, 1)["I_Sc_S"] = {{10, 0, 0}, {0, 10, 0}, {0, 0, 20.001}}; },
      "hinged_rigid_bodies[1].I_Sc_S");
  add("PanelInertiaAsymmetric", [](json& j) { panel(j, 1)["I_Sc_S"][1][0] = 1.001; },
      "hinged_rigid_bodies[1].I_Sc_S");

  // d, k, c.
  add("PanelDZero", [](json& j) { panel(j, 0)["d"] = 0.0; }, "hinged_rigid_bodies[0].d");
  add("PanelDNegative", [](json& j) { panel(j, 1)["d"] = -1.5; }, "hinged_rigid_bodies[1].d");
  add("PanelKNegative", [](json& j) { panel(j, 1)["k"] = -1.0; }, "hinged_rigid_bodies[1].k");
  add("PanelCNegative", [](json& j) { panel(j, 0)["c"] = -0.1; }, "hinged_rigid_bodies[0].c");
  add("SloshKNegative", [](json& j) { slosh(j, 0)["k"] = -100.0; }, "linear_spring_mass_dampers[0].k");
  add("SloshCNegative", [](json& j) { slosh(j, 1)["c"] = -1e-9; }, "linear_spring_mass_dampers[1].c");

  // Unit vectors and rotations, tolerance 1e-9.
  add("PHatNotUnit", [](json& j) { slosh(j, 0)["p_hat_B"] = {1, 1, 0}; },
      "linear_spring_mass_dampers[0].p_hat_B");
  add("PHatSlightlyLong", [](json& j) { slosh(j, 1)["p_hat_B"] = {0, 0, 1 + 1e-8}; },
      "linear_spring_mass_dampers[1].p_hat_B");
  add("PHatZero", [](json& j) { slosh(j, 1)["p_hat_B"] = {0, 0, 0}; },
      "linear_spring_mass_dampers[1].p_hat_B");
  add("DcmScaled", [](json& j) { panel(j, 1)["dcm_HB"] = {{1.01, 0, 0}, {0, 1, 0}, {0, 0, 1}}; },
      "hinged_rigid_bodies[1].dcm_HB");
  add("DcmReflection", [](json& j) { panel(j, 1)["dcm_HB"] = {{1, 0, 0}, {0, 1, 0}, {0, 0, -1}}; },
      "hinged_rigid_bodies[1].dcm_HB");
  add("DcmSlightlyOff", [rotZ90](json& j) {
        panel(j, 0)["dcm_HB"] = rotZ90;
        panel(j, 0)["dcm_HB"][2][2] = 1 + 1e-8;
      }, "hinged_rigid_bodies[0].dcm_HB");
  add("DcmShear", [](json& j) { panel(j, 0)["dcm_HB"] = {{1, 0.1, 0}, {0, 1, 0}, {0, 0, 1}}; },
      "hinged_rigid_bodies[0].dcm_HB");

  // Simulation settings.
  add("DtZero", [](json& j) { j["simulation"]["dt"] = 0.0; }, "simulation.dt");
  add("DtNegative", [](json& j) { j["simulation"]["dt"] = -0.01; }, "simulation.dt");
  add("DurationNegative", [](json& j) { j["simulation"]["duration"] = -1.0; }, "simulation.duration");
  add("OutputEveryZero", [](json& j) { j["simulation"]["output_every"] = 0; }, "simulation.output_every");
  add("OutputEveryFraction", [](json& j) { j["simulation"]["output_every"] = 2.5; },
      "simulation.output_every");
  add("IntegratorUnknown", [](json& j) { j["simulation"]["integrator"] = "euler"; }, "simulation.integrator");
  add("IntegratorWrongCase", [](json& j) { j["simulation"]["integrator"] = "RK4"; }, "simulation.integrator");
  add("RelTolZero", [](json& j) {
        j["simulation"]["integrator"] = "rkf45";
        j["simulation"]["rel_tol"] = 0.0;
      }, "simulation.rel_tol");
  add("AbsTolNegative", [](json& j) { j["simulation"]["abs_tol"] = -1e-12; }, "simulation.abs_tol");
  add("GravityMuNegative", [](json& j) { j["gravity"]["mu"] = -1.0; }, "gravity.mu");

  // Point-mass gravity is singular where the system center of mass sits on the central body.
  auto hubOnly = [](json& j) {
    j.erase("hinged_rigid_bodies");
    j.erase("linear_spring_mass_dampers");
    j["hub"]["sigma_BN"] = {0, 0, 0};
  };
  add("GravityCenterOfMassAtCentralBody", [hubOnly](json& j) {
        hubOnly(j);
        j["hub"]["r_BcB_B"] = {0, 0, 0};
        j["hub"]["r_BN_N"] = {0, 0, 0};
      }, "hub.r_BN_N");
  add("GravityCenterOfMassOffsetOntoCentralBody", [hubOnly](json& j) {
        hubOnly(j);
        j["hub"]["r_BcB_B"] = {0.5, -0.25, 2};
        j["hub"]["r_BN_N"] = {-0.5, 0.25, -2};
      }, "hub.r_BN_N");

  // The control section (SPEC 7): names, K's shape, the period in RK4 steps, limits.
  const auto withControl = [](json& j) {
    j["control"] = {{"type", "linear_state_feedback"},
                    {"period", 0.05},
                    {"states", {"sigma_BN_0", "sigma_BN_1", "sigma_BN_2", "omega_BN_B_0", "omega_BN_B_1", "omega_BN_B_2"}},
                    {"inputs", {"torque_B[0]", "torque_B[1]", "torque_B[2]"}},
                    {"K", {{10, 0, 0, 100, 0, 0}, {0, 10, 0, 0, 100, 0}, {0, 0, 10, 0, 0, 100}}}};
  };
  add("ControlKWrongShape", [withControl](json& j) {
        withControl(j);
        j["control"]["K"] = {{1, 2}, {3, 4}};
      }, "control.K");
  add("ControlKRaggedRows", [withControl](json& j) {
        withControl(j);
        j["control"]["K"] = {{1, 2, 3, 4, 5, 6}, {1, 2, 3, 4, 5}, {1, 2, 3, 4, 5, 6}};
      }, "control.K");
  add("ControlKMissing", [withControl](json& j) {
        withControl(j);
        j["control"].erase("K");
      }, "control.K");
  add("ControlPeriodNotWholeSteps", [withControl](json& j) {
        withControl(j);
        j["control"]["period"] = 0.015;
      }, "control.period");
  add("ControlPeriodZero", [withControl](json& j) {
        withControl(j);
        j["control"]["period"] = 0.0;
      }, "control.period");
  add("ControlPeriodMissing", [withControl](json& j) {
        withControl(j);
        j["control"].erase("period");
      }, "control.period");
  add("ControlLimitNegative", [withControl](json& j) {
        withControl(j);
        j["control"]["limits"] = {1.0, -0.5, 1.0};
      }, "control.limits");
  add("ControlLimitsWrongLength", [withControl](json& j) {
        withControl(j);
        j["control"]["limits"] = {1.0, 1.0};
      }, "control.limits");
  add("ControlUnknownInput", [withControl](json& j) {
        withControl(j);
        j["control"]["inputs"][2] = "torque_B[3]";
      }, "control.inputs[2]");
  add("ControlUnknownState", [withControl](json& j) {
        withControl(j);
        j["control"]["states"][4] = "omega_BN_B_4";
      }, "control.states[4]");
  add("ControlAttitudePartly", [withControl](json& j) {
        withControl(j);
        j["control"]["states"] = {"sigma_BN_0", "sigma_BN_1"};
        j["control"]["K"] = {{1, 0}, {0, 1}, {0, 0}};
      }, "control.states");
  add("ControlXRefWrongLength", [withControl](json& j) {
        withControl(j);
        j["control"]["x_ref"] = {0, 0, 0};
      }, "control.x_ref");
  add("ControlUnknownType", [withControl](json& j) {
        withControl(j);
        j["control"]["type"] = "pid";
      }, "control.type");
  add("ControlUnknownField", [withControl](json& j) {
        withControl(j);
        j["control"]["gain"] = 1.0;
      }, "control.gain");
  add("ControlKFileMissing", [withControl](json& j) {
        withControl(j);
        j["control"].erase("K");
        j["control"]["K_file"] = "no_such_gain.npz";
      }, "control.K_file");

  // Whole-document problems name the file.
  addRaw("DuplicateKey", [](json& j) { j["hub"]["mass"] = "@RAW@"; }, "750, \"mass\": 750", "hub.mass");
  addText("TruncatedJson", mutated([](json&) {}).substr(0, 200), "@FILE@");
  addText("TrailingGarbage", mutated([](json&) {}) + "}", "@FILE@");
  addText("SingleQuotes", "{'hub': {}}", "@FILE@");
  addText("EmptyFile", "", "@FILE@");
  addText("WhitespaceOnly", " \n\t\n", "@FILE@");
  addText("TopLevelArray", "[" + mutated([](json&) {}) + "]", "@FILE@");
  addText("TopLevelNumber", "42", "@FILE@");
  c.push_back({"MissingFile", nullptr, "@FILE@"});
  return c;
}

void expectOneLineError(const RunResult& r, const std::string& path) {
  EXPECT_EQ(r.exitCode, 2) << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.back(), '\n') << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  const std::string prefix = "backsub: " + path + ": ";
  EXPECT_EQ(r.err.compare(0, prefix.size(), prefix), 0) << "expected '" << prefix << "...', got " << r.err;
}

class BadScenario : public ::testing::TestWithParam<BadCase> {
 protected:
  void SetUp() override {
    scenario_ = dir_.file("bad.json");
    if (GetParam().text) writeFile(scenario_, GetParam().text());
    path_ = GetParam().path == "@FILE@" ? scenario_ : GetParam().path;
    before_ = dir_.entries();
  }
  TempDir dir_;
  std::string scenario_, path_;
  std::vector<std::string> before_;
};

TEST_P(BadScenario, SimulateExits2WithOneLineAndWritesNothing) {
  const RunResult r = runBacksub({"simulate", scenario_, "--out", dir_.file("out.csv"), "--final",
                                  dir_.file("final.json")});
  expectOneLineError(r, path_);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(dir_.entries(), before_);
}

TEST_P(BadScenario, ValidateExits2WithOneLine) {
  const RunResult r = runBacksub({"validate", scenario_});
  expectOneLineError(r, path_);
  EXPECT_EQ(r.out, "");
}

TEST_P(BadScenario, DerivativesExits2WithOneLine) {
  const RunResult r = runBacksub({"derivatives", scenario_, "--method", "householder-qr"});
  expectOneLineError(r, path_);
  EXPECT_EQ(r.out, "");
}

INSTANTIATE_TEST_SUITE_P(Spec4, BadScenario, ::testing::ValuesIn(badCases()),
                         [](const ::testing::TestParamInfo<BadCase>& info) { return info.param.name; });

TEST(BadScenarioTable, TheGoodScenarioIsValid) {
  const TempDir dir;
  writeFile(dir.file("good.json"), goodScenario().dump(2));
  const RunResult r = runBacksub({"validate", dir.file("good.json")});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.out, "ok\n");
  EXPECT_EQ(r.err, "");
}

// Only the center of mass on the central body is singular: the hub's origin there, or gravity
// off, is fine.
TEST(BadScenarioTable, GravityRejectsOnlyACenterOfMassOnTheCentralBody) {
  const TempDir dir;
  auto validate = [&](const Mutation& m) {
    writeFile(dir.file("s.json"), mutated(m));
    return runBacksub({"validate", dir.file("s.json")});
  };
  const RunResult hubOriginAtN = validate([](json& j) { j["hub"]["r_BN_N"] = {0, 0, 0}; });
  EXPECT_EQ(hubOriginAtN.exitCode, 0) << hubOriginAtN.err;
  const RunResult gravityOff = validate([](json& j) {
    j.erase("hinged_rigid_bodies");
    j.erase("linear_spring_mass_dampers");
    j["hub"]["r_BcB_B"] = {0, 0, 0};
    j["hub"]["r_BN_N"] = {0, 0, 0};
    j["gravity"]["mu"] = 0.0;
  });
  EXPECT_EQ(gravityOff.exitCode, 0) << gravityOff.err;
  const RunResult singular = validate([](json& j) {
    j.erase("hinged_rigid_bodies");
    j.erase("linear_spring_mass_dampers");
    j["hub"]["r_BcB_B"] = {0, 0, 0};
    j["hub"]["r_BN_N"] = {0, 0, 0};
  });
  EXPECT_EQ(singular.exitCode, 2) << singular.err;
  EXPECT_NE(singular.err.find("center of mass"), std::string::npos) << singular.err;
  EXPECT_NE(singular.err.find("gravity.mu"), std::string::npos) << singular.err;
}

TEST(BadScenarioTable, ExistingOutputFilesSurviveARejectedRun) {
  const TempDir dir;
  writeFile(dir.file("bad.json"), mutated([](json& j) { j["hub"]["mass"] = 0; }));
  writeFile(dir.file("out.csv"), "old csv");
  writeFile(dir.file("final.json"), "old final");
  const RunResult r = runBacksub({"simulate", dir.file("bad.json"), "--out", dir.file("out.csv"),
                                  "--final", dir.file("final.json")});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_EQ(readFile(dir.file("out.csv")), "old csv");
  EXPECT_EQ(readFile(dir.file("final.json")), "old final");
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"bad.json", "final.json", "out.csv"}));
}

// Command-line mistakes: exit 2, one line, nothing written.
struct UsageCase {
  std::string name;
  std::vector<std::string> args;  // "@GOOD@" is a valid scenario, "@DIR@/" the test directory
  std::string messagePart;
};

void PrintTo(const UsageCase& c, std::ostream* os) { *os << c.name; }

std::vector<UsageCase> usageCases() {
  return {
      {"NoCommand", {}, "missing command"},
      {"UnknownCommand", {"simulat", "@GOOD@"}, "unknown command 'simulat'"},
      {"UnknownOption", {"simulate", "@GOOD@", "--output", "@DIR@/out.csv"}, "unknown option '--output'"},
      {"UnknownShortOption", {"simulate", "-o", "@DIR@/out.csv"}, "unknown option '-o'"},
      {"BadMethod", {"simulate", "@GOOD@", "--method", "qr", "--out", "@DIR@/out.csv"}, "--method"},
      {"BadMethodDerivatives", {"derivatives", "@GOOD@", "--method", "cholesky"}, "--method"},
      {"EmptyMethod", {"simulate", "@GOOD@", "--method="}, "--method"},
      {"OutWithoutValue", {"simulate", "@GOOD@", "--out"}, "--out needs a value"},
      {"FinalWithoutValue", {"simulate", "@GOOD@", "--final"}, "--final needs a value"},
      {"MethodWithoutValue", {"derivatives", "@GOOD@", "--method"}, "--method needs a value"},
      {"DerivativesWithoutScenario", {"derivatives"}, "missing SCENARIO.json"},
      {"ValidateWithoutScenario", {"validate"}, "missing SCENARIO.json"},
      {"TwoScenarios", {"simulate", "@GOOD@", "@GOOD@", "--out", "@DIR@/out.csv"}, "unexpected argument"},
      {"ValidateTakesNoOut", {"validate", "@GOOD@", "--out", "@DIR@/out.csv"}, "unknown option '--out'"},
      {"DerivativesTakesNoFinal", {"derivatives", "@GOOD@", "--final", "@DIR@/f.json"},
       "unknown option '--final'"},
      {"JsonTakesNoValue", {"simulate", "@GOOD@", "--json=yes"}, "--json takes no value"},
      {"OutAndFinalSameFile", {"simulate", "@GOOD@", "--out", "@DIR@/x", "--final", "@DIR@/./x"},
       "same file"},
      {"OutIsADirectory", {"simulate", "@GOOD@", "--out", "@DIR@/"}, "is a directory"},
      {"OutOverwritesScenario", {"simulate", "@GOOD@", "--out", "@GOOD@"}, "overwrite the scenario"},
      {"OutIsDash", {"simulate", "@GOOD@", "--out", "-"}, "--out does not take '-'"},
      {"FinalIsDash", {"simulate", "@GOOD@", "--final=-"}, "--final does not take '-'"},
      {"OutTwice", {"simulate", "@GOOD@", "--out", "@DIR@/a", "--out=@DIR@/b"}, "--out given twice"},
      {"MethodTwice", {"derivatives", "@GOOD@", "--method", "lu", "--method", "ldlt"},
       "--method given twice"},
      {"JsonTwice", {"simulate", "@GOOD@", "--json", "--json"}, "--json given twice"},
      {"BadSimd", {"simulate", "@GOOD@", "--simd", "neon", "--out", "@DIR@/out.csv"},
       "--simd: must be scalar, sse2, avx2 or avx512, is 'neon'"},
      {"BadSimdDerivatives", {"derivatives", "@GOOD@", "--simd", "avx"}, "--simd: must be scalar, sse2, avx2 or avx512"},
      {"ValidateTakesNoSimd", {"validate", "@GOOD@", "--simd", "sse2"}, "unknown option '--simd'"},
  };
}

class Usage : public ::testing::TestWithParam<UsageCase> {};

TEST_P(Usage, Exits2WithOneLineAndWritesNothing) {
  const TempDir dir;
  const std::string good = dir.file("good.json");
  writeFile(good, goodScenario().dump(2));
  std::vector<std::string> args;
  for (std::string a : GetParam().args) {
    if (a == "@GOOD@") a = good;
    if (const std::size_t at = a.find("@DIR@"); at != std::string::npos) a.replace(at, 5, dir.path());
    args.push_back(a);
  }
  const RunResult r = runBacksub(args);
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.rfind("backsub: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(GetParam().messagePart), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"good.json"});
}

INSTANTIATE_TEST_SUITE_P(Spec5, Usage, ::testing::ValuesIn(usageCases()),
                         [](const ::testing::TestParamInfo<UsageCase>& info) { return info.param.name; });

}  // namespace
}  // namespace backsub::test
