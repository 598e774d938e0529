#pragma once
// GoogleTest value-parameterized cases: one per generated effector type plus one with every type,
// so that the test listing reads "Suite.Test/HingedRigidBody", ..., "Suite.Test/Mixed" and a new
// generated type gets its own cases without an edit. Use:
//   class MySuite : public ::testing::TestWithParam<EffectorCase> {};
//   BACKSUB_INSTANTIATE_EFFECTOR_CASES(MySuite);
//   TEST_P(MySuite, Something) { Model sc = randomSpacecraft(rng, GetParam().counts(3)); }

#include <gtest/gtest.h>

#include <cctype>
#include <ostream>
#include <string>
#include <vector>

#include "random_system.h"

namespace backsub::testsupport {

// "hinged_rigid_body" -> "HingedRigidBody".
inline std::string camelCase(const std::string& snake) {
  std::string out;
  bool upper = true;
  for (const char ch : snake) {
    if (ch == '_') {
      upper = true;
    } else {
      out += upper ? static_cast<char>(std::toupper(static_cast<unsigned char>(ch))) : ch;
      upper = false;
    }
  }
  return out;
}

struct EffectorCase {
  std::string name;                // "HingedRigidBody", ..., "Mixed"
  std::vector<std::string> types;  // kTypeName of every type the case uses

  // n of every type of the case.
  Counts counts(int n) const {
    Counts c;
    for (const auto& t : types) c[t] = n;
    return c;
  }
  // 0..maxCount of each type of the case, independently.
  Counts randomCounts(Rng& rng, int maxCount) const {
    Counts c;
    for (const auto& t : types) c[t] = std::uniform_int_distribution<int>(0, maxCount)(rng);
    return c;
  }
};

inline std::vector<EffectorCase> effectorCases() {
  std::vector<EffectorCase> cases;
  EffectorCase mixed{"Mixed", {}};
  forEachEffectorType([&](auto tag) {
    const std::string type = decltype(tag)::Effector::kTypeName;
    cases.push_back({camelCase(type), {type}});
    mixed.types.push_back(type);
  });
  cases.push_back(mixed);
  return cases;
}

inline void PrintTo(const EffectorCase& c, std::ostream* os) { *os << c.name; }

struct EffectorCaseName {
  std::string operator()(const ::testing::TestParamInfo<EffectorCase>& info) const {
    return info.param.name;
  }
};

}  // namespace backsub::testsupport

// No instantiation prefix: the case name is the last part of the test name.
#define BACKSUB_INSTANTIATE_EFFECTOR_CASES(suite)                                                  \
  INSTANTIATE_TEST_SUITE_P(, suite, ::testing::ValuesIn(::backsub::testsupport::effectorCases()), \
                           ::backsub::testsupport::EffectorCaseName())
