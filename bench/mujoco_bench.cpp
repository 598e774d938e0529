// MuJoCo as a peer engine (docs/mujoco-peer.md): the spacecraft and states of BackSubstitution/<Ns>/<Np>
// (bench_spacecraft.h), translated to MJCF once, timed in MuJoCo 2.2.2.
//   MuJoCoForward/<Ns>/<Np>         mj_forward, the whole forward pipeline (the comparison).
//   MuJoCoSmoothDynamics/<Ns>/<Np>  only the stages the accelerations need for these models
//                                   (mujoco_peer::smoothDynamics: kinematics, com positions,
//                                   composite inertia, factorization of M, com velocities, passive
//                                   forces, bias forces, M^-1 solve); same qacc as mj_forward.
// The state is written into mjData once, outside the loop (mj_forward reads qpos and qvel and at
// most renormalizes the hub's unit quaternion); each iteration computes every acceleration from
// it, as one backsub evaluation does.
#include <benchmark/benchmark.h>

#include <random>

#include "bench_spacecraft.h"
#include "mjcf.h"

namespace {

using backsub::bench::grid;
using backsub::bench::kSeed;
using backsub::bench::makeSpacecraft;
using backsub::bench::makeState;
using backsub::mujoco_peer::MuJoCoSystem;

template <bool kSmoothOnly>
void mujocoAccelerations(benchmark::State& state) {
  std::mt19937_64 rng(kSeed);
  const backsub::Model sc =
      makeSpacecraft(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), rng);
  const Eigen::VectorXd x = makeState(sc, rng);
  MuJoCoSystem mujoco(sc);
  mujoco.setState(x);
  const mjModel* m = mujoco.mjModelPtr();
  mjData* d = mujoco.mjDataPtr();
  for (auto _ : state) {
    if constexpr (kSmoothOnly) {
      backsub::mujoco_peer::smoothDynamics(m, d);
    } else {
      mj_forward(m, d);
    }
    benchmark::DoNotOptimize(d->qacc);
    benchmark::ClobberMemory();
  }
  state.counters["dof"] = static_cast<double>(m->nv);
}

const bool registered = [] {
  auto* forward = benchmark::RegisterBenchmark("MuJoCoForward", mujocoAccelerations<false>);
  auto* smooth = benchmark::RegisterBenchmark("MuJoCoSmoothDynamics", mujocoAccelerations<true>);
  for (const auto& [ns, np] : grid()) {
    forward->Args({ns, np});
    smooth->Args({ns, np});
  }
  return true;
}();

}  // namespace
