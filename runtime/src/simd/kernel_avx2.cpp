// The SIMD kernels with avx2, in the only file compiled with avx2's flags (runtime/CMakeLists.txt):
// the batch rollout's lanes (instances, kernel_impl.h) and the derivative path's effector lanes
// (effector_lanes.h), as the kernel table kAvx2Kernels that kernelsFor (simd.cpp) returns
// (docs/simd-dispatch.md).
#include "effector_lanes.h"
#include "kernel_impl.h"

BACKSUB_BATCH_ALLOCATION(xsimd::avx2)
BACKSUB_KERNEL_TABLE(xsimd::avx2, kAvx2Kernels)
