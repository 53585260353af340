// Front-to-back compositing of two adjacent RGBA pixels in one AVX2 register, shared by the
// classic and pre-integrated AVX2 loops (include only from files whose functions are compiled
// for AVX2). The arithmetic of the portable loops: d += (1 - d.alpha) c, where the sample is
// visible and c.alpha > 0.
#pragma once
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>

#include "render/slice_placement.hpp"

#define FSW_AVX2_INLINE __attribute__((target("avx2"), always_inline)) inline

namespace fsw::avx2 {

// Lane l of pair l / 2 in the low half, lane l + 1 in the high half.
alignas(32) constexpr int kPairLanes[4][8] = {{0, 0, 0, 0, 1, 1, 1, 1},
                                              {2, 2, 2, 2, 3, 3, 3, 3},
                                              {4, 4, 4, 4, 5, 5, 5, 5},
                                              {6, 6, 6, 6, 7, 7, 7, 7}};

FSW_AVX2_INLINE __m256i pairLanes(int l) {
    return _mm256_load_si256(reinterpret_cast<const __m256i*>(kPairLanes[l / 2]));
}

// Composites c (pixel x in the low half, x + 1 in the high half) onto d = the image at pixel
// x where `visible` (per half); with `terminate`, a pixel reaching `ert` is marked opaque.
// kBoth false: pixel x + 1 lies outside the run and is neither read nor written.
template <bool kBoth>
FSW_AVX2_INLINE void compositePair(__m256 c, __m256 visible, float* d, bool terminate, __m256 ert,
                                   OpaqueLinks& links, int x) {
    const __m256 m = _mm256_and_ps(
        visible, _mm256_cmp_ps(_mm256_permute_ps(c, 0xFF), _mm256_setzero_ps(), _CMP_GT_OQ));
    const __m256i low = _mm256_setr_epi32(-1, -1, -1, -1, 0, 0, 0, 0);
    const __m256 dv = kBoth ? _mm256_loadu_ps(d) : _mm256_maskload_ps(d, low);
    const __m256 tr = _mm256_sub_ps(_mm256_set1_ps(1.0f), _mm256_permute_ps(dv, 0xFF));
    const __m256 r = _mm256_blendv_ps(dv, _mm256_add_ps(dv, _mm256_mul_ps(tr, c)), m);
    if (kBoth)
        _mm256_storeu_ps(d, r);
    else
        _mm256_maskstore_ps(d, low, r);
    if (terminate) {
        const unsigned op = unsigned(_mm256_movemask_ps(
            _mm256_and_ps(m, _mm256_cmp_ps(_mm256_permute_ps(r, 0xFF), ert, _CMP_GE_OQ))));
        if (op & 0x08u) links.markOpaque(x);
        if (kBoth && (op & 0x80u)) links.markOpaque(x + 1);
    }
}

}  // namespace fsw::avx2

#endif
