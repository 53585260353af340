// Front-to-back compositing of two adjacent RGBA pixels in one AVX2 register, shared by the
// classic and pre-integrated AVX2 loops (include only from files whose functions are compiled
// for AVX2). The arithmetic of the portable loops: d += (1 - d.alpha) c, where the sample is
// visible and c.alpha > 0.
#pragma once
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>

#include <cstdint>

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

// Bilinear interpolation of eight pixels from their taps p0, p1 (+1 along i) and q0, q1 (one
// row below), weights wi, wj of the taps +1: the portable loops' expression, operation for
// operation.
FSW_AVX2_INLINE __m256 bilerp8(__m256 p0, __m256 p1, __m256 q0, __m256 q1, __m256 wi, __m256 wj) {
    const __m256 top = _mm256_add_ps(p0, _mm256_mul_ps(wi, _mm256_sub_ps(p1, p0)));
    const __m256 bot = _mm256_add_ps(q0, _mm256_mul_ps(wi, _mm256_sub_ps(q1, q0)));
    return _mm256_add_ps(top, _mm256_mul_ps(wj, _mm256_sub_ps(bot, top)));
}

// bilerp8 of eight consecutive pixels whose taps are p[x], p[x + 1] and the same one row below.
FSW_AVX2_INLINE __m256 bilerp8(const float* p, int64_t rowStride, __m256 wi, __m256 wj) {
    return bilerp8(_mm256_loadu_ps(p), _mm256_loadu_ps(p + 1), _mm256_loadu_ps(p + rowStride),
                   _mm256_loadu_ps(p + rowStride + 1), wi, wj);
}

// Lanes of pixels x = first .. first + 7 with u <= x <= end and, with `terminate`, not opaque
// (next: the skip links' data).
FSW_AVX2_INLINE __m256i openLanes(int first, int u, int end, bool terminate, const int* next) {
    const __m256i lane =
        _mm256_add_epi32(_mm256_set1_epi32(first), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
    const __m256i in = _mm256_andnot_si256(_mm256_cmpgt_epi32(_mm256_set1_epi32(u), lane),
                                           _mm256_cmpgt_epi32(_mm256_set1_epi32(end + 1), lane));
    if (!terminate) return in;
    return _mm256_and_si256(
        in, _mm256_cmpeq_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(next + first)),
                               lane));
}

// Lanes of pixels u..u + 7 that are <= end and, with `terminate`, not opaque.
FSW_AVX2_INLINE __m256i openLanes(int u, int end, bool terminate, const int* next) {
    const __m256i lane =
        _mm256_add_epi32(_mm256_set1_epi32(u), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
    const __m256i in = _mm256_cmpgt_epi32(_mm256_set1_epi32(end + 1), lane);
    if (!terminate) return in;
    return _mm256_and_si256(
        in,
        _mm256_cmpeq_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(next + u)), lane));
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

// compositePair for pixels x, x + 1 (`both`) or x alone.
FSW_AVX2_INLINE void compositePairOrOne(bool both, __m256 c, __m256 visible, float* d,
                                        bool terminate, __m256 ert, OpaqueLinks& links, int x) {
    if (both)
        compositePair<true>(c, visible, d, terminate, ert, links, x);
    else
        compositePair<false>(c, visible, d, terminate, ert, links, x);
}

}  // namespace fsw::avx2

#endif
