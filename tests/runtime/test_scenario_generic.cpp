// The loader's rules derived from the generated types alone: for every type in gen::EffectorTypes
// (and the hub), every parameter and coordinate is required, every rule is enforced, and values
// land in the right Params member. A newly generated type is covered without editing this file.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <type_traits>

#include <backsub/scenario.h>

namespace backsub {
namespace {

using gen::ParamRule;
using nlohmann::json;

template <typename V>
json validValue(ParamRule rule) {
  if constexpr (std::is_same_v<V, double>) {
    return rule == ParamRule::kNonNegative ? 0.5 : 1.5;
  } else if constexpr (std::is_same_v<V, Vec3>) {
    return rule == ParamRule::kUnitVector ? json{0.0, 0.6, 0.8} : json{0.1, 0.2, 0.3};
  } else {
    if (rule == ParamRule::kRotation) return json{{0, 1, 0}, {-1, 0, 0}, {0, 0, 1}};
    if (rule == ParamRule::kInertia) return json{{3, 0.1, 0}, {0.1, 4, 0}, {0, 0, 5}};
    return json{{1, 2, 3}, {4, 5, 6}, {7, 8, 9}};
  }
}

// A value of the right shape that breaks the rule (null for kAny, which only needs a number).
template <typename V>
json invalidValue(ParamRule rule) {
  switch (rule) {
    case ParamRule::kPositive: return 0.0;
    case ParamRule::kNonNegative: return -1.0;
    case ParamRule::kUnitVector: return json{0, 0, 2};
    case ParamRule::kRotation: return json{{1, 0, 0}, {0, 1, 0}, {0, 0, -1}};
    case ParamRule::kInertia: return json{{1, 0, 0}, {0, 1, 0}, {0, 0, 3}};
    case ParamRule::kAny: break;
  }
  return nullptr;
}

template <typename Type>
json validObject() {
  json j = json::object();
  typename Type::Params p;
  Type::visitParams(p, [&](const char* name, ParamRule rule, auto& member) {
    j[name] = validValue<std::decay_t<decltype(member)>>(rule);
  });
  for (const char* coord : Type::kCoordNames) {
    j[coord] = 0.125;
    j[std::string(coord) + "_dot"] = -0.25;
  }
  return j;
}

json baseScenario() {
  json s;
  s["hub"] = validObject<gen::Hub<double>>();
  for (const char* f : {"r_BN_N", "v_BN_N", "sigma_BN", "omega_BN_B"}) s["hub"][f] = {0.0, 0.0, 0.1};
  return s;
}

std::string errorOf(const json& s) {
  try {
    parseScenario(s.dump());
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

// Checks every field of the object at j[key] (or j[key][0] for lists) named by visitParams.
template <typename Type>
void checkEveryField(const json& valid, const std::function<json&(json&)>& at, const std::string& path) {
  typename Type::Params p;
  std::vector<std::string> names;
  Type::visitParams(p, [&](const char* name, ParamRule rule, auto& member) {
    names.push_back(name);
    using V = std::decay_t<decltype(member)>;
    const std::string field = path + "." + name;
    json bad = valid;
    at(bad)[name] = "not a number";
    EXPECT_EQ(errorOf(bad).rfind(field + ": ", 0), 0u) << errorOf(bad);
    if (const json broken = invalidValue<V>(rule); !broken.is_null()) {
      bad = valid;
      at(bad)[name] = broken;
      EXPECT_EQ(errorOf(bad).rfind(field + ": ", 0), 0u) << field << ": " << errorOf(bad);
    }
  });
  for (const char* coord : Type::kCoordNames) {
    names.push_back(coord);
    names.push_back(std::string(coord) + "_dot");
  }
  for (const std::string& name : names) {
    json bad = valid;
    at(bad).erase(name);
    EXPECT_EQ(errorOf(bad), path + "." + name + ": missing field");
  }
  json bad = valid;
  at(bad)["no_such_field"] = 1;
  EXPECT_EQ(errorOf(bad).rfind(path + ".no_such_field: unknown field", 0), 0u) << errorOf(bad);
}

TEST(GenericLoader, HubFieldsFollowTheGeneratedRules) {
  const json valid = baseScenario();
  EXPECT_EQ(errorOf(valid), "(accepted)");
  checkEveryField<gen::Hub<double>>(valid, [](json& j) -> json& { return j["hub"]; }, "hub");
}

TEST(GenericLoader, EveryGeneratedTypeIsReadValidatedAndWritten) {
  forEachEffectorType([](auto tag) {
    using Type = typename decltype(tag)::Effector;
    SCOPED_TRACE(Type::kTypeName);
    json valid = baseScenario();
    valid[Type::kListName] = {validObject<Type>(), validObject<Type>()};
    ASSERT_EQ(errorOf(valid), "(accepted)");

    const Scenario s = parseScenario(valid.dump());
    EXPECT_EQ(effectorCount(s, Type::kListName), 2u);
    s.forEachList([&](const auto& list) {
      using Entry = typename std::decay_t<decltype(list)>::value_type;
      if constexpr (std::is_same_v<typename Entry::Type, Type>) {
        const auto& e = list[1];
        Type::visitParams(e.params, [&](const char* name, ParamRule rule, const auto& member) {
          using V = std::decay_t<decltype(member)>;
          const json expected = validValue<V>(rule);
          if constexpr (std::is_same_v<V, double>) {
            EXPECT_EQ(member, expected.get<double>()) << name;
          } else if constexpr (std::is_same_v<V, Vec3>) {
            for (int i = 0; i < 3; ++i) EXPECT_EQ(member(i), expected[i].get<double>()) << name;
          } else {
            for (int r = 0; r < 3; ++r) {
              for (int c = 0; c < 3; ++c) EXPECT_EQ(member(r, c), expected[r][c].get<double>()) << name;
            }
          }
        });
        EXPECT_TRUE((e.q.array() == 0.125).all());
        EXPECT_TRUE((e.qDot.array() == -0.25).all());
      }
    });
    // The writer emits the same fields; reading its output gives the same text back.
    const std::string text = scenarioToJson(s);
    EXPECT_EQ(scenarioToJson(parseScenario(text)), text);
    EXPECT_EQ(json::parse(text)[Type::kListName], valid[Type::kListName]);

    const std::string path = std::string(Type::kListName) + "[1]";
    checkEveryField<Type>(valid, [](json& j) -> json& { return j[Type::kListName][1]; }, path);
  });
}

TEST(GenericLoader, EveryRegisteredListNameIsAccepted) {
  json valid = baseScenario();
  for (const char* name : effectorListNames()) valid[name] = json::array();
  EXPECT_EQ(errorOf(valid), "(accepted)");
  EXPECT_EQ(effectorListNames().size(), static_cast<std::size_t>(gen::EffectorTypes::size));
}

}  // namespace
}  // namespace backsub
