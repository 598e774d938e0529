// Every scenarios/*.json, found at run time (no list to keep up to date): it validates, a short
// simulation of it runs, and `derivatives` reports each coordinate's second derivative as
// `<coordinate>_ddot` (docs/effector-types.md), for every effector in the file.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include <backsub/backsub.h>
#include <backsub/full_matrix.h>

#include "cli_runner.h"

namespace backsub::test {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

std::vector<std::string> scenarioFiles() {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(fs::path(BACKSUB_SOURCE_DIR) / "scenarios")) {
    if (e.is_regular_file() && e.path().extension() == ".json") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string nameOf(const std::string& path) { return fs::path(path).filename().string(); }

TEST(AllScenarios, TheDirectoryHoldsTheScenarioFiles) {
  const std::vector<std::string> files = scenarioFiles();
  std::vector<std::string> names;
  for (const auto& f : files) names.push_back(nameOf(f));
  EXPECT_NE(std::find(names.begin(), names.end(), "default.json"), names.end());
  EXPECT_GE(files.size(), 2u);
}

TEST(AllScenarios, EveryFileValidates) {
  for (const std::string& file : scenarioFiles()) {
    SCOPED_TRACE(nameOf(file));
    const RunResult r = runBacksub({"validate", file});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(r.out, "ok\n");
    EXPECT_EQ(r.err, "");
  }
}

// The file's own settings, with the duration cut to a few steps (a few output intervals for rkf45).
TEST(AllScenarios, EveryFileSimulatesBriefly) {
  for (const std::string& file : scenarioFiles()) {
    SCOPED_TRACE(nameOf(file));
    json s = json::parse(readFile(file));
    json& sim = s["simulation"];  // created if the file omits it (defaults then)
    const double dt = sim.contains("dt") ? sim["dt"].get<double>() : 0.001;
    const double duration = sim.contains("duration") ? sim["duration"].get<double>() : 5 * dt;
    const double shortDuration = std::min(duration, 5 * dt);
    sim["duration"] = shortDuration;
    const TempDir dir;
    writeFile(dir.file("short.json"), s.dump());
    const RunResult r = runBacksub({"simulate", dir.file("short.json"), "--json"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(r.err, "");
    const json j = json::parse(r.out);
    EXPECT_DOUBLE_EQ(j["final_time"].get<double>(), shortDuration);
    if (shortDuration > 0) {
      EXPECT_GT(j["steps"].get<long>(), 0);
    }
    EXPECT_TRUE(std::isfinite(j["energy"]["final"].get<double>()));
    for (const json& h : j["angular_momentum_N"]["final"]) EXPECT_TRUE(std::isfinite(h.get<double>()));
  }
}

// A coordinate of a scenario entry is a field q that has a q_dot next to it.
std::set<std::string> coordinatesInEntry(const json& entry) {
  std::set<std::string> coords;
  for (const auto& item : entry.items()) {
    if (entry.contains(item.key() + "_dot")) coords.insert(item.key());
  }
  return coords;
}

TEST(AllScenarios, DerivativesNameEveryCoordinateDdot) {
  for (const std::string& file : scenarioFiles()) {
    SCOPED_TRACE(nameOf(file));
    const json s = json::parse(readFile(file));
    const RunResult r = runBacksub({"derivatives", file});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(r.err, "");
    const json j = json::parse(r.out);
    ASSERT_TRUE(j.is_object());
    EXPECT_EQ(j.size(), 1u + gen::EffectorTypes::size);  // the hub and one list per type
    for (const char* v : {"rDDot_BN_N", "omegaDot_BN_B"}) {
      ASSERT_EQ(j["hub"][v].size(), 3u) << v;
      for (const json& x : j["hub"][v]) EXPECT_TRUE(std::isfinite(x.get<double>())) << v;
    }
    forEachEffectorType([&](auto tag) {
      using E = typename decltype(tag)::Effector;
      const std::string list = E::kListName;
      SCOPED_TRACE(list);
      const std::set<std::string> registryCoords(E::kCoordNames.begin(), E::kCoordNames.end());
      const std::size_t count = s.contains(list) ? s[list].size() : 0;
      ASSERT_TRUE(j.contains(list));
      ASSERT_TRUE(j[list].is_array());
      ASSERT_EQ(j[list].size(), count);
      for (std::size_t i = 0; i < count; ++i) {
        // The file's coordinates are the type's (so the loader read the right fields) ...
        const std::set<std::string> coords = coordinatesInEntry(s[list][i]);
        EXPECT_EQ(coords, registryCoords) << list << "[" << i << "]";
        // ... and derivatives names exactly their second derivatives.
        std::set<std::string> expected, reported;
        for (const auto& c : coords) expected.insert(c + "_ddot");
        for (const auto& item : j[list][i].items()) {
          reported.insert(item.key());
          EXPECT_TRUE(item.value().is_number() && std::isfinite(item.value().get<double>()))
              << list << "[" << i << "]." << item.key();
        }
        EXPECT_EQ(reported, expected) << list << "[" << i << "]";
      }
    });
  }
}

}  // namespace
}  // namespace backsub::test
