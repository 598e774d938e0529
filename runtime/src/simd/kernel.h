#pragma once
// Between the generic batch code (batch.cpp: models, threads, outputs, diagnostics in double) and
// the per-architecture kernels (kernel_<arch>.cpp: the lanes). Only plain data crosses here, so
// a kernel file compiled with -mavx2 instantiates no Eigen code over double that a generic file
// also instantiates (docs/simd-dispatch.md).

#include <atomic>
#include <cstddef>
#include <cstdint>

#include <backsub/batch.h>
#include <backsub/simd.h>

namespace backsub::detail {

// Where a kernel delivers each instance's results. `x` is that instance's state, entry i at
// x[i * stride], and `u` its inputs likewise. Called from worker threads: `worker` selects
// per-thread scratch space.
// With BatchJob::drifts, output's `conserved` is the instance's total energy and H_N at x
// (detail::conserved, computed in the lanes), entry j at conserved[j * stride]; null otherwise.
class BatchSink {
 public:
  virtual ~BatchSink() = default;
  virtual void output(unsigned worker, std::size_t instance, std::size_t k, const double* x,
                      const double* u, std::size_t stride, bool alive, const double* conserved) = 0;
  virtual void finish(std::size_t instance, const double* x, std::size_t stride,
                      std::int64_t failedStep) = 0;
  // With BatchJob::stepwise: the initial state, then every step's (of size h, ending at t, u
  // the inputs held over it) of every instance still alive. With BatchJob::stages, each with its
  // total energy and, in `powers`, the inputs' and the dampers' power at the step's four RK4
  // stages (the energy balance, computed in the lanes: detail/energy_balance.h): stage s's at
  // powers[2 s stride] and powers[(2 s + 1) stride]; energy 0 and powers unread otherwise.
  virtual void start(std::size_t instance, const double* x, std::size_t stride, double energy) = 0;
  virtual void step(std::size_t instance, double t, double h, const double* x, const double* u,
                    std::size_t stride, double energy, const double* powers) = 0;
};

// The instances' controllers, on the generic side (batch.cpp: they are the scalar controllers
// of single runs, so a lane's inputs are those runs' to the bit for the same states). An
// instance is used by one worker at a time.
class BatchControl {
 public:
  virtual ~BatchControl() = default;
  // Steps between samples; 0: the instance runs open loop.
  virtual long stepsPerSample(std::size_t instance) const = 0;
  // The instance's sample at step `step` (its end time t): writes its inputs into u (entry j at
  // u[j * stride]). False when the controller set a non-finite input (the instance fails).
  virtual bool sample(unsigned worker, std::size_t instance, long step, double t, const double* x,
                      double* u, std::size_t stride) = 0;
};

struct BatchJob {
  const BatchModel* model = nullptr;
  long steps = 0;
  double dt = 0, duration = 0;
  int outputEvery = 1;
  const volatile std::sig_atomic_t* stopRequested = nullptr;
  BatchSink* sink = nullptr;
  BatchControl* control = nullptr;  // null: every instance open loop
  bool stepwise = false;            // call sink->start and sink->step (the metrics)
  bool stages = false;              // and hand sink->step the energies and stage powers (with stepwise)
  bool drifts = false;              // hand sink->output each output's total energy and H_N
  std::atomic<std::size_t>* nextGroup = nullptr;  // lane groups are taken in this order
  std::atomic<bool>* stopped = nullptr;
};

// The derivative path's effector lanes (effector_lanes.h): one instance, the effectors of each
// type evaluated a register's width at a time. One effector type's part, as plain data.
struct LaneBlock {
  const double* lanes = nullptr;  // the type's lane groups (lane_storage.h)
  std::size_t entries = 0;        // laneScalars() of the type
  std::size_t paramEntries = 0;   // laneParamScalars() of the type
  std::size_t count = 0;          // effectors of this type
  std::ptrdiff_t state = 0;         // state index of the first effector's coordinates
  std::ptrdiff_t acceleration = 0;  // acceleration index of the first effector's first coordinate
  double* terms = nullptr;  // the kernels' terms scratch: laneTermsSize(count, numCoords) doubles
};
struct LaneInput {
  const double* x = nullptr;  // the state vector
  const LaneBlock* blocks = nullptr;  // by StateLayout block (the hub's, index 0, is not read)
};
// The hub-block entries the kernels sum, in the order of their sums: A and D are symmetric and
// C = B^T (common.h), so only A's and D's upper triangles, B, vecTrans and vecRot, which are all
// the Schur complement reads (solveHub). `t` is a BackSubTerms or a HubSums; f(entry, index).
inline constexpr int kHubSumEntries = 27;
// (Unrolled: on the lanes this runs once per register of effectors.)
template <class Terms, class F>
[[gnu::always_inline]] inline void forEachSummedEntry(Terms& t, F&& f) {
  int k = 0;
#pragma GCC unroll 3
  for (int j = 0; j < 3; ++j) {
#pragma GCC unroll 3
    for (int i = 0; i <= j; ++i) f(t.A(i, j), k++);
  }
#pragma GCC unroll 3
  for (int j = 0; j < 3; ++j) {
#pragma GCC unroll 3
    for (int i = 0; i <= j; ++i) f(t.D(i, j), k++);
  }
#pragma GCC unroll 9
  for (int i = 0; i < 9; ++i) f(t.B.data()[i], k++);
#pragma GCC unroll 3
  for (int i = 0; i < 3; ++i) f(t.vecTrans(i), k++);
#pragma GCC unroll 3
  for (int i = 0; i < 3; ++i) f(t.vecRot(i), k++);
}

// One target's kernels: every entry point the generic code calls, in one table per target,
// defined in its kernel_<arch>.cpp (BACKSUB_KERNEL_TABLE) and found by kernelsFor.
struct SimdKernels {
  int lanes;  // doubles per register of the batch rollout: simdLanes() of the target
  // Doubles per register of the effector lanes; a target may take another's (AVX-512 AVX2's,
  // AVX2 without FMA SSE2's: simd.cpp), so it may be narrower than `lanes`.
  int effectorLanes;
  // The batch rollout: runs lane groups (instances [g * lanes, (g + 1) * lanes)) until none is left.
  void (*runBatchGroups)(const BatchJob& job, unsigned worker);
  // The effector lanes, phase 1: every effector's terms; adds their contributions to the hub's
  // blocks into `sums` and keeps ab and c in each block's `terms`.
  void (*effectorLaneSums)(const LaneInput& in, double* sums);
  // Phase 2: qDDot = ab [rDDot_BN_B; omegaDot_BN_B] + c of every effector, written into acc.
  void (*effectorLaneAccelerations)(const LaneInput& in, const double* hubAcc, double* acc);
  // The kernels' sine and cosine (xsimd's), for their accuracy test: n angles, n a multiple of 4.
  void (*laneSinCos)(const double* angle, std::size_t n, double* sin, double* cos);
};
// The kernels of `target` (simd.cpp's table). Throws InputError naming the target when it has
// none: kScalar, or a target whose kernel table was not added.
const SimdKernels& kernelsFor(SimdTarget target);

// Defines a target's kernel table `Name` in its kernel_<arch>.cpp (after including kernel_impl.h
// and effector_lanes.h), ARCH the xsimd architecture. The entry points have internal linkage, so
// that none is a weak symbol another file could share (rule 1 of docs/simd-dispatch.md).
#define BACKSUB_KERNEL_TABLE(ARCH, Name)                                                          \
  BACKSUB_BATCH_ENTRY_POINT(ARCH)                                                                \
  BACKSUB_LANE_ENTRY_POINTS(ARCH)                                                                \
  namespace backsub::detail {                                                                    \
  extern const SimdKernels Name; /* external linkage: simd.cpp's table points at it */           \
  const SimdKernels Name = {static_cast<int>(KernelBatch::size), static_cast<int>(KernelBatch::size), \
                            &kernelRunBatchGroups, &kernelEffectorLaneSums,                      \
                            &kernelEffectorLaneAccelerations, &kernelLaneSinCos};                \
  }
// Half tables, for a target whose batch rollout and effector lanes are compiled with different
// flags (AVX2: the lanes with FMA in kernel_avx2_fma.cpp, the batch without) or come from
// different targets (AVX-512: its batch, AVX2's lanes); simd.cpp joins the halves. A half table's
// other entries are null (and its other width 0): it is never returned by kernelsFor itself.
#define BACKSUB_BATCH_KERNEL_TABLE(ARCH, Name)                                                    \
  BACKSUB_BATCH_ENTRY_POINT(ARCH)                                                                \
  namespace backsub::detail {                                                                    \
  extern const SimdKernels Name;                                                                 \
  const SimdKernels Name = {static_cast<int>(KernelBatch::size), 0, &kernelRunBatchGroups,       \
                            nullptr, nullptr, nullptr};                                          \
  }
#define BACKSUB_LANE_KERNEL_TABLE(ARCH, Name)                                                     \
  BACKSUB_LANE_ENTRY_POINTS(ARCH)                                                                \
  namespace backsub::detail {                                                                    \
  extern const SimdKernels Name;                                                                 \
  const SimdKernels Name = {0, static_cast<int>(KernelBatch::size), nullptr,                     \
                            &kernelEffectorLaneSums, &kernelEffectorLaneAccelerations,           \
                            &kernelLaneSinCos};                                                  \
  }
// The entry points themselves; a half table's file instantiates only its half (the effector lanes
// are most of a kernel file's compile time).
#define BACKSUB_LANE_ENTRY_POINTS(ARCH)                                                           \
  namespace backsub::detail {                                                                    \
  namespace {                                                                                    \
  using KernelBatch = xsimd::batch<double, ARCH>;                                                \
  void kernelEffectorLaneSums(const LaneInput& in, double* sums) {                               \
    effectorLaneSums<KernelBatch>(in, sums);                                                     \
  }                                                                                              \
  void kernelEffectorLaneAccelerations(const LaneInput& in, const double* hubAcc, double* acc) {  \
    effectorLaneAccelerations<KernelBatch>(in, hubAcc, acc);                                     \
  }                                                                                              \
  void kernelLaneSinCos(const double* angle, std::size_t n, double* sin, double* cos) {          \
    laneSinCos<KernelBatch>(angle, n, sin, cos);                                                 \
  }                                                                                              \
  }                                                                                              \
  }
#define BACKSUB_BATCH_ENTRY_POINT(ARCH)                                                           \
  namespace backsub::detail {                                                                    \
  namespace {                                                                                    \
  using KernelBatch = xsimd::batch<double, ARCH>;                                                \
  void kernelRunBatchGroups(const BatchJob& job, unsigned worker) {                              \
    runGroups<KernelBatch>(job, worker);                                                         \
  }                                                                                              \
  }                                                                                              \
  }

}  // namespace backsub::detail
