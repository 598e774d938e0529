// The back-substitution derivative path and rk4Step never touch the heap. Global operator new is
// replaced by a counting version for this executable only.
#include <gtest/gtest.h>

#include <backsub/batch.h>
#include <backsub/integrators.h>

#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <cstdint>
#include <utility>
#include <vector>

#include "random_system.h"

// Two counters: operator new (std containers, std::function, ...) and the C allocator, which Eigen
// calls directly for dynamic matrices. The malloc family is interposed for the whole process and
// forwards to glibc's own entry points.
namespace {
std::atomic<long> gNewCalls{0};
std::atomic<long> gMallocCalls{0};
}  // namespace

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* p);

void* malloc(std::size_t size) noexcept {
  ++gMallocCalls;
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  ++gMallocCalls;
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  ++gMallocCalls;
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  ++gMallocCalls;
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  ++gMallocCalls;
  *out = __libc_memalign(alignment, size);
  return *out ? 0 : 12;  // ENOMEM
}
void free(void* p) noexcept { __libc_free(p); }
}

namespace {
void* countedAllocate(std::size_t size, std::size_t alignment) {
  ++gNewCalls;
  if (size == 0) size = 1;
  void* p = alignment <= alignof(std::max_align_t) ? __libc_malloc(size) : __libc_memalign(alignment, size);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t size) { return countedAllocate(size, 0); }
void* operator new[](std::size_t size) { return countedAllocate(size, 0); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return countedAllocate(size, 0);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return countedAllocate(size, 0);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t size, std::align_val_t align) {
  return countedAllocate(size, static_cast<std::size_t>(align));
}
void* operator new[](std::size_t size, std::align_val_t align) {
  return countedAllocate(size, static_cast<std::size_t>(align));
}
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }

namespace backsub {
namespace {

using namespace testsupport;

struct Counts {
  long newCalls, mallocCalls;
};
Counts now() { return {gNewCalls.load(), gMallocCalls.load()}; }

// The counters must see what the tests below claim is absent.
TEST(NoAllocation, CountersSeeHeapAllocations) {
  Counts before = now();
  auto* p = new double[16];
  delete[] p;
  std::vector<int> v(100);
  EXPECT_EQ(now().newCalls - before.newCalls, 2);
  before = now();
  Eigen::VectorXd big(100);
  big.setOnes();
  const Eigen::VectorXd copy = 2.0 * big;
  EXPECT_EQ(now().mallocCalls - before.mallocCalls, 2);
  EXPECT_EQ(copy.sum(), 200.0);
}

// A ten-panel, ten-particle spacecraft (ten of every generated type).
// 10^5 calls: a buffer grown by one entry per call would reallocate at every power of two, 17
// times in this window; a tenth of the million calls' 40 s (80 s on two busy cores).
TEST(NoAllocation, HundredThousandBackSubstitutionDerivativeCalls) {
  Model sc = plausibleSpacecraft(countsOfEach(10), 3);
  sc.setExternalLoads(Vec3(1, 2, 3), Vec3(0.1, 0.2, 0.3));
  sc.setGravity(3.986004415e14);
  Eigen::VectorXd x = plausibleState(sc, 4);
  x.segment<3>(StateLayout::kPosition) = Vec3(7000e3, 0, 0);
  Eigen::VectorXd xDot(x.size());
  double checksum = 0;
  Workspace ws(sc);
  const Counts before = now();
  for (int i = 0; i < 100000; ++i) {
    x(StateLayout::kRate) = 1e-3 * (i % 7);  // vary the input so nothing is hoisted out of the loop
    derivatives(sc, ws, x, &xDot);
    checksum += xDot(xDot.size() - 1);
  }
  EXPECT_EQ(now().newCalls - before.newCalls, 0);
  EXPECT_EQ(now().mallocCalls - before.mallocCalls, 0);
  EXPECT_TRUE(std::isfinite(checksum));
}

// The same on every SIMD effector-lane path this CPU runs (Evaluator's default is one of them).
TEST(NoAllocation, EffectorLaneDerivativeCalls) {
  Model sc = plausibleSpacecraft(countsOfEach(10), 3);
  sc.setGravity(3.986004415e14);
  Eigen::VectorXd x = plausibleState(sc, 4);
  x.segment<3>(StateLayout::kPosition) = Vec3(7000e3, 0, 0);
  Eigen::VectorXd xDot(x.size());
  for (const SimdTarget target : simdTargets()) {
    if (!hasSimdKernels(target) || !cpuSupports(target)) continue;
    double checksum = 0;
    Workspace ws(sc);
    const Counts before = now();
    for (int i = 0; i < 100000; ++i) {
      x(StateLayout::kRate) = 1e-3 * (i % 7);
      derivatives(sc, ws, x, &xDot, target);
      checksum += xDot(xDot.size() - 1);
    }
    EXPECT_EQ(now().newCalls - before.newCalls, 0) << simdTargetName(target);
    EXPECT_EQ(now().mallocCalls - before.mallocCalls, 0) << simdTargetName(target);
    EXPECT_TRUE(std::isfinite(checksum));
  }
}

TEST(NoAllocation, RK4StepsWithAWarmWorkspace) {
  const Model sc = plausibleSpacecraft(countsOfEach(10), 5);
  Eigen::VectorXd x = plausibleState(sc, 6);
  RK4Workspace ws;
  Evaluator evaluator(sc);
  rk4Step(evaluator, 1e-3, &x, &ws);  // sizes the workspace
  const Counts before = now();
  for (int i = 0; i < 10000; ++i) rk4Step(evaluator, 1e-3, &x, &ws);
  EXPECT_EQ(now().newCalls - before.newCalls, 0);
  EXPECT_EQ(now().mallocCalls - before.mallocCalls, 0);
  EXPECT_TRUE(x.allFinite());
}

// The derivative path with inputs u of the caller's (every path: the scalar template, the lanes),
// the stepping API and a linear-state-feedback sample: no heap either.
TEST(NoAllocation, InputsSteppingAndFeedback) {
  const Model sc = plausibleSpacecraft(countsOfEach(10), 7);
  Eigen::VectorXd x = plausibleState(sc, 8);
  Eigen::VectorXd u = sc.inputDefaults();
  Eigen::VectorXd xDot(x.size());
  Workspace ws(sc);
  double checksum = 0;
  const std::vector<SimdTarget>& targets = simdTargets();  // built on its first call
  Counts before = now();
  for (int i = 0; i < 10000; ++i) {
    u(i % u.size()) += 1e-3;
    derivatives(sc, ws, x, u, &xDot);
    checksum += xDot(xDot.size() - 1);
    for (const SimdTarget target : targets) {
      if (!hasSimdKernels(target) || !cpuSupports(target)) continue;
      derivatives(sc, ws, x, u, &xDot, target);
      checksum += xDot(xDot.size() - 1);
    }
  }
  EXPECT_EQ(now().newCalls - before.newCalls, 0);
  EXPECT_EQ(now().mallocCalls - before.mallocCalls, 0);

  Stepper stepper(sc);
  stepper.step(&x, u, 1e-3);  // sizes its RK4 workspace
  std::vector<Eigen::Index> states{StateLayout::kAttitude, StateLayout::kAttitude + 1, StateLayout::kAttitude + 2};
  std::vector<Eigen::Index> inputs{InputLayout::kTorque, InputLayout::kTorque + 1, InputLayout::kTorque + 2};
  LinearStateFeedback feedback(sc, states, inputs, Eigen::MatrixXd::Identity(3, 3), Eigen::VectorXd::Zero(3),
                               Eigen::VectorXd::Zero(3));
  before = now();
  for (int i = 0; i < 1000; ++i) {
    feedback.sample(i * 1e-3, x, &u);
    stepper.step(&x, u, 1e-3);
  }
  EXPECT_EQ(now().newCalls - before.newCalls, 0);
  EXPECT_EQ(now().mallocCalls - before.mallocCalls, 0);
  EXPECT_TRUE(x.allFinite());
  EXPECT_TRUE(std::isfinite(checksum));
}

// The batch rollout allocates only before each lane group starts stepping: a run 200 times as
// long (with the same number of outputs) allocates exactly as often, on one thread and on two,
// without metrics and with the energy balance's (its scratch is allocated at each start).
TEST(NoAllocation, BatchRolloutStepLoop) {
  BatchModel batch;
  for (std::uint64_t i = 0; i < 6; ++i) {
    Model sc = plausibleSpacecraft(countsOfEach(2), 10 + i);
    sc.setGravity(3.986004415e14);
    Eigen::VectorXd x = plausibleState(sc, 20 + i);
    x.segment<3>(StateLayout::kPosition) = Vec3(7000e3, 0, 0);
    batch.add(sc, x);
  }
  for (const bool energy : {false, true}) {
    for (unsigned threads : {1u, 2u}) {
      const auto allocations = [&](double duration) {
        BatchSettings s;
        if (energy) s.metrics = {{MetricKind::kEnergyBalanceResidual}, {MetricKind::kPeakBodyRate}};
        s.simulation.integrator.dt = 1e-3;
        s.simulation.duration = duration;
        s.simulation.outputEvery = 1000000;  // t = 0 and the end only
        s.threads = threads;
        const BatchShape shape = batchShape(batch, s);
        std::vector<double> states(shape.instances * shape.outputs * shape.states);
        std::vector<double> diags(shape.instances * shape.outputs * BatchShape::kDiagnostics);
        std::vector<double> finals(shape.instances * shape.states);
        std::vector<std::int64_t> failed(shape.instances);
        std::vector<double> metrics(shape.instances * shape.metrics);
        BatchOutputs o{states.data(), diags.data(), finals.data(), failed.data()};
        o.metrics = metrics.data();
        const Counts before = now();
        const BatchStats stats = batchRollout(batch, s, o);
        const Counts after = now();
        EXPECT_EQ(stats.failed, 0u);
        return std::pair<long, long>(after.newCalls - before.newCalls, after.mallocCalls - before.mallocCalls);
      };
      allocations(0.01);  // the process's first threads allocate once, on their first start
      const auto shortRun = allocations(0.01);  // 10 steps
      const auto longRun = allocations(2.0);    // 2000 steps
      EXPECT_GT(shortRun.first + shortRun.second, 0);  // the setup is seen
      EXPECT_EQ(shortRun, longRun) << threads << " threads" << (energy ? ", energy_balance_residual" : "");
    }
  }
}

}  // namespace
}  // namespace backsub
