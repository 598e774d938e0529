// The batch rollout's lanes with avx2, in the only file compiled with avx2's flags
// (runtime/CMakeLists.txt); selected at run time by batch.cpp (docs/simd-dispatch.md).
#include "kernel_impl.h"

BACKSUB_BATCH_ALLOCATION(xsimd::avx2)

namespace backsub::detail {
void runBatchGroupsAvx2(const BatchJob& job, unsigned worker) {
  runGroups<xsimd::batch<double, xsimd::avx2>>(job, worker);
}
}  // namespace backsub::detail
