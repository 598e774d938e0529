// The SIMD kernels with sse2, in the only file compiled with sse2's flags (runtime/CMakeLists.txt):
// the batch rollout's lanes (instances, kernel_impl.h) and the derivative path's effector lanes
// (effector_lanes.h), selected at run time by batch.cpp and dynamics_lanes.cpp
// (docs/simd-dispatch.md).
#include "effector_lanes.h"
#include "kernel_impl.h"

BACKSUB_BATCH_ALLOCATION(xsimd::sse2)

namespace backsub::detail {
using BatchSse2 = xsimd::batch<double, xsimd::sse2>;
void runBatchGroupsSse2(const BatchJob& job, unsigned worker) { runGroups<BatchSse2>(job, worker); }
void effectorLaneSumsSse2(const LaneInput& in, double* sums) { effectorLaneSums<BatchSse2>(in, sums); }
void effectorLaneAccelerationsSse2(const LaneInput& in, const double* hubAcc, double* acc) {
  effectorLaneAccelerations<BatchSse2>(in, hubAcc, acc);
}
void laneSinCosSse2(const double* angle, std::size_t n, double* sin, double* cos) {
  laneSinCos<BatchSse2>(angle, n, sin, cos);
}
}  // namespace backsub::detail
