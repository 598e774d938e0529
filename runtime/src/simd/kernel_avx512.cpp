// The batch rollout's lanes (instances, kernel_impl.h) with AVX-512 (F, CD, DQ, BW: 8 doubles per
// register), in the only file compiled with AVX-512's flags and no FMA (runtime/CMakeLists.txt):
// its bits are SSE2's and AVX2's (docs/batch.md). xsimd 8.1's avx512 architectures have no fused
// multiply-add of their own, so its generic code (sin, cos) does the same operations as on SSE2.
// The AVX-512 row's effector lanes are AVX2's; simd.cpp joins them to this half table
// (docs/simd-dispatch.md).
#include "kernel_impl.h"

BACKSUB_BATCH_ALLOCATION(xsimd::avx512bw)
BACKSUB_BATCH_KERNEL_TABLE(xsimd::avx512bw, kAvx512BatchKernels)
