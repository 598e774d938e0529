// Parameter validation, state layout, workspaces.
#include <gtest/gtest.h>

#include <backsub/errors.h>
#include <backsub/mrp.h>
#include <backsub/backsub.h>
#include <backsub/full_matrix.h>

#include <cmath>
#include <functional>
#include <string>
#include <type_traits>
#include <vector>

#include "effector_cases.h"
#include "random_system.h"

namespace backsub {
namespace {

using namespace testsupport;

// A value that breaks `rule`, of the parameter's own type.
template <class V>
V violating(gen::ParamRule rule, const V& valid) {
  using gen::ParamRule;
  if constexpr (std::is_same_v<V, double>) {
    return rule == ParamRule::kPositive ? 0.0 : rule == ParamRule::kNonNegative ? -1e-3 : NAN;
  } else if constexpr (std::is_same_v<V, Vec3>) {
    return rule == ParamRule::kUnitVector ? Vec3(1.01 * valid) : Vec3(valid + Vec3(NAN, 0, 0));
  } else {
    if (rule == ParamRule::kRotation) return Mat3(-valid);  // determinant -1
    if (rule == ParamRule::kInertia) return Mat3(Vec3(1, 1, 2.5).asDiagonal());  // triangle
    V bad = valid;
    bad(1, 2) = INFINITY;
    return bad;
  }
}

class EffectorValidation : public ::testing::TestWithParam<EffectorCase> {};
BACKSUB_INSTANTIATE_EFFECTOR_CASES(EffectorValidation);

// Every parameter of every type, broken in turn, is rejected with "<list>[i].<name>: ...".
TEST_P(EffectorValidation, EveryBrokenParameterIsRejectedByName) {
  Rng rng(1);
  Model sc(plausibleHubParams());
  int checked = 0;
  forEachEffectorType([&](auto tag) {
    using E = typename decltype(tag)::Effector;
    const auto counts = GetParam().counts(1);
    if (counts.count(E::kTypeName) == 0) return;
    sc.add(tag, randomParams<E>(rng));  // index 0 is valid
    const auto valid = randomParams<E>(rng);
    int field = 0;
    E::visitParams(valid, [&](const char* name, gen::ParamRule, const auto&) {
      auto broken = valid;
      int current = 0;
      E::visitParams(broken, [&](const char*, gen::ParamRule rule, auto& value) {
        if (current++ == field) value = violating(rule, value);
      });
      ++field;
      try {
        sc.add(tag, broken);
        ADD_FAILURE() << E::kTypeName << "." << name << " accepted";
      } catch (const InputError& e) {
        const std::string prefix = std::string(E::kListName) + "[1]." + name + ": ";
        EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
      }
      ++checked;
    });
    EXPECT_EQ(sc.effectors(tag).size(), 1u);
  });
  EXPECT_GT(checked, 0);
}

// The generators of tests/support must only produce what Model accepts, wide ranges included.
TEST(Validation, RandomParametersAreAlwaysValid) {
  Rng rng(11);
  for (int i = 0; i < 2000; ++i) {
    EXPECT_NO_THROW(validateParams<gen::Hub<double>>(randomHubParams(rng), "hub"));
    forEachEffectorType([&](auto tag) {
      using E = typename decltype(tag)::Effector;
      EXPECT_NO_THROW(validateParams<E>(randomParams<E>(rng), E::kListName));
      EXPECT_NO_THROW(validateParams<E>(randomParams<E>(rng, plausibleRanges()), E::kListName));
    });
  }
}

TEST(Validation, HubAndLoads) {
  HubParams hub = plausibleHubParams();
  hub.mass = -1;
  EXPECT_THROW(Model{hub}, InputError);
  hub = plausibleHubParams();
  hub.I_Bc_B(0, 1) = 5;  // not symmetric
  try {
    Model sc(hub);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("hub.I_Bc_B: ", 0), 0u) << e.what();
  }
  // A flat plate sits on the triangle inequality and is valid.
  hub.I_Bc_B = Vec3(100, 200, 300).asDiagonal();
  EXPECT_NO_THROW(Model{hub});
  Model sc(plausibleHubParams());
  EXPECT_THROW(sc.setGravity(-1), InputError);
  EXPECT_THROW(sc.setExternalLoads(Vec3(NAN, 0, 0), Vec3::Zero()), InputError);
}

// Type-major layout whatever order effectors are added in.
TEST(Layout, StateFollowsTypeOrderThenInsertionOrder) {
  Rng rng(2);
  Model sc(plausibleHubParams());
  // Add in reverse type order, two of each, interleaved.
  std::vector<std::function<void()>> adders;
  forEachEffectorType([&](auto tag) {
    using E = typename decltype(tag)::Effector;
    adders.insert(adders.begin(), [&sc, &rng, tag] { sc.add(tag, randomParams<E>(rng)); });
  });
  for (int round = 0; round < 2; ++round) {
    for (auto& add : adders) add();
  }
  std::size_t expected = 12;
  forEachEffector(sc, [&](auto tag, std::size_t, const auto&, std::size_t offset) {
    EXPECT_EQ(offset, expected);
    expected += 2 * static_cast<std::size_t>(decltype(tag)::Effector::kNumCoords);
  });
  EXPECT_EQ(expected, static_cast<std::size_t>(sc.layout().size()));
  EXPECT_EQ(static_cast<std::size_t>(sc.layout().size()), 12 + 2 * static_cast<std::size_t>(sc.layout().numCoordinates()));
}

TEST(Layout, DerivativeKinematicsAndPacking) {
  Rng rng(3);
  Model sc = randomSpacecraft(rng, countsOfEach(3));
  const Eigen::VectorXd x = randomState(sc, rng);
  const HubState hub = sc.layout().unpackHub(x);
  EXPECT_EQ(sc.layout().pack(hub).head<StateLayout::kHubSize>(), x.head<StateLayout::kHubSize>());
  Eigen::VectorXd xDot;
  Evaluator(sc).derivatives(x, &xDot);
  ASSERT_EQ(static_cast<std::size_t>(xDot.size()), static_cast<std::size_t>(sc.layout().size()));
  EXPECT_EQ(xDot.head<3>(), hub.v_BN_N);
  EXPECT_EQ(xDot.segment<3>(StateLayout::kAttitude), mrpRate(hub.sigma_BN, hub.omega_BN_B));
  Eigen::VectorXd acc;
  acc = Evaluator(sc, Method::kBackSubstitution).accelerations(x);
  EXPECT_EQ(xDot.segment<3>(StateLayout::kVelocity), acc.head<3>());
  EXPECT_EQ(xDot.segment<3>(StateLayout::kRate), acc.segment<3>(3));
  std::size_t coordinate = 0;
  forEachEffector(sc, [&](auto tag, std::size_t, const auto&, std::size_t offset) {
    constexpr int n = decltype(tag)::Effector::kNumCoords;
    const auto at = static_cast<Eigen::Index>(offset);
    for (int j = 0; j < n; ++j, ++coordinate) {
      EXPECT_EQ(xDot(at + j), x(at + n + j));  // q' = qDot
      EXPECT_EQ(xDot(at + n + j), acc(6 + static_cast<Eigen::Index>(coordinate)));
    }
  });
  Workspace ws(sc);
  const Eigen::VectorXd wrongSize = Eigen::VectorXd::Zero(5);
  EXPECT_THROW(derivatives(sc, ws, wrongSize, &xDot), std::invalid_argument);
}

// A workspace sized before an effector was added is refused, not overrun; a new one works.
TEST(Layout, WorkspaceFromBeforeAnAddIsRefused) {
  Rng rng(4);
  Model sc(plausibleHubParams());
  for (int round = 0; round < 3; ++round) {
    const Eigen::VectorXd x = randomState(sc, rng);
    Workspace ws(sc);
    FullMatrixWorkspace full(sc);
    accelerations(sc, ws, x);
    fullMatrixAccelerations(sc, full, DenseSolver::kHouseholderQR, x);
    ASSERT_EQ(ws.acc.size(), 6 + sc.layout().numCoordinates());
    EXPECT_LT((ws.acc - full.acc).norm(), 1e-10 * ws.acc.norm());
    forEachEffectorType([&](auto tag) {
      sc.add(tag, randomParams<typename decltype(tag)::Effector>(rng));
    });
    const Eigen::VectorXd y = randomState(sc, rng);
    EXPECT_THROW(accelerations(sc, ws, y), std::invalid_argument);
    EXPECT_THROW(fullMatrixAccelerations(sc, full, DenseSolver::kHouseholderQR, y), std::invalid_argument);
  }
}

}  // namespace
}  // namespace backsub
