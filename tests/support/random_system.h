#pragma once
// Random valid spacecraft and states for tests and benchmarks, generic over gen::EffectorTypes:
// every parameter is drawn from its gen::ParamRule, so a new generated type is covered without
// an edit here. Header-only; seeded std::mt19937_64 throughout, so runs are reproducible.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <type_traits>

#include <backsub/backsub.h>
#include <backsub/full_matrix.h>

namespace backsub::testsupport {

using Rng = std::mt19937_64;

// Effectors to build, by type name (gen::T<double>::kTypeName); missing types get none.
using Counts = std::map<std::string, int>;

inline double uniform(Rng& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

inline Vec3 uniformVector(Rng& rng, double halfWidth) {
  return Vec3(uniform(rng, -halfWidth, halfWidth), uniform(rng, -halfWidth, halfWidth),
              uniform(rng, -halfWidth, halfWidth));
}

inline Vec3 randomUnitVector(Rng& rng) {
  std::normal_distribution<double> normal;
  Vec3 v;
  do {
    v = Vec3(normal(rng), normal(rng), normal(rng));
  } while (v.norm() < 1e-6);
  return v.normalized();
}

// Uniformly distributed proper rotation (a normalized Gaussian quaternion).
inline Mat3 randomRotation(Rng& rng) {
  std::normal_distribution<double> normal;
  Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
  q.normalize();
  return q.toRotationMatrix();
}

// Principal moments in [lo, hi] that satisfy the triangle inequality with a margin, in a random
// orientation.
inline Mat3 randomInertia(Rng& rng, double lo, double hi) {
  const double a = uniform(rng, lo, hi);
  const double b = uniform(rng, lo, hi);
  // c strictly inside (|a - b|, a + b), and inside [lo, hi] where the two ranges overlap.
  const double margin = 0.01 * (a + b - std::abs(a - b));
  double cLo = std::max(lo, std::abs(a - b) + margin);
  double cHi = std::min(hi, a + b - margin);
  if (cLo > cHi) {
    cLo = std::abs(a - b) + margin;
    cHi = a + b - margin;
  }
  const double c = uniform(rng, cLo, cHi);
  const Mat3 R = randomRotation(rng);
  Mat3 I = R * Vec3(a, b, c).asDiagonal() * R.transpose();
  return 0.5 * (I + I.transpose());  // exactly symmetric
}

// Ranges per rule. A parameter named "mass" uses the mass range whatever its rule.
struct ParamRanges {
  double massMin = 1, massMax = 200;            // kg
  double inertiaMin = 1, inertiaMax = 200;      // principal moments, kg m^2
  double positiveMin = 0.1, positiveMax = 3;    // other kPositive scalars (lengths ~ m)
  double nonNegativeMin = 0, nonNegativeMax = 200;  // springs, dampers
  double anyHalfWidth = 3;                      // kAny components (positions ~ m)
};

// Moderate values: a spacecraft of a few hundred kg to a few tonnes with appendages whose natural
// frequencies stay within about 0.1 to 3 rad/s.
inline ParamRanges plausibleRanges() {
  ParamRanges r;
  r.massMin = 10, r.massMax = 100;
  r.inertiaMin = 10, r.inertiaMax = 100;
  r.positiveMin = 0.5, r.positiveMax = 1.5;
  r.nonNegativeMin = 10, r.nonNegativeMax = 100;
  r.anyHalfWidth = 1.5;
  return r;
}

template <class Effector, class P>
void randomizeParams(Rng& rng, const ParamRanges& r, P* params) {
  Effector::visitParams(*params, [&](const char* name, gen::ParamRule rule, auto& value) {
    using V = std::decay_t<decltype(value)>;
    const bool isMass = std::string(name) == "mass";
    if constexpr (std::is_same_v<V, double>) {
      switch (rule) {
        case gen::ParamRule::kPositive:
          value = isMass ? uniform(rng, r.massMin, r.massMax) : uniform(rng, r.positiveMin, r.positiveMax);
          break;
        case gen::ParamRule::kNonNegative:
          value = isMass ? uniform(rng, r.massMin, r.massMax)
                         : uniform(rng, r.nonNegativeMin, r.nonNegativeMax);
          break;
        default:
          value = uniform(rng, -r.anyHalfWidth, r.anyHalfWidth);
      }
    } else if constexpr (std::is_same_v<V, Vec3>) {
      value = rule == gen::ParamRule::kUnitVector ? randomUnitVector(rng)
                                                  : uniformVector(rng, r.anyHalfWidth);
    } else {
      static_assert(std::is_same_v<V, Mat3>, "generated parameters are scalars, Vec3 or Mat3");
      if (rule == gen::ParamRule::kRotation) {
        value = randomRotation(rng);
      } else if (rule == gen::ParamRule::kInertia) {
        value = randomInertia(rng, r.inertiaMin, r.inertiaMax);
      } else {
        for (int i = 0; i < 9; ++i) value(i) = uniform(rng, -r.anyHalfWidth, r.anyHalfWidth);
      }
    }
  });
}

template <class Effector>
typename Effector::Params randomParams(Rng& rng, const ParamRanges& ranges = {}) {
  typename Effector::Params p;
  randomizeParams<Effector>(rng, ranges, &p);
  return p;
}

inline HubParams randomHubParams(Rng& rng) {
  HubParams hub;
  ParamRanges r;
  r.massMin = 200, r.massMax = 2000;
  r.inertiaMin = 200, r.inertiaMax = 2000;
  r.anyHalfWidth = 0.5;
  randomizeParams<gen::Hub<double>>(rng, r, &hub);
  return hub;
}

// The default scenario's hub (docs/scenario-format.md) with its center of mass a little off B.
inline HubParams plausibleHubParams() {
  HubParams hub;
  hub.mass = 750.0;
  hub.r_BcB_B = Vec3(0.05, -0.02, 0.1);
  hub.I_Bc_B = Vec3(900.0, 800.0, 600.0).asDiagonal();
  return hub;
}

struct BuildOptions {
  ParamRanges ranges;
  bool damping = true;    // false: every damper parameter (ParamRole::kDamper) is 0
  bool actuators = true;  // false: every actuator parameter (motor torque, force) is 0
};

// Zeroes the dampers and/or actuators the model declared (visitLoadParams): with both off, the
// effector conserves energy.
template <class Effector>
void switchOffLoads(typename Effector::Params* params, bool dampers, bool actuators) {
  Effector::visitLoadParams(*params, [&](const char*, gen::ParamRole role, auto& member) {
    if ((role == gen::ParamRole::kDamper && dampers) ||
        (role == gen::ParamRole::kActuator && actuators)) {
      member = 0.0;
    }
  });
}

inline void addEffectors(Model* sc, Rng& rng, const Counts& counts, const BuildOptions& o) {
  forEachEffectorType([&](auto tag) {
    using Tag = decltype(tag);
    using E = typename Tag::Effector;
    const auto it = counts.find(E::kTypeName);
    const int n = it == counts.end() ? 0 : it->second;
    for (int i = 0; i < n; ++i) {
      auto p = randomParams<E>(rng, o.ranges);
      switchOffLoads<E>(&p, !o.damping, !o.actuators);
      sc->add(tag, p);
    }
  });
}

inline Model randomSpacecraft(Rng& rng, const Counts& counts, const BuildOptions& o = {}) {
  Model sc(randomHubParams(rng));
  addEffectors(&sc, rng, counts, o);
  return sc;
}

// Hub ~750 kg (the default scenario's) with effectors drawn from plausibleRanges(); for benchmarks and
// long simulations.
inline Model plausibleSpacecraft(const Counts& counts, std::uint64_t seed = 1,
                                      bool damping = true, bool actuators = true) {
  Rng rng(seed);
  BuildOptions o;
  o.ranges = plausibleRanges();
  o.damping = damping;
  o.actuators = actuators;
  Model sc(plausibleHubParams());
  addEffectors(&sc, rng, counts, o);
  return sc;
}

inline Counts countsOfEach(int n) {
  Counts counts;
  forEachEffectorType([&](auto tag) { counts[decltype(tag)::Effector::kTypeName] = n; });
  return counts;
}

struct StateRanges {
  double position = 10;        // |r_BN_N| components, m
  double velocity = 1;         // v_BN_N components, m/s
  double hubRate = 0.5;        // omega_BN_B components, rad/s
  double coordinate = 0.5;     // every q
  double coordinateRate = 0.5; // every qDot
};

// Random attitude with |sigma| < 1 (so no shadow switch is pending).
inline Eigen::VectorXd randomState(const Model& sc, Rng& rng, const StateRanges& r = {}) {
  HubState hub;
  hub.r_BN_N = uniformVector(rng, r.position);
  hub.v_BN_N = uniformVector(rng, r.velocity);
  hub.sigma_BN = randomUnitVector(rng) * uniform(rng, 0.0, 0.95);
  hub.omega_BN_B = uniformVector(rng, r.hubRate);
  Eigen::VectorXd x = sc.layout().pack(hub);
  forEachEffector(sc, [&](auto tag, std::size_t, const auto&, std::size_t offset) {
    constexpr int n = decltype(tag)::Effector::kNumCoords;
    for (int j = 0; j < n; ++j) {
      x(static_cast<Eigen::Index>(offset) + j) = uniform(rng, -r.coordinate, r.coordinate);
      x(static_cast<Eigen::Index>(offset) + n + j) = uniform(rng, -r.coordinateRate, r.coordinateRate);
    }
  });
  return x;
}

// Gentle motion for long runs: hub rates ~0.1 rad/s, small deflections.
inline StateRanges plausibleStateRanges() {
  StateRanges r;
  r.position = 1;
  r.velocity = 0.5;
  r.hubRate = 0.1;
  r.coordinate = 0.1;
  r.coordinateRate = 0.05;
  return r;
}

inline Eigen::VectorXd plausibleState(const Model& sc, std::uint64_t seed = 1) {
  Rng rng(seed);
  return randomState(sc, rng, plausibleStateRanges());
}

}  // namespace backsub::testsupport
