// The derivative path's SIMD effector lanes against the scalar template, on every target this CPU
// runs, and the accuracy of the lanes' sine and cosine against long double references.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <backsub/backsub.h>
#include <backsub/errors.h>

#include "simd/kernel.h"
#include "simd/lane_storage.h"
#include "effector_cases.h"
#include "random_system.h"

namespace backsub {
namespace {

using namespace testsupport;

void skipUnlessSupported(SimdTarget t) {
  if (!cpuSupports(t)) GTEST_SKIP() << "this CPU does not run " << simdTargetName(t);
}

// |a - b| / |b| over the vector, with the largest entry as scale (the accelerations mix units).
double relativeDifference(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

class EffectorLanes : public ::testing::TestWithParam<SimdTarget> {};
INSTANTIATE_TEST_SUITE_P(, EffectorLanes, ::testing::ValuesIn(simdTargets()),
                         [](const auto& info) { return std::string(simdTargetName(info.param)); });

// Every count from 0 to 9 of every type: full lane groups, partial ones of every width, none.
TEST_P(EffectorLanes, MatchTheScalarPathForEveryTypeAndCount) {
  skipUnlessSupported(GetParam());
  Rng rng(20261216);
  double worst = 0;
  for (int n = 0; n <= 9; ++n) {
    for (int trial = 0; trial < 3; ++trial) {
      Model sc = randomSpacecraft(rng, countsOfEach(n));
      if (trial == 1) sc.setExternalLoads(uniformVector(rng, 50.0), uniformVector(rng, 20.0));
      if (trial == 2) sc.setGravity(3.986004415e14);
      Eigen::VectorXd x = randomState(sc, rng);
      if (trial == 2) x.segment<3>(StateLayout::kPosition) = Vec3(7.0e6, -1.0e6, 2.0e5);
      Workspace scalarWs(sc), lanesWs(sc);
      accelerations(sc, scalarWs, x);
      accelerations(sc, lanesWs, x, GetParam());
      ASSERT_TRUE(scalarWs.acc.allFinite());
      const double d = relativeDifference(lanesWs.acc, scalarWs.acc);
      worst = std::max(worst, d);
      EXPECT_LT(d, 1e-13) << n << " of each type, trial " << trial;
      if (GetParam() == SimdTarget::kScalar) {
        EXPECT_EQ(lanesWs.acc, scalarWs.acc);
      }
    }
  }
  RecordProperty("worst_relative_difference", std::to_string(worst));
}

TEST_P(EffectorLanes, DerivativesCarryTheSameAccelerations) {
  skipUnlessSupported(GetParam());
  Rng rng(11);
  Model sc = randomSpacecraft(rng, countsOfEach(3));
  const Eigen::VectorXd x = randomState(sc, rng);
  Eigen::VectorXd scalar, lanes;
  Evaluator(sc, Method::kBackSubstitution, SimdTarget::kScalar).derivatives(x, &scalar);
  Evaluator evaluator(sc, Method::kBackSubstitution, GetParam());
  EXPECT_EQ(evaluator.simd(), GetParam());
  evaluator.derivatives(x, &lanes);
  EXPECT_LT(relativeDifference(lanes, scalar), 1e-13);
}

TEST(EffectorLanesSelection, BackSubstitutionDefaultsToTheWidestTarget) {
  Rng rng(1);
  const Model sc = randomSpacecraft(rng, countsOfEach(1));
  EXPECT_EQ(Evaluator(sc).simd(), widestSimdTarget());
  EXPECT_EQ(Evaluator(sc, Method::kLDLT).simd(), SimdTarget::kScalar);
  EXPECT_EQ(Evaluator(sc, Method::kBackSubstitution, SimdTarget::kScalar).simd(), SimdTarget::kScalar);
  EXPECT_TRUE(cpuSupports(widestSimdTarget()));
  for (const SimdTarget t : simdTargets()) {
    if (cpuSupports(t)) {
      EXPECT_GE(simdLanes(widestSimdTarget()), simdLanes(t)) << simdTargetName(t);
    }
  }
}

// The library reads no environment: the edges pass BACKSUB_SIMD's value to simdTargetFromVariable.
TEST(EffectorLanesSelection, TheVariablesValueIsParsedNamingIt) {
  EXPECT_FALSE(simdTargetFromVariable(nullptr).has_value());
  EXPECT_FALSE(simdTargetFromVariable("").has_value());
  EXPECT_EQ(simdTargetFromVariable("scalar"), SimdTarget::kScalar);
  try {
    simdTargetFromVariable("neon");
    ADD_FAILURE() << "BACKSUB_SIMD=neon was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "BACKSUB_SIMD: must be scalar, sse2, avx2 or avx512, is 'neon'");
  }
  try {
    simdTargetFromVariable("scalar", /*kernelsOnly=*/true);
    ADD_FAILURE() << "scalar was accepted where kernels are needed";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "BACKSUB_SIMD: must be sse2, avx2 or avx512, is 'scalar'");
  }
}

// What keeps a target from being half-added (docs/simd-dispatch.md, "Adding a target"), beside
// the build (an enumerator without its row in simd.cpp fails -Wswitch): every target in
// simd.cpp's table has a name that parses back to it, and every one with SIMD kernels
// (all but scalar) a complete kernel table whose register width is the target's lanes, fitting
// the lane groups; the lookup throws, naming the target, where there are none.
TEST(SimdTargets, EveryTargetIsWhole) {
  ASSERT_FALSE(simdTargets().empty());
  EXPECT_EQ(simdTargets().front(), SimdTarget::kScalar);
  for (std::size_t i = 0; i < simdTargets().size(); ++i) {
    const SimdTarget t = simdTargets()[i];
    const std::string name = simdTargetName(t);
    SimdTarget parsed;
    ASSERT_TRUE(parseSimdTargetName(name, &parsed)) << name;
    EXPECT_EQ(parsed, t) << name;
    EXPECT_EQ(parseSimdTarget(name, "test"), t);
    if (i > 0) {
      EXPECT_GT(simdLanes(t), simdLanes(simdTargets()[i - 1])) << name << ": narrowest first";
    }
    if (t == SimdTarget::kScalar) {
      EXPECT_FALSE(hasSimdKernels(t));
      EXPECT_EQ(simdLanes(t), 1);
      continue;
    }
    ASSERT_TRUE(hasSimdKernels(t)) << name << " has no kernel table";
    const detail::SimdKernels& k = detail::kernelsFor(t);
    EXPECT_NE(k.runBatchGroups, nullptr) << name;
    EXPECT_NE(k.effectorLaneSums, nullptr) << name;
    EXPECT_NE(k.effectorLaneAccelerations, nullptr) << name;
    EXPECT_NE(k.laneSinCos, nullptr) << name;
    EXPECT_EQ(k.lanes, simdLanes(t)) << name;
    EXPECT_GT(k.effectorLanes, 0) << name;
    EXPECT_LE(k.effectorLanes, k.lanes) << name;
    EXPECT_EQ(detail::kLaneGroup % static_cast<std::size_t>(k.effectorLanes), 0u)
        << name << ": a lane group holds whole registers";
  }
  try {
    detail::kernelsFor(SimdTarget::kScalar);
    ADD_FAILURE() << "kernelsFor(kScalar) returned a table";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scalar"), std::string::npos) << e.what();
  }
  // An enumerator without a row in the table is refused, not run as another target.
  EXPECT_THROW(simdTargetName(static_cast<SimdTarget>(simdTargets().size())), std::logic_error);
  EXPECT_THROW(cpuSupports(static_cast<SimdTarget>(simdTargets().size())), std::logic_error);
}

// AVX-512's row is its own batch rollout (8 lanes) and AVX2's effector lanes, whichever those are
// on this CPU: a single spacecraft's results on an AVX-512 CPU are AVX2's, bit for bit.
TEST(SimdTargets, Avx512RunsAvx2sEffectorLanes) {
  EXPECT_EQ(simdLanes(SimdTarget::kAvx512), 8);
  const detail::SimdKernels& avx512 = detail::kernelsFor(SimdTarget::kAvx512);
  const detail::SimdKernels& avx2 = detail::kernelsFor(SimdTarget::kAvx2);
  EXPECT_NE(avx512.runBatchGroups, avx2.runBatchGroups);
  EXPECT_EQ(avx512.effectorLanes, avx2.effectorLanes);
  EXPECT_EQ(avx512.effectorLaneSums, avx2.effectorLaneSums);
  EXPECT_EQ(avx512.effectorLaneAccelerations, avx2.effectorLaneAccelerations);
  EXPECT_EQ(avx512.laneSinCos, avx2.laneSinCos);
  skipUnlessSupported(SimdTarget::kAvx512);
  Rng rng(5);
  const Model sc = randomSpacecraft(rng, countsOfEach(5));
  const Eigen::VectorXd x = randomState(sc, rng);
  Eigen::VectorXd onAvx2, onAvx512;
  Evaluator(sc, Method::kBackSubstitution, SimdTarget::kAvx2).derivatives(x, &onAvx2);
  Evaluator(sc, Method::kBackSubstitution, SimdTarget::kAvx512).derivatives(x, &onAvx512);
  ASSERT_EQ(onAvx2.size(), onAvx512.size());
  EXPECT_EQ(std::memcmp(onAvx2.data(), onAvx512.data(), sizeof(double) * static_cast<std::size_t>(onAvx2.size())), 0);
}

// The CPU checks: a target needs every instruction set its kernels are compiled with (AVX-512's
// object also -mavx2 -mfma), so a CPU that runs a target runs the narrower ones.
TEST(SimdTargets, CpuChecksAreNested) {
  for (std::size_t i = 1; i < simdTargets().size(); ++i) {
    if (cpuSupports(simdTargets()[i])) {
      EXPECT_TRUE(cpuSupports(simdTargets()[i - 1])) << simdTargetName(simdTargets()[i]);
    }
  }
  if (cpuSupports(SimdTarget::kAvx512)) {
    // (__builtin_cpu_supports takes a literal only.)
    EXPECT_NE(__builtin_cpu_supports("avx512f"), 0);
    EXPECT_NE(__builtin_cpu_supports("avx512cd"), 0);
    EXPECT_NE(__builtin_cpu_supports("avx512dq"), 0);
    EXPECT_NE(__builtin_cpu_supports("avx512bw"), 0);
    EXPECT_NE(__builtin_cpu_supports("avx2"), 0);
    EXPECT_NE(__builtin_cpu_supports("fma"), 0);
  }
}

// Every target is usable through the public API: the derivative path and the batch rollout take
// it or, for a target this CPU lacks, refuse it naming the CPU.
TEST(SimdTargets, EveryTargetRunsOrIsRefusedByName) {
  Rng rng(3);
  const Model sc = randomSpacecraft(rng, countsOfEach(2));
  const Eigen::VectorXd x = randomState(sc, rng);
  for (const SimdTarget t : simdTargets()) {
    Workspace ws(sc);
    if (!cpuSupports(t)) {
      EXPECT_THROW(accelerations(sc, ws, x, t), InputError) << simdTargetName(t);
      continue;
    }
    accelerations(sc, ws, x, t);
    EXPECT_TRUE(ws.acc.allFinite()) << simdTargetName(t);
  }
}

// The generated code's sin and cos on lanes are xsimd's. Users reach |theta| up to about 1e4
// rad (a free spinning wheel over a long run); the reference is the x87 long double result. What
// the dynamics needs is the absolute error: sin and cos enter as rotation-matrix entries, whose
// scale is 1, so one ulp of 1.0 is working precision. The relative error is reported too: near
// the zeros of sin and cos xsimd's range reduction (Cody-Waite, three parts) leaves values of
// order 1e-15 with few correct digits, harmless as an entry of a rotation matrix
// (docs/simd-dispatch.md has the measurements, with SLEEF's for comparison).
struct SinCosError {
  double sinAbs = 0, cosAbs = 0;    // max |value - reference|
  double sinUlps = 0, cosUlps = 0;  // max |value - reference| / ulp(reference)
};

void update(double value, long double reference, double* abs, double* ulps) {
  const double r = static_cast<double>(reference);
  const double ulp = std::nextafter(std::fabs(r), std::numeric_limits<double>::infinity()) - std::fabs(r);
  const double e = static_cast<double>(std::fabs(static_cast<long double>(value) - reference));
  *abs = std::max(*abs, e);
  *ulps = std::max(*ulps, e / ulp);
}

SinCosError sinCosError(void (*f)(const double*, std::size_t, double*, double*)) {
  Rng rng(3);
  std::vector<double> angle;
  for (const double range : {1.0, 10.0, 100.0, 1e3, 1e4}) {
    for (int i = 0; i < 40000; ++i) angle.push_back(uniform(rng, -range, range));
  }
  for (int k = -6000; k <= 6000; ++k) {  // at and next to multiples of pi/2 up to 9425 rad
    angle.push_back(k * 1.5707963267948966);
    angle.push_back(std::nextafter(k * 1.5707963267948966, 1e9));
  }
  while (angle.size() % 4 != 0) angle.push_back(0.5);
  std::vector<double> s(angle.size()), c(angle.size());
  f(angle.data(), angle.size(), s.data(), c.data());
  SinCosError e;
  for (std::size_t i = 0; i < angle.size(); ++i) {
    const long double a = angle[i];
    update(s[i], sinl(a), &e.sinAbs, &e.sinUlps);
    update(c[i], cosl(a), &e.cosAbs, &e.cosUlps);
  }
  return e;
}

void stdSinCos(const double* angle, std::size_t n, double* s, double* c) {
  for (std::size_t i = 0; i < n; ++i) {
    s[i] = std::sin(angle[i]);
    c[i] = std::cos(angle[i]);
  }
}

void print(const char* name, const SinCosError& e) {
  std::cout << name << ": sin " << e.sinAbs << " abs, " << e.sinUlps << " ulp; cos " << e.cosAbs
            << " abs, " << e.cosUlps << " ulp\n";
}

TEST(EffectorLanesSinCos, AreWithinOneUlpOfOneUpTo1e4Radians) {
  const double ulpOfOne = std::numeric_limits<double>::epsilon();
  const SinCosError glibc = sinCosError(&stdSinCos);
  print("std::sin/cos", glibc);
  for (const SimdTarget target : simdTargets()) {
    if (!hasSimdKernels(target) || !cpuSupports(target)) continue;
    const SinCosError e = sinCosError(detail::kernelsFor(target).laneSinCos);
    print(simdTargetName(target), e);
    RecordProperty(std::string(simdTargetName(target)) + "_max_abs_error",
                   std::to_string(std::max(e.sinAbs, e.cosAbs)));
    EXPECT_LE(e.sinAbs, ulpOfOne) << simdTargetName(target);
    EXPECT_LE(e.cosAbs, ulpOfOne) << simdTargetName(target);
  }
}

}  // namespace
}  // namespace backsub
