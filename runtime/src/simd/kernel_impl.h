#pragma once
// The batch rollout over lanes of one SIMD architecture, included by each kernel_<arch>.cpp.
// Every template here is instantiated over that architecture's batch type only, so the kernel
// files share no instantiation with each other or with the generic files.

#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

#include <backsub/detail/energy_balance.h>
#include <backsub/detail/inertial_sums.h>
#include <backsub/detail/rk4.h>
#include <backsub/dynamics.h>
#include <backsub/mrp.h>

#include "batch_scalar.h"
#include "kernel.h"

namespace backsub::detail {

template <class B>
B lanesOf(const std::vector<double>& row, std::size_t first) {
  constexpr std::size_t W = B::size;
  if (first + W <= row.size()) return B::load_unaligned(row.data() + first);
  // The last group is padded with copies of the last instance (valid parameters, results unused).
  std::array<double, W> padded;
  for (std::size_t l = 0; l < W; ++l) padded[l] = row[std::min(first + l, row.size() - 1)];
  return B::load_unaligned(padded.data());
}

// Effector `effector` of type T, lanes `first`.. from the structure-of-arrays rows of its block.
template <class B, template <typename> class T>
typename T<B>::Params laneParams(const BatchModel::Rows& rows, std::size_t effector,
                                 std::size_t first) {
  typename T<B>::Params p;
  std::size_t perEffector = 0;
  visitParamScalars<T<B>>(p, [&](B&) { ++perEffector; });
  std::size_t next = effector * perEffector;
  visitParamScalars<T<B>>(p, [&](B& v) { v = lanesOf<B>(rows[next++], first); });
  return p;
}

template <class B>
ModelTpl<B> laneModel(const BatchModel& bm, std::size_t first) {
  ModelTpl<B> m(laneParams<B, gen::Hub>(bm.params(0), 0, first));
  forEachEffectorType([&](auto tag) {
    using Tag = decltype(tag);
    constexpr int block = blockOf<Tag::template Type>();
    for (std::size_t i = 0; i < bm.layout().blocks()[block].count; ++i) {
      m.add(tag, laneParams<B, Tag::template Type>(bm.params(block), i, first));
    }
  });
  Eigen::Matrix<B, 3, 1> force, torque;
  for (int j = 0; j < 3; ++j) {
    force(j) = lanesOf<B>(bm.loads()[static_cast<std::size_t>(InputLayout::kForce + j)], first);
    torque(j) = lanesOf<B>(bm.loads()[static_cast<std::size_t>(InputLayout::kTorque + j)], first);
  }
  m.setExternalLoads(force, torque);
  m.setGravity(lanesOf<B>(bm.loads()[BatchModel::kGravityRow], first));
  return m;
}

// switchMrpShadowSet, lane by lane: the same shadow set where |sigma| > 1, nothing elsewhere.
template <class B>
void switchShadowSets(VectorX<B>* x) {
  const Eigen::Matrix<B, 3, 1> sigma = x->template segment<3>(StateLayout::kAttitude);
  const auto outside = sigma.squaredNorm() > B(1.0);
  if (!xsimd::any(outside)) return;
  const Eigen::Matrix<B, 3, 1> shadow = mrpShadow(sigma);
  for (int j = 0; j < 3; ++j) {
    (*x)(StateLayout::kAttitude + j) = xsimd::select(outside, shadow(j), sigma(j));
  }
}

template <class B>
void runGroup(const BatchJob& job, unsigned worker, std::size_t first) {
  using V = VectorX<B>;
  constexpr std::size_t W = B::size;
  const BatchModel& bm = *job.model;
  const std::size_t count = std::min(W, bm.size() - first);

  // Everything the step loop needs, allocated before it.
  const ModelTpl<B> model = laneModel<B>(bm, first);
  WorkspaceTpl<B> ws(model);
  const Eigen::Index n = model.layout().size();
  const Eigen::Index m = model.inputs().size();
  V x(n), previous(n), k1(n), k2(n), k3(n), k4(n), tmp(n);
  V u = model.inputDefaults();
  for (Eigen::Index i = 0; i < n; ++i) x(i) = lanesOf<B>(bm.initialStates()[static_cast<std::size_t>(i)], first);
  std::vector<double> lanes(static_cast<std::size_t>(n) * W), inputLanes(static_cast<std::size_t>(m) * W);
  const auto store = [&](const V& v, std::vector<double>* to) {
    for (Eigen::Index i = 0; i < v.size(); ++i) v(i).store_unaligned(to->data() + i * static_cast<Eigen::Index>(W));
  };
  store(u, &inputLanes);
  std::array<std::int64_t, W> failedStep{};
  std::array<long, W> perSample{};  // 0: open loop (and the padding lanes)
  for (std::size_t l = 0; job.control && l < count; ++l) perSample[l] = job.control->stepsPerSample(first + l);
  const bool controlled = std::any_of(perSample.begin(), perSample.end(), [](long p) { return p != 0; });
  auto alive = B(0.0) == B(0.0);
  // Flags lanes that failed at step i (failed[l]) and freezes them from now on.
  const auto fail = [&](const std::array<bool, W>& failed, long i) {
    std::array<double, W> flags{};
    for (std::size_t l = 0; l < W; ++l) {
      if (failed[l] && failedStep[l] == 0) failedStep[l] = i;
      flags[l] = failedStep[l] != 0 ? 1.0 : 0.0;
    }
    alive = B::load_unaligned(flags.data()) == B(0.0);
  };
  // x lane by lane, stored once per step and only for what reads it (the metrics, a sample, an
  // output): `stored` is reset whenever x changes.
  bool stored = false;
  const auto laneStates = [&] {
    if (!stored) store(x, &lanes);
    stored = true;
    return lanes.data();
  };
  // The samples due after step i (at its end time t; every controlled lane at i = 0), into u.
  const auto sampleDue = [&](long i, double t) {
    std::array<bool, W> failed{};
    bool any = false;
    for (std::size_t l = 0; l < count; ++l) {
      if (perSample[l] == 0 || failedStep[l] != 0 || i % perSample[l] != 0) continue;
      any = true;
      failed[l] = !job.control->sample(worker, first + l, i, t, laneStates() + l, inputLanes.data() + l, W);
    }
    if (!any) return;
    for (Eigen::Index j = 0; j < m; ++j) u(j) = B::load_unaligned(inputLanes.data() + j * static_cast<Eigen::Index>(W));
    if (std::any_of(failed.begin(), failed.end(), [](bool f) { return f; })) fail(failed, i);
  };
  // With job.drifts, the total energy and H_N at every output, lane by lane: entry j at [j * W].
  std::array<double, 4 * W> conservedLanes{};
  const auto deliver = [&](std::size_t k) {
    if (job.drifts) {
      const Conserved<B> c = conserved(model, x);
      c.totalEnergy.store_unaligned(conservedLanes.data());
      for (std::size_t j = 0; j < 3; ++j) c.angularMomentum_N(static_cast<Eigen::Index>(j)).store_unaligned(conservedLanes.data() + (j + 1) * W);
    }
    for (std::size_t l = 0; l < count; ++l) {
      job.sink->output(worker, first + l, k, laneStates() + l, inputLanes.data() + l, W, failedStep[l] == 0,
                       job.drifts ? conservedLanes.data() + l : nullptr);
    }
  };
  // The energy balance's terms (job.stages), in the lanes: the loads' powers at every stage (ws's
  // parameters hold u's actuator entries after the derivative call), the input's of stage s at
  // [2 s W], the dampers' at [(2 s + 1) W], and the energy after every step.
  std::array<double, W> energy{};
  std::array<double, 8 * W> powers{};
  const auto energies = [&] {
    if (job.stages) totalEnergy(model, x).store_unaligned(energy.data());
  };
  std::size_t stage = 0;
  const auto f = [&](const V& in, V* out) {
    derivatives(model, ws, in, u, out);
    if (!job.stages) return;
    B input, damper;
    loadPowers(model, ws.inputs, in, u, &input, &damper);
    input.store_unaligned(powers.data() + 2 * stage * W);
    damper.store_unaligned(powers.data() + (2 * stage + 1) * W);
    ++stage;
  };

  if (job.stepwise) {
    energies();
    for (std::size_t l = 0; l < count; ++l) job.sink->start(first + l, laneStates() + l, W, energy[l]);
  }
  if (controlled) sampleDue(0, 0.0);
  deliver(0);
  std::size_t k = 1;
  for (long i = 1; i <= job.steps; ++i) {
    if ((job.stopRequested && *job.stopRequested != 0) || job.stopped->load(std::memory_order_relaxed)) {
      job.stopped->store(true);
      return;
    }
    const double h = rk4StepSize(i, job.steps, job.dt, job.duration);
    previous = x;
    stage = 0;
    rk4Stages(f, B(h), &x, &k1, &k2, &k3, &k4, &tmp);
    switchShadowSets(&x);
    stored = false;
    auto finite = alive;
    for (Eigen::Index j = 0; j < n; ++j) finite = finite && xsimd::isfinite(x(j));
    if (xsimd::any(finite != alive)) {  // some lanes failed at this step: flag and freeze them
      std::array<bool, W> was, is, failed;
      alive.store_unaligned(was.data());
      finite.store_unaligned(is.data());
      for (std::size_t l = 0; l < W; ++l) failed[l] = was[l] && !is[l];
      fail(failed, i);
    }
    if (!xsimd::all(alive)) {
      for (Eigen::Index j = 0; j < n; ++j) x(j) = xsimd::select(alive, x(j), previous(j));
    }
    const double t = rk4StepEndTime(i, job.steps, job.dt, job.duration);
    if (job.stepwise) {  // before the sample at t: u is what was held over the step
      energies();
      for (std::size_t l = 0; l < count; ++l) {
        if (failedStep[l] == 0) {
          job.sink->step(first + l, t, h, laneStates() + l, inputLanes.data() + l, W, energy[l], powers.data() + l);
        }
      }
    }
    if (controlled) sampleDue(i, t);
    if (i % job.outputEvery == 0 || i == job.steps) deliver(k++);
  }
  for (std::size_t l = 0; l < count; ++l) job.sink->finish(first + l, laneStates() + l, W, failedStep[l]);
}

template <class B>
void runGroups(const BatchJob& job, unsigned worker) {
  const std::size_t groups = (job.model->size() + B::size - 1) / B::size;
  for (std::size_t g = job.nextGroup->fetch_add(1); g < groups; g = job.nextGroup->fetch_add(1)) {
    runGroup<B>(job, worker, g * B::size);
    if (job.stopped->load()) return;
  }
}

}  // namespace backsub::detail
