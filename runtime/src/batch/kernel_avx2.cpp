// The SIMD kernels with avx2, in the only file compiled with avx2's flags (runtime/CMakeLists.txt):
// the batch rollout's lanes (instances, kernel_impl.h) and the derivative path's effector lanes
// (effector_lanes.h), selected at run time by batch.cpp and dynamics_lanes.cpp
// (docs/simd-dispatch.md).
#include "effector_lanes.h"
#include "kernel_impl.h"

BACKSUB_BATCH_ALLOCATION(xsimd::avx2)

namespace backsub::detail {
using BatchAvx2 = xsimd::batch<double, xsimd::avx2>;
void runBatchGroupsAvx2(const BatchJob& job, unsigned worker) { runGroups<BatchAvx2>(job, worker); }
void effectorLaneSumsAvx2(const LaneInput& in, double* sums) { effectorLaneSums<BatchAvx2>(in, sums); }
void effectorLaneAccelerationsAvx2(const LaneInput& in, const double* hubAcc, double* acc) {
  effectorLaneAccelerations<BatchAvx2>(in, hubAcc, acc);
}
void laneSinCosAvx2(const double* angle, std::size_t n, double* sin, double* cos) {
  laneSinCos<BatchAvx2>(angle, n, sin, cos);
}
}  // namespace backsub::detail
