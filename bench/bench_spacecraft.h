#pragma once
// The benchmarks' spacecraft: the same models and states for every method and engine timed
// (backsub_bench.cpp, mujoco_bench.cpp). Seeded, so every run times the same numbers.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include <backsub/backsub.h>

namespace backsub::bench {

using gen::HingedRigidBody;
using gen::LinearSpringMassDamper;

// Every benchmark case draws its spacecraft and then its state from std::mt19937_64(kSeed).
inline constexpr std::uint64_t kSeed = 20261213;

inline Eigen::Matrix3d randomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

// Plausible hardware: 750 kg hub, 50-100 kg panels 1-2 m out, 5-20 kg slosh masses.
inline backsub::Model makeSpacecraft(int numPanels, int numSlosh, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  backsub::HubParams hub;
  hub.mass = 750.0;
  hub.I_Bc_B = Eigen::Vector3d(900.0, 800.0, 600.0).asDiagonal();
  hub.r_BcB_B = Eigen::Vector3d(0.01, -0.02, 0.05);
  backsub::Model sc(hub);
  for (int i = 0; i < numPanels; ++i) {
    HingedRigidBody<double>::Params p;
    p.mass = 50.0 + 50.0 * u(rng);
    p.I_Sc_S = Eigen::Vector3d(40.0 + 10.0 * u(rng), 30.0 + 10.0 * u(rng), 30.0 + 10.0 * u(rng))
                   .asDiagonal();
    p.d = 1.0 + u(rng);
    p.k = 100.0 + 400.0 * u(rng);
    p.c = 5.0 * u(rng);
    p.r_HB_B = Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    p.dcm_HB = randomRotation(rng);
    sc.add<HingedRigidBody>(p);
  }
  for (int j = 0; j < numSlosh; ++j) {
    LinearSpringMassDamper<double>::Params p;
    p.mass = 5.0 + 15.0 * u(rng);
    p.k = 50.0 + 150.0 * u(rng);
    p.c = 2.0 * u(rng);
    p.r_PB_B = Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5) * 0.5;
    p.p_hat_B = Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized();
    sc.add<LinearSpringMassDamper>(p);
  }
  return sc;
}

inline Eigen::VectorXd makeState(const backsub::Model& sc, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  backsub::HubState hub;
  hub.r_BN_N = Eigen::Vector3d(7.0e6, 1.0e5, -2.0e5);
  hub.v_BN_N = Eigen::Vector3d(0.0, 7.5e3, 10.0);
  hub.sigma_BN = Eigen::Vector3d(0.1, -0.2, 0.3);
  hub.omega_BN_B = Eigen::Vector3d(0.05, -0.03, 0.08);
  Eigen::VectorXd x = sc.layout().pack(hub);
  for (Eigen::Index i = backsub::StateLayout::kHubSize; i < x.size(); ++i) x[i] = 0.05 * u(rng);
  return x;
}

// The paper's grid Ns, Np = 0..10, then (20, 20), (50, 50), (100, 100).
inline std::vector<std::pair<int, int>> grid() {
  std::vector<std::pair<int, int>> cells;
  for (int ns = 0; ns <= 10; ++ns)
    for (int np = 0; np <= 10; ++np) cells.emplace_back(ns, np);
  for (int n : {20, 50, 100}) cells.emplace_back(n, n);
  return cells;
}

}  // namespace backsub::bench
