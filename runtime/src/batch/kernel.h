#pragma once
// Between the generic batch code (batch.cpp: models, threads, outputs, diagnostics in double) and
// the per-architecture kernels (kernel_<arch>.cpp: the lanes). Only plain data crosses here, so
// a kernel file compiled with -mavx2 instantiates no Eigen code over double that a generic file
// also instantiates (docs/simd-dispatch.md).

#include <atomic>
#include <cstddef>
#include <cstdint>

#include <backsub/batch.h>

namespace backsub::detail {

// Where a kernel delivers each instance's results. `x` is that instance's state, entry i at
// x[i * stride]. Called from worker threads: `worker` selects per-thread scratch space.
class BatchSink {
 public:
  virtual ~BatchSink() = default;
  virtual void output(unsigned worker, std::size_t instance, std::size_t k, const double* x,
                      std::size_t stride, bool alive) = 0;
  virtual void finish(std::size_t instance, const double* x, std::size_t stride,
                      std::int64_t failedStep) = 0;
};

struct BatchJob {
  const BatchModel* model = nullptr;
  long steps = 0;
  double dt = 0, duration = 0;
  int outputEvery = 1;
  const volatile std::sig_atomic_t* stopRequested = nullptr;
  BatchSink* sink = nullptr;
  std::atomic<std::size_t>* nextGroup = nullptr;  // lane groups are taken in this order
  std::atomic<bool>* stopped = nullptr;
};

// Runs lane groups (instances [g * lanes, (g + 1) * lanes)) until none is left.
void runBatchGroupsSse2(const BatchJob& job, unsigned worker);
void runBatchGroupsAvx2(const BatchJob& job, unsigned worker);

}  // namespace backsub::detail
