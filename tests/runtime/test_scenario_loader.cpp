// The scenario loader in process: the example of the outside specification, defaults, accepted edge cases, exact messages,
// and write/read round trips.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include <backsub/scenario.h>

#include "test_scenarios.h"

namespace backsub {
namespace {

using nlohmann::json;

// Verbatim from docs/scenario-format.md.
constexpr const char* kSpecExample = R"({
  "hub": {
    "mass": 750.0, "r_BcB_B": [0, 0, 0], "I_Bc_B": [[900, 0, 0], [0, 800, 0], [0, 0, 600]],
    "r_BN_N": [0, 0, 0], "v_BN_N": [0, 0, 0], "sigma_BN": [0, 0, 0], "omega_BN_B": [0.1, -0.1, 0.1]
  },
  "hinged_rigid_bodies": [
    {"mass": 100.0, "I_Sc_S": [[100, 0, 0], [0, 50, 0], [0, 0, 50]], "d": 1.5, "k": 100.0, "c": 0.0,
     "r_HB_B": [0.5, 0, 1], "dcm_HB": [[-1, 0, 0], [0, -1, 0], [0, 0, 1]], "theta": 0.0873, "theta_dot": 0.0}
  ],
  "linear_spring_mass_dampers": [
    {"mass": 10.0, "k": 100.0, "c": 0.0, "r_PB_B": [0.1, 0, -0.1],
     "p_hat_B": [0.57735026919, 0.57735026919, 0.57735026919], "rho": 0.05, "rho_dot": 0.0}
  ],
  "external": {"force_B": [0, 0, 0], "torque_B": [0, 0, 0]},
  "gravity": {"mu": 3.986004415e14},
  "simulation": {"integrator": "rk4", "dt": 0.001, "duration": 2.5, "output_every": 10}
})";

std::string errorOf(const std::string& text) {
  try {
    parseScenario(text, "test.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string mutated(void (*m)(json&)) {
  json j = test::goodScenario();
  m(j);
  return j.dump();
}

TEST(Loader, ReadsTheSpecExample) {
  const Scenario s = parseScenario(kSpecExample);
  EXPECT_EQ(s.hub.mass, 750.0);
  EXPECT_EQ(s.hub.I_Bc_B(1, 1), 800.0);
  EXPECT_EQ(s.hubState.omega_BN_B, Vec3(0.1, -0.1, 0.1));
  const auto& panels = s.list<gen::HingedRigidBody>();
  ASSERT_EQ(panels.size(), 1u);
  EXPECT_EQ(panels[0].params.d, 1.5);
  EXPECT_EQ(panels[0].params.dcm_HB(0, 0), -1.0);
  EXPECT_EQ(panels[0].params.r_HB_B, Vec3(0.5, 0, 1));
  EXPECT_EQ(panels[0].q(0), 0.0873);
  const auto& slosh = s.list<gen::LinearSpringMassDamper>();
  ASSERT_EQ(slosh.size(), 1u);
  EXPECT_EQ(slosh[0].params.p_hat_B(2), 0.57735026919);
  EXPECT_EQ(slosh[0].q(0), 0.05);
  EXPECT_EQ(s.mu, 3.986004415e14);
  EXPECT_EQ(s.simulation.integrator.kind, IntegratorSettings::Kind::kRK4);
  EXPECT_EQ(s.simulation.integrator.dt, 0.001);
  EXPECT_EQ(s.simulation.duration, 2.5);
  EXPECT_EQ(s.simulation.outputEvery, 10);
}

TEST(Loader, OptionalSectionsDefault) {
  const Scenario s = parseScenario(R"({"hub": {"mass": 1, "r_BcB_B": [0, 0, 0],
      "I_Bc_B": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "r_BN_N": [0, 0, 0], "v_BN_N": [0, 0, 0],
      "sigma_BN": [0, 0, 0], "omega_BN_B": [0, 0, 0]}})");
  EXPECT_TRUE(s.list<gen::HingedRigidBody>().empty());
  EXPECT_TRUE(s.list<gen::LinearSpringMassDamper>().empty());
  EXPECT_EQ(s.force_B, Vec3::Zero());
  EXPECT_EQ(s.mu, 0.0);
  const SimulationSettings defaults;
  EXPECT_EQ(s.simulation.integrator.dt, defaults.integrator.dt);
  EXPECT_EQ(s.simulation.duration, defaults.duration);
  EXPECT_EQ(s.simulation.outputEvery, 1);
}

TEST(Loader, PartialExternalAndSimulationKeepDefaults) {
  json j = test::goodScenario();
  j["external"] = {{"torque_B", {1, 2, 3}}};
  j["simulation"] = {{"dt", 0.5}, {"duration", 2}};
  const Scenario s = parseScenario(j.dump());
  EXPECT_EQ(s.force_B, Vec3::Zero());
  EXPECT_EQ(s.torque_B, Vec3(1, 2, 3));
  EXPECT_EQ(s.simulation.integrator.kind, IntegratorSettings::Kind::kRK4);
  EXPECT_EQ(s.simulation.outputEvery, 1);
}

TEST(Loader, AcceptsBoundaryValues) {
  // Within the documented 1e-9: a nearly unit p_hat and a nearly orthonormal dcm; a flat plate's
  // inertia on the triangle bound; zero springs, dampers and duration; integral output_every.
  json j = test::goodScenario();
  j["linear_spring_mass_dampers"][0]["p_hat_B"] = {0, 0, 1 + 5e-10};
  j["hinged_rigid_bodies"][0]["dcm_HB"] = {{1, 0, 0}, {0, 1, 2e-10}, {0, -2e-10, 1}};
  j["hinged_rigid_bodies"][1]["I_Sc_S"] = {{10, 0, 0}, {0, 30, 0}, {0, 0, 40}};
  j["hinged_rigid_bodies"][1]["k"] = 0;
  j["linear_spring_mass_dampers"][1]["c"] = 0;
  j["simulation"]["duration"] = 0;
  j["simulation"]["output_every"] = 3.0;
  j["gravity"]["mu"] = 0;
  const Scenario s = parseScenario(j.dump());
  EXPECT_EQ(s.simulation.outputEvery, 3);
  EXPECT_EQ(s.mu, 0.0);
}

TEST(Loader, MessagesNameThePathAndTheReason) {
  EXPECT_EQ(errorOf(mutated([](json& j) { j["hub"]["mass"] = 0; })), "hub.mass: must be > 0, is 0");
  EXPECT_EQ(errorOf(mutated([](json& j) { j["hub"].erase("mass"); })), "hub.mass: missing field");
  EXPECT_EQ(errorOf(mutated([](json& j) { j["simulation"]["dt"] = -1; })), "simulation.dt: must be > 0, is -1");
  EXPECT_EQ(errorOf(mutated([](json& j) { j["hinged_rigid_bodies"][1]["k"] = -2; })),
            "hinged_rigid_bodies[1].k: must be >= 0, is -2");
  EXPECT_EQ(errorOf(mutated([](json& j) { j["simulation"]["duration"] = -1; })),
            "simulation.duration: must be >= 0, is -1");
  const std::string dcm = errorOf(mutated([](json& j) {
    j["hinged_rigid_bodies"][1]["dcm_HB"] = {{1, 0, 0}, {0, 1, 0}, {0, 0, -1}};
  }));
  EXPECT_EQ(dcm.rfind("hinged_rigid_bodies[1].dcm_HB: not orthonormal with determinant +1", 0), 0u) << dcm;
  const std::string unit = errorOf(mutated([](json& j) {
    j["linear_spring_mass_dampers"][0]["p_hat_B"] = {1, 1, 0};
  }));
  EXPECT_EQ(unit.rfind("linear_spring_mass_dampers[0].p_hat_B: not a unit vector", 0), 0u) << unit;
  const std::string unknown = errorOf(mutated([](json& j) { j["hub"]["masss"] = 1; }));
  EXPECT_EQ(unknown.rfind("hub.masss: unknown field (expected one of: mass, r_BcB_B, I_Bc_B, ", 0), 0u)
      << unknown;
  EXPECT_EQ(errorOf(mutated([](json& j) { j["hub"]["r_BN_N"] = {1, 2}; })),
            "hub.r_BN_N: must be an array of 3 numbers");
  EXPECT_EQ(errorOf(mutated([](json& j) { j["hub"]["r_BN_N"][2] = "x"; })),
            "hub.r_BN_N: element [2] must be a number, not a string");
}

TEST(Loader, NonFiniteLiteralsAreReportedWithTheirPath) {
  std::string text = mutated([](json& j) { j["hub"]["omega_BN_B"][1] = "@"; });
  text.replace(text.find("\"@\""), 3, "NaN");
  EXPECT_EQ(errorOf(text), "hub.omega_BN_B: element [1] must be a finite number");
  text = mutated([](json& j) { j["simulation"]["dt"] = "@"; });
  text.replace(text.find("\"@\""), 3, "1e400");
  EXPECT_EQ(errorOf(text), "simulation.dt: must be a finite number");
  // A string that merely contains the words stays a string.
  text = mutated([](json& j) { j["simulation"]["integrator"] = "NaN Infinity 1e999"; });
  EXPECT_EQ(errorOf(text).rfind("simulation.integrator: unknown integrator \"NaN Infinity 1e999\"", 0), 0u);
}

TEST(Loader, DuplicateKeysAreRejected) {
  std::string text = mutated([](json& j) { j["hinged_rigid_bodies"][1]["d"] = "@"; });
  text.replace(text.find("\"@\""), 3, "1.2, \"d\": 1.3");
  EXPECT_EQ(errorOf(text), "hinged_rigid_bodies[1].d: duplicate field");
}

TEST(Loader, DocumentErrorsNameTheSource) {
  EXPECT_EQ(errorOf(""), "test.json: empty scenario file");
  EXPECT_EQ(errorOf("[]"), "test.json: a scenario must be a JSON object, not an array");
  const std::string parse = errorOf("{\n  \"hub\": {\n}");
  EXPECT_EQ(parse.rfind("test.json: invalid JSON: parse error at line 3", 0), 0u) << parse;
  EXPECT_EQ(parse.find('\n'), std::string::npos);
  try {
    loadScenario("/nonexistent/backsub.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/backsub.json: cannot open scenario file", 0), 0u);
  }
}

TEST(Writer, WrittenScenariosReadBackExactly) {
  json j = test::goodScenario();
  j["hub"]["omega_BN_B"] = {0.1 + 0.2, 1.0 / 3.0, -1e-300};
  j["hinged_rigid_bodies"][0]["theta"] = std::nextafter(0.0873, 1.0);
  j["simulation"] = {{"integrator", "rkf45"}, {"dt", 0.1}, {"duration", 3}, {"output_every", 7},
                     {"rel_tol", 1e-9}, {"abs_tol", 1e-11}};
  const Scenario a = parseScenario(j.dump());
  const std::string text = scenarioToJson(a);
  const Scenario b = parseScenario(text);
  EXPECT_EQ(scenarioToJson(b), text);
  EXPECT_EQ(b.hubState.omega_BN_B, a.hubState.omega_BN_B);
  EXPECT_EQ(b.list<gen::HingedRigidBody>()[0].q, a.list<gen::HingedRigidBody>()[0].q);
  EXPECT_EQ(b.list<gen::LinearSpringMassDamper>()[1].params.p_hat_B,
            a.list<gen::LinearSpringMassDamper>()[1].params.p_hat_B);
  EXPECT_EQ(b.simulation.integrator.kind, IntegratorSettings::Kind::kRKF45);
  EXPECT_EQ(b.simulation.integrator.absTol, 1e-11);
  EXPECT_EQ(b.simulation.outputEvery, 7);
  EXPECT_EQ(b.mu, a.mu);
}

TEST(Writer, GravityOffIsOmittedAndNumbersAreShortest) {
  json j = test::goodScenario();
  j.erase("gravity");
  const std::string text = scenarioToJson(parseScenario(j.dump()));
  EXPECT_EQ(text.find("gravity"), std::string::npos);
  EXPECT_NE(text.find("\"mass\": 750,"), std::string::npos) << text;
  EXPECT_EQ(formatRoundTrip(0.1), "0.1");
  EXPECT_EQ(format17(0.1), "0.10000000000000001");
  EXPECT_EQ(std::stod(formatRoundTrip(1.0 / 3.0)), 1.0 / 3.0);
}

TEST(Loader, ShippedDefaultScenarioHasTenOfEach) {
  const Scenario s = loadScenario(BACKSUB_SOURCE_DIR "/scenarios/default.json");
  EXPECT_EQ(s.list<gen::HingedRigidBody>().size(), 10u);
  EXPECT_EQ(s.list<gen::LinearSpringMassDamper>().size(), 10u);
  EXPECT_EQ(s.hub.mass, 750.0);
  EXPECT_EQ(s.simulation.integrator.dt, 0.01);
  EXPECT_EQ(s.simulation.duration, 100.0);
  EXPECT_NE(s.hubState.omega_BN_B, Vec3::Zero());
  for (const auto& p : s.list<gen::HingedRigidBody>()) EXPECT_EQ(p.params.c, 0.0);
  for (const auto& p : s.list<gen::LinearSpringMassDamper>()) EXPECT_EQ(p.params.c, 0.0);
}

TEST(Validate, ChecksScenariosBuiltInCode) {
  Scenario s = parseScenario(test::goodScenario().dump());
  EXPECT_NO_THROW(validateScenario(s));
  s.list<gen::LinearSpringMassDamper>()[1].params.p_hat_B = Vec3(2, 0, 0);
  try {
    validateScenario(s);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("linear_spring_mass_dampers[1].p_hat_B: ", 0), 0u) << e.what();
  }
  s = parseScenario(test::goodScenario().dump());
  s.simulation.outputEvery = 0;
  EXPECT_THROW(validateScenario(s), InputError);
  s = parseScenario(test::goodScenario().dump());
  s.hubState.sigma_BN(0) = NAN;
  EXPECT_THROW(validateScenario(s), InputError);
}

// Negative zero used to be written as "-0", which the JSON parser reads as the integer +0.
TEST(Writer, NegativeZeroReadsBackAsNegativeZero) {
  Scenario s = parseScenario(test::goodScenario().dump());
  s.hubState.omega_BN_B = Vec3(-0.0, 0.0, -0.0);
  s.force_B = Vec3(0.0, -0.0, 1.0);
  const Scenario back = parseScenario(scenarioToJson(s));
  EXPECT_TRUE(std::signbit(back.hubState.omega_BN_B(0)));
  EXPECT_FALSE(std::signbit(back.hubState.omega_BN_B(1)));
  EXPECT_TRUE(std::signbit(back.hubState.omega_BN_B(2)));
  EXPECT_TRUE(std::signbit(back.force_B(1)));
  // Hand-written "-0" and "-0.0" too, but not a "-0" inside a string.
  json j = test::goodScenario();
  std::string text = j.dump();
  const std::string from = "\"omega_BN_B\":[0.1,-0.1,0.1]";
  ASSERT_NE(text.find(from), std::string::npos) << text;
  text.replace(text.find(from), from.size(), "\"omega_BN_B\":[-0,-0.0,0]");
  const Scenario hand = parseScenario(text);
  EXPECT_TRUE(std::signbit(hand.hubState.omega_BN_B(0)));
  EXPECT_TRUE(std::signbit(hand.hubState.omega_BN_B(1)));
  EXPECT_FALSE(std::signbit(hand.hubState.omega_BN_B(2)));
  j["simulation"]["integrator"] = "-0";
  EXPECT_NE(errorOf(j.dump()).find("unknown integrator \"-0\""), std::string::npos);
}

// A NUL byte used to end parsing silently, so whatever followed it was ignored.
TEST(Limits, NulBytesAreRefusedWithTheirOffset) {
  std::string text = test::goodScenario().dump();
  const std::size_t at = text.size();
  text += std::string("\0{\"junk\": 1}", 12);
  EXPECT_EQ(errorOf(text), "test.json: contains a NUL byte at offset " + std::to_string(at) +
                               " (not a JSON text file)");
  std::istringstream in(text);
  try {
    readScenarioText(in, "in");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("NUL byte at offset " + std::to_string(at)),
              std::string::npos);
  }
}

// /dev/zero and /dev/urandom used to be read until bad_alloc.
TEST(Limits, EndlessDevicesAreRefusedAtOnce) {
  for (const char* device : {"/dev/zero", "/dev/urandom"}) {
    try {
      loadScenario(device);
      ADD_FAILURE() << device;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(std::string(device) + ": contains a NUL byte", 0), 0u)
          << e.what();
    }
  }
}

TEST(Limits, TextLongerThanTheLimitIsRefused) {
  const std::string text = test::goodScenario().dump();
  std::istringstream exact(text);
  EXPECT_EQ(readScenarioText(exact, "in", text.size()), text);
  std::istringstream longer(text);
  try {
    readScenarioText(longer, "in", text.size() - 1);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("in: is larger than the limit of " +
                                              std::to_string(text.size() - 1) + " bytes", 0),
              0u)
        << e.what();
  }
}

// Deep nesting used to take minutes and gigabytes before the first field was even read.
TEST(Limits, NestingIsBoundedWhileParsing) {
  const std::size_t depth = 10'000'000;
  const std::string deep = std::string(depth, '[') + std::string(depth, ']');
  std::string path;
  for (std::size_t i = 0; i < kMaxScenarioDepth; ++i) path += "[0]";
  EXPECT_EQ(errorOf(deep), "test.json: " + path + ": nests objects and arrays more than 16 deep");
  // Exactly the limit is a shape error, not a nesting one.
  const std::string atLimit = std::string(kMaxScenarioDepth, '[') + std::string(kMaxScenarioDepth, ']');
  EXPECT_EQ(errorOf(atLimit).find("nests"), std::string::npos) << errorOf(atLimit);
  json j = test::goodScenario();
  j["hub"]["mass"] = json::parse(std::string(20, '[') + "1" + std::string(20, ']'));
  EXPECT_EQ(errorOf(j.dump()), "hub.mass[0][0][0][0][0][0][0][0][0][0][0][0][0][0]: "
                               "nests objects and arrays more than 16 deep")
      << errorOf(j.dump());
}

// ceil(duration / dt) beyond what one run may take used to become "0 steps" and success.
TEST(Limits, StepCountBeyondTheCapIsRefusedByTheLoader) {
  json j = test::goodScenario();
  j["simulation"]["duration"] = 1e19;
  j["simulation"]["dt"] = 1;
  EXPECT_EQ(errorOf(j.dump()).rfind("simulation.duration: duration / simulation.dt = 1e+19 / 1", 0),
            0u)
      << errorOf(j.dump());
  j["simulation"]["duration"] = 10;
  j["simulation"]["dt"] = 5e-324;
  EXPECT_EQ(errorOf(j.dump()).rfind("simulation.duration: ", 0), 0u) << errorOf(j.dump());
}

}  // namespace
}  // namespace backsub
