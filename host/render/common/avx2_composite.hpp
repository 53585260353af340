// What the classic and pre-integrated AVX2 loops share (include only from files whose functions
// are compiled for AVX2): bilinear taps of eight pixels, their open lanes, and front-to-back
// compositing of a block of eight onto planar rows (planar_rows.hpp).
#pragma once
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>

#include <cstdint>

#include "render/common/planar_rows.hpp"
#include "render/common/slice_placement.hpp"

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

// Eight 8-bit taps as floats.
FSW_AVX2_INLINE __m256 codes8(const uint8_t* p) {
    return _mm256_cvtepi32_ps(
        _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p))));
}

// bilerp8 of eight consecutive pixels' 8-bit taps (p[x], p[x + 1] and the same one row below),
// normalized after: (bilerp - zero) * scale, as SliceStack::codeValue.
FSW_AVX2_INLINE __m256 codedBilerp8(const uint8_t* p, int64_t rowStride, __m256 wi, __m256 wj,
                                    __m256 zero, __m256 scale) {
    const __m256 s =
        bilerp8(codes8(p), codes8(p + 1), codes8(p + rowStride), codes8(p + rowStride + 1), wi, wj);
    return _mm256_mul_ps(_mm256_sub_ps(s, zero), scale);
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

// Two-pixel RGBA registers (pixels 0-1, 2-3, 4-5, 6-7 of a block) as planar channels r, g,
// b, a in planar_rows.hpp's lane order, or back: per 128-bit half a 4 x 4 transpose, which
// is its own inverse.
FSW_AVX2_INLINE void transposeBlock(const __m256 in[4], __m256 out[4]) {
    const __m256 t0 = _mm256_unpacklo_ps(in[0], in[1]), t1 = _mm256_unpackhi_ps(in[0], in[1]);
    const __m256 t2 = _mm256_unpacklo_ps(in[2], in[3]), t3 = _mm256_unpackhi_ps(in[2], in[3]);
    out[0] = _mm256_shuffle_ps(t0, t2, 0x44);
    out[1] = _mm256_shuffle_ps(t0, t2, 0xEE);
    out[2] = _mm256_shuffle_ps(t1, t3, 0x44);
    out[3] = _mm256_shuffle_ps(t1, t3, 0xEE);
}

// Lane q of a planar channel holds pixel kPixelOfLane[q] of its block.
alignas(32) constexpr int kPixelOfLane[8] = {
    planar::pixelOf(0), planar::pixelOf(1), planar::pixelOf(2), planar::pixelOf(3),
    planar::pixelOf(4), planar::pixelOf(5), planar::pixelOf(6), planar::pixelOf(7)};

// A lane mask in pixel order (lane l = pixel l of the block) in planar lane order.
FSW_AVX2_INLINE __m256 toPlanarOrder(__m256 mask) {
    return _mm256_permutevar8x32_ps(
        mask, _mm256_load_si256(reinterpret_cast<const __m256i*>(kPixelOfLane)));
}

// Planar samples c (two-pixel RGBA registers `pairs` transposed) and the planar lanes where
// they are composited: `visible` (planar order) and alpha > 0.
FSW_AVX2_INLINE __m256 planarSamples(const __m256 pairs[4], __m256 visible, __m256 c[4]) {
    transposeBlock(pairs, c);
    return _mm256_and_ps(visible, _mm256_cmp_ps(c[3], _mm256_setzero_ps(), _CMP_GT_OQ));
}

// d += (1 - d.alpha) c per channel where m: the portable loops' arithmetic, on planar registers.
FSW_AVX2_INLINE void blendOver(__m256 d[4], const __m256 c[4], __m256 m) {
    const __m256 tr = _mm256_sub_ps(_mm256_set1_ps(1.0f), d[3]);
    for (int ch = 0; ch < 4; ++ch)
        d[ch] = _mm256_blendv_ps(d[ch], _mm256_add_ps(d[ch], _mm256_mul_ps(tr, c[ch])), m);
}

// The planar lanes of m whose alpha reached ert.
FSW_AVX2_INLINE __m256 reachedLanes(const __m256 d[4], __m256 m, __m256 ert) {
    return _mm256_and_ps(m, _mm256_cmp_ps(d[3], ert, _CMP_GE_OQ));
}

// Marks the pixels of the block at pixel `first` in the planar lanes `opaque` opaque, without
// a branch (which pixels they are is data, unpredictable): the block's eight links (`old`, as
// loaded before) are rewritten, the others unchanged. Returns the eight links written.
FSW_AVX2_INLINE __m256i markOpaqueLanes(OpaqueLinks& links, int first, __m256 opaque, __m256i old) {
    alignas(32) static constexpr int kLaneOfPixel[8] = {
        planar::laneOf(0), planar::laneOf(1), planar::laneOf(2), planar::laneOf(3),
        planar::laneOf(4), planar::laneOf(5), planar::laneOf(6), planar::laneOf(7)};
    const __m256i mark = _mm256_castps_si256(_mm256_permutevar8x32_ps(
        opaque, _mm256_load_si256(reinterpret_cast<const __m256i*>(kLaneOfPixel))));
    const __m256i lane =
        _mm256_add_epi32(_mm256_set1_epi32(first), _mm256_setr_epi32(1, 2, 3, 4, 5, 6, 7, 8));
    const __m256i now = _mm256_blendv_epi8(old, lane, mark);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(links.data() + first), now);
    return now;
}

// The same, the block's links loaded here.
FSW_AVX2_INLINE void markOpaqueLanes(OpaqueLinks& links, int first, __m256 opaque) {
    markOpaqueLanes(links, first, opaque,
                    _mm256_loadu_si256(reinterpret_cast<const __m256i*>(links.data() + first)));
}

// Composites the samples `pairs` (two-pixel RGBA registers, pixels 0-1 .. 6-7) front to back
// onto the planar block at `block` where `visible` (a lane per pixel, in pixel order) and the
// sample's alpha > 0. Returns the planar lanes composited whose alpha reached `ert`.
FSW_AVX2_INLINE __m256 compositeBlock(const __m256 pairs[4], __m256 visible, float* block,
                                      __m256 ert) {
    __m256 c[4], d[4];
    const __m256 m = planarSamples(pairs, toPlanarOrder(visible), c);
    for (int ch = 0; ch < 4; ++ch) d[ch] = _mm256_load_ps(block + 8 * ch);
    blendOver(d, c, m);
    for (int ch = 0; ch < 4; ++ch) _mm256_store_ps(block + 8 * ch, d[ch]);
    return reachedLanes(d, m, ert);
}

}  // namespace fsw::avx2

#endif
