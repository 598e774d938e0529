// The batch rollout's lanes with sse2, in the only file compiled with sse2's flags
// (runtime/CMakeLists.txt); selected at run time by batch.cpp (docs/simd-dispatch.md).
#include "kernel_impl.h"

BACKSUB_BATCH_ALLOCATION(xsimd::sse2)

namespace backsub::detail {
void runBatchGroupsSse2(const BatchJob& job, unsigned worker) {
  runGroups<xsimd::batch<double, xsimd::sse2>>(job, worker);
}
}  // namespace backsub::detail
