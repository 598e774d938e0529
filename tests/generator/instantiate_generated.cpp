// Every generated function instantiated for double and float under -Wall -Wextra -Werror.
#include <backsub/generated/registry.h>

#include <gtest/gtest.h>

namespace {

using namespace backsub::gen;

template <template <typename> class T, typename Scalar>
void evaluateAll() {
  using E = T<Scalar>;
  typename E::Params p;
  typename E::Coords q = E::Coords::Constant(Scalar(0.1));
  typename E::Coords qDot = E::Coords::Constant(Scalar(0.2));
  const Vec3<Scalar> omega(Scalar(0.1), Scalar(-0.2), Scalar(0.3));
  E::visitParams(p, [](const char*, ParamRule, auto& value) {
    using V = std::decay_t<decltype(value)>;
    if constexpr (std::is_same_v<V, Scalar>) {
      value = Scalar(1.5);
    } else {
      value.setIdentity();
    }
  });
  KaneTerms<Scalar, E::kNumCoords> k;
  BackSubTerms<Scalar, E::kNumCoords> b;
  MassProperties<Scalar> mp;
  EnergyMomentum<Scalar> em;
  FirstMoment<Scalar> fm;
  typename E::Constants constants;
  E::precompute(p, &constants);
  E::firstMoment(p, constants, q, &fm);
  E::kaneTerms(p, q, qDot, omega, &k);
  E::backSubstitution(p, q, qDot, omega, &b);
  E::massProperties(p, q, qDot, &mp);
  E::energyMomentum(p, q, qDot, omega, omega, &em);
  EXPECT_TRUE(k.M_hh.allFinite() && b.A.allFinite() && mp.I_B.allFinite()) << E::kTypeName;
  EXPECT_GT(em.kineticEnergy, Scalar(0)) << E::kTypeName;
  // Two generated paths to the same quantity (one with hoisted constants) must agree.
  EXPECT_TRUE(Vec3<Scalar>(fm.mass, 0, 0).isApprox(Vec3<Scalar>(mp.mass, 0, 0))) << E::kTypeName;
  EXPECT_TRUE(fm.firstMoment_B.isApprox(mp.firstMoment_B) ||
              (fm.firstMoment_B - mp.firstMoment_B).norm() < Scalar(1e-5)) << E::kTypeName;
  EXPECT_EQ(k.M_hh, k.M_hh.transpose()) << E::kTypeName;
}

template <template <typename> class... Ts>
void evaluateList(EffectorTypeList<Ts...>) {
  (evaluateAll<Ts, double>(), ...);
  (evaluateAll<Ts, float>(), ...);
}

TEST(GeneratedHeaders, InstantiateForDoubleAndFloat) {
  evaluateAll<Hub, double>();
  evaluateAll<Hub, float>();
  evaluateList(EffectorTypes{});
}

}  // namespace
