// docs/scenario-format.md documents every field of the scenario's own sections in one table per
// section. The tables must say what the schema declarations (visitHubStateFields,
// visitScenarioSections, the generated hub's visitParams) say: the same fields in the same order,
// shape, units, whether required (and the default a file gets), rule and meaning.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <backsub/scenario.h>

namespace backsub {
namespace {

using Row = std::vector<std::string>;  // field, shape, units, required, rule, meaning

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(' ');
  const auto e = s.find_last_not_of(' ');
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

// The rows of the table under each "### <section>" heading.
std::map<std::string, std::vector<Row>> documentedTables() {
  std::ifstream in(std::string(BACKSUB_SOURCE_DIR) + "/docs/scenario-format.md");
  EXPECT_TRUE(in) << "docs/scenario-format.md is missing";
  std::map<std::string, std::vector<Row>> tables;
  std::string line, section;
  int rowInTable = 0;
  while (std::getline(in, line)) {
    if (line.rfind("### ", 0) == 0) {
      section = trim(line.substr(4));
      rowInTable = 0;
    } else if (!section.empty() && line.rfind("| ", 0) == 0) {
      if (rowInTable++ < 2) continue;  // header and separator
      Row row;
      std::stringstream cells(line.substr(1));
      std::string cell;
      while (std::getline(cells, cell, '|')) row.push_back(trim(cell));
      tables[section].push_back(row);
    } else if (line.empty() && rowInTable > 0) {
      section.clear();
    }
  }
  return tables;
}

// The names a kName field takes, by its value's type.
std::string namesOf(IntegratorSettings::Kind) {
  return std::string("\"") + integratorName(IntegratorSettings::Kind::kRK4) + "\" or \"" +
         integratorName(IntegratorSettings::Kind::kRKF45) + "\"";
}
std::string namesOf(ControlSettings::Kind) {
  return std::string("\"") + controlTypeName(ControlSettings::Kind::kLinearStateFeedback) + "\" or \"" +
         controlTypeName(ControlSettings::Kind::kMrpPd) + "\"";
}
template <class T>
std::string namesOf(const T&) {
  return "?";
}

template <class Value>
std::string ruleName(const FieldSpec& spec, const Value& value) {
  if (spec.shape == FieldShape::kCount) return "integer >= 1";
  if (spec.shape == FieldShape::kName) return namesOf(value);
  if (spec.shape == FieldShape::kNameList || spec.shape == FieldShape::kText) return "-";
  switch (spec.rule) {
    case gen::ParamRule::kAny: return "any";
    case gen::ParamRule::kPositive: return "> 0";
    case gen::ParamRule::kNonNegative: return ">= 0";
    case gen::ParamRule::kUnitVector: return "unit vector";
    case gen::ParamRule::kRotation: return "rotation";
    case gen::ParamRule::kInertia: return "inertia";
  }
  return "?";
}

// Defaults as the page writes them.
std::string text(double v) { return formatRoundTrip(v); }
std::string text(int v) { return std::to_string(v); }
std::string text(const Vec3& v) { return "[" + text(v(0)) + ", " + text(v(1)) + ", " + text(v(2)) + "]"; }
std::string text(IntegratorSettings::Kind k) { return std::string("\"") + integratorName(k) + "\""; }
std::string text(ControlSettings::Kind k) { return std::string("\"") + controlTypeName(k) + "\""; }
std::string text(const std::vector<std::string>&) { return "none"; }
std::string text(const std::string&) { return "none"; }
std::string text(const Eigen::VectorXd&) { return "none"; }
std::string text(const Eigen::MatrixXd&) { return "none"; }

template <class Value>
Row declaredRow(const FieldSpec& spec, const Value& defaultValue) {
  return {spec.name, fieldShapeName(spec.shape), *spec.units ? spec.units : "-",
          spec.required ? "yes" : "no (default " + text(defaultValue) + ")", ruleName(spec, defaultValue), spec.doc};
}

void expectTable(const std::map<std::string, std::vector<Row>>& documented, const std::string& section,
                 const std::vector<Row>& declared) {
  const auto it = documented.find(section);
  ASSERT_NE(it, documented.end()) << "docs/scenario-format.md has no \"### " << section << "\" table";
  EXPECT_EQ(it->second, declared) << "the \"" << section << "\" table differs from the declarations";
}

TEST(ScenarioDocs, TablesMatchTheFieldDeclarations) {
  const auto documented = documentedTables();
  const Scenario defaults;
  std::vector<Row> hubState;
  visitHubStateFields(defaults.hubState, [&](const FieldSpec& spec, const Vec3& value, Eigen::Index) {
    hubState.push_back(declaredRow(spec, value));
  });
  expectTable(documented, "hub state", hubState);
  visitScenarioSections(defaults, [&](const SectionSpec& section, auto&& visit) {
    std::vector<Row> rows;
    visit([&](const FieldSpec& spec, const auto& value) { rows.push_back(declaredRow(spec, value)); });
    expectTable(documented, section.name, rows);
  });
}

FieldShape shapeOf(double) { return FieldShape::kNumber; }
FieldShape shapeOf(const Vec3&) { return FieldShape::kVector3; }
FieldShape shapeOf(const Mat3&) { return FieldShape::kMatrix3; }

// The hub's mass properties are generated parameters: their names, shapes and rules come from
// the hub model (units and meanings are the model file's, not checked here).
TEST(ScenarioDocs, HubTableListsTheGeneratedHubParameters) {
  const auto documented = documentedTables();
  ASSERT_TRUE(documented.count("hub"));
  std::vector<std::vector<std::string>> declared, onPage;
  const HubParams hub;
  gen::Hub<double>::visitParams(hub, [&](const char* name, gen::ParamRule rule, const auto& member) {
    const FieldShape shape = shapeOf(member);
    declared.push_back({name, fieldShapeName(shape), "yes", ruleName(FieldSpec{name, shape, rule, "", true, ""}, 0.0)});
  });
  for (const Row& row : documented.at("hub")) onPage.push_back({row[0], row[1], row[3], row[4]});
  EXPECT_EQ(onPage, declared);
}

}  // namespace
}  // namespace backsub
