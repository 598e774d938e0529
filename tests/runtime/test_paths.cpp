// Scenario paths (backsub/paths.h, detail/overrides.h): one spelling, parsed and printed, and the
// names derived from them.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include <backsub/detail/overrides.h>
#include <backsub/errors.h>
#include <backsub/model.h>
#include <backsub/paths.h>
#include <backsub/scenario.h>

#include "test_scenarios.h"

namespace backsub {
namespace {

TEST(Paths, ParseAndPrintAreInverse) {
  for (const char* p : {"hub.mass", "hub.omega_BN_B[1]", "hinged_rigid_bodies[0].k", "control.K[2][5]",
                        "gravity.mu", "x", "a[10].b[0][3].c"}) {
    EXPECT_EQ(pathString(parsePath(p, "t")), p);
  }
  const std::vector<PathStep> steps = parsePath("hinged_rigid_bodies[*].dcm_HB", "t", true);
  ASSERT_EQ(steps.size(), 3u);
  EXPECT_EQ(steps[1].kind, PathStep::Kind::kEveryIndex);
  EXPECT_EQ(pathString(steps), "hinged_rigid_bodies[*].dcm_HB");
}

TEST(Paths, AnythingElseIsRefusedNamingThePath) {
  for (const char* bad : {"", ".", "hub.", ".hub", "hub..mass", "hub[", "hub[]", "hub[x]", "hub[-1]", "hub[01]",
                          "hub[0]x", "hub]", "hub[*]"}) {
    try {
      parsePath(bad, "where");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), std::string("where: '") + bad + "' is not a field path like hinged_rigid_bodies[0].k");
    }
  }
}

TEST(Paths, AnIndexPastWhatSizeTHoldsIsAPathToNoElement) {
  const std::vector<PathStep> steps = parsePath("a[99999999999999999999].k", "t");
  ASSERT_EQ(steps.size(), 3u);
  EXPECT_EQ(steps[1].index, std::numeric_limits<std::size_t>::max());
  const nlohmann::json doc = nlohmann::json::parse(R"({"a": [{"k": 1}]})");
  EXPECT_THROW(detail::applyOverrides(doc, {{"a[99999999999999999999].k", 2}}, "t"), InputError);
}

TEST(Paths, EntryPathsAreInCOrder) {
  EXPECT_EQ(entryPaths("hub.mass", {}), std::vector<std::string>{"hub.mass"});
  EXPECT_EQ(entryPaths("c.K", {2, 2}), (std::vector<std::string>{"c.K[0][0]", "c.K[0][1]", "c.K[1][0]", "c.K[1][1]"}));
}

TEST(Paths, TheCsvColumnsAndInputNamesAreDerivedFromThePaths) {
  const Model model = buildModel(parseScenario(test::goodScenario().dump(), "good"));
  const std::vector<std::string> paths = statePaths(model.layout());
  const std::vector<std::string> names = model.layout().stateNames();
  ASSERT_EQ(paths.size(), names.size());
  EXPECT_EQ(paths[6], "hub.sigma_BN[0]");
  EXPECT_EQ(names[6], "sigma_BN_0");
  const auto at = std::find(paths.begin(), paths.end(), "hinged_rigid_bodies[1].theta_dot");
  ASSERT_NE(at, paths.end());
  EXPECT_EQ(names[static_cast<std::size_t>(at - paths.begin())], "hinged_rigid_bodies_1_theta_dot");
  for (const std::string& p : paths) parsePath(p, "statePaths");  // every one a path
  const std::vector<std::string> inputs = inputPaths(model.inputs());
  EXPECT_EQ(inputs[0], "external.force_B[0]");
  EXPECT_EQ(model.inputs().names()[0], "force_B[0]");
  EXPECT_EQ(inputName("spinning_bodies[0].motor_torque"), "spinning_bodies[0].motor_torque");
  EXPECT_EQ(parameterPaths(model).back(), "gravity.mu");
}

TEST(Paths, EveryIndexExpandsOverTheDocument) {
  const nlohmann::json doc = nlohmann::json::parse(R"({"a": [{"k": 1}, {"k": 2}], "m": [[1, 2], [3, 4], [5, 6]], "s": 1})");
  EXPECT_EQ(detail::expandPath(doc, "a[*].k", "w"), (std::vector<std::string>{"a[0].k", "a[1].k"}));
  EXPECT_EQ(detail::expandPath(doc, "m[*][*]", "w").size(), 6u);
  EXPECT_EQ(detail::expandPath(doc, "m[2][*]", "w"), (std::vector<std::string>{"m[2][0]", "m[2][1]"}));
  EXPECT_EQ(detail::expandPath(doc, "x.y", "w"), std::vector<std::string>{"x.y"});  // checked by the caller
  EXPECT_THROW(detail::expandPath(doc, "x[*]", "w"), InputError);
  try {
    detail::expandPath(doc, "s[*]", "w");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "w: 's[*]': s is not a list");
  }
  const auto flat = detail::flattenNumbers(doc["m"], "m");
  ASSERT_EQ(flat.size(), 6u);
  EXPECT_EQ(flat[1].first, "m[0][1]");
  EXPECT_EQ(flat[1].second, 2);
}

}  // namespace
}  // namespace backsub
