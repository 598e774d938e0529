// The derivative path's effector lanes (effector_lanes.h) with avx2 and FMA, in the only file
// compiled with -mfma and FMA contraction (runtime/CMakeLists.txt). Apart from the batch rollout
// (kernel_avx2.cpp), which must not contract: its SSE2 and AVX2 results are promised
// bit-identical, the single spacecraft's lanes only equal to the scalar path to rounding
// (docs/simd-dispatch.md).
#include "effector_lanes.h"

BACKSUB_BATCH_ALLOCATION(xsimd::fma3<xsimd::avx2>)
BACKSUB_LANE_KERNEL_TABLE(xsimd::fma3<xsimd::avx2>, kAvx2FmaLaneKernels)
