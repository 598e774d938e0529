// The batch rollout's lanes (instances, kernel_impl.h) with avx2, in the only file compiled with
// avx2's flags and no FMA (runtime/CMakeLists.txt): its bits are SSE2's (docs/batch.md). The
// derivative path's effector lanes for AVX2 are kernel_avx2_fma.cpp's; simd.cpp joins the two
// half tables into the AVX2 row (docs/simd-dispatch.md).
#include "kernel_impl.h"

BACKSUB_BATCH_ALLOCATION(xsimd::avx2)
BACKSUB_BATCH_KERNEL_TABLE(xsimd::avx2, kAvx2BatchKernels)
