// Which aligned blocks of eight pixels of a slice row the AVX2 loops visit (include only from
// files whose functions are compiled for AVX2): a slice row's visible min-max blocks, a bit per
// block of eight taps (VisibleBlockRuns::bits), shifted to the pixel blocks that tap them, and
// per pixel block the lanes whose taps lie in a visible block. The loops then visit the set
// bits of a row, whatever its runs: one loop per row, not one per run (whose exits the branch
// predictor missed).
#pragma once
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>

#include <algorithm>
#include <cstdint>

#include "render/common/avx2_composite.hpp"

namespace fsw::avx2 {

// kTapLanes[r][t]: the lanes of a pixel block whose taps start r past a tap block's start
// (lanes l < 8 - r tap that block, the others the next) that tap a visible block, for
// t = (that block visible) + 2 (the next visible).
constexpr int32_t tapLane(int r, int t, int l) {
    return ((l < 8 - r) ? (t & 1) : (t >> 1)) ? -1 : 0;
}
#define FSW_TAP_LANES(r, t)                                                                       \
    {                                                                                             \
        tapLane(r, t, 0), tapLane(r, t, 1), tapLane(r, t, 2), tapLane(r, t, 3), tapLane(r, t, 4), \
            tapLane(r, t, 5), tapLane(r, t, 6), tapLane(r, t, 7)                                  \
    }
#define FSW_TAP_LANES_R(r) \
    { FSW_TAP_LANES(r, 0), FSW_TAP_LANES(r, 1), FSW_TAP_LANES(r, 2), FSW_TAP_LANES(r, 3) }
alignas(32) constexpr int32_t kTapLanes[8][4][8] = {
    FSW_TAP_LANES_R(0), FSW_TAP_LANES_R(1), FSW_TAP_LANES_R(2), FSW_TAP_LANES_R(3),
    FSW_TAP_LANES_R(4), FSW_TAP_LANES_R(5), FSW_TAP_LANES_R(6), FSW_TAP_LANES_R(7)};
#undef FSW_TAP_LANES_R
#undef FSW_TAP_LANES

// floor(a / n) for n > 0 and any a.
constexpr int64_t floorDiv(int64_t a, int64_t n) {
    return a >= 0 ? a / n : -((n - 1 - a) / n);
}

// Bits p .. p + 63 of the bit string `bits` (`words` words, zero outside them), p any integer.
FSW_AVX2_INLINE uint64_t bitsFrom(const uint64_t* bits, int words, int64_t p) {
    const int64_t w = floorDiv(p, 64);
    const int sh = int(p - 64 * w);
    const uint64_t lo = w >= 0 && w < words ? bits[w] : 0;
    if (!sh) return lo;
    const uint64_t hi = w + 1 >= 0 && w + 1 < words ? bits[w + 1] : 0;
    return (lo >> sh) | (hi << (64 - sh));
}

// Bits [first, last] of the 64 blocks from p0 on (p0 a multiple of 64, p0 <= last,
// first < p0 + 64).
FSW_AVX2_INLINE uint64_t blockRange(int p0, int first, int last) {
    uint64_t m = ~uint64_t(0);
    if (first > p0) m &= ~uint64_t(0) << (first - p0);
    if (last < p0 + 63) m &= ~uint64_t(0) >> (63 - (last - p0));
    return m;
}

// For 64 pixel blocks: bit b of t0 is the visibility of the tap block of pixel block b's first
// lanes, of t1 that of the next tap block (its last lanes; none when r = 0).
struct TapWord {
    uint64_t t0, t1;
    // The pixel blocks with any lane on a visible tap block.
    uint64_t any() const { return t0 | t1; }
};

// A slice row whose pixel x taps x + off: off = 8 q + r with 0 <= r < 8, so lane l of pixel
// block p taps block p + q where l < 8 - r and block p + q + 1 in the other lanes.
struct TapBlocks {
    const uint64_t* bits;
    int words, q, r;
    TapBlocks(const uint64_t* tapBits, int tapWords, int off)
        : bits(tapBits), words(tapWords), q(int(floorDiv(off, 8))), r(off - 8 * q) {}
    // Pixel blocks p0 .. p0 + 63.
    FSW_AVX2_INLINE TapWord word(int p0) const {
        return {bitsFrom(bits, words, int64_t(p0) + q),
                r ? bitsFrom(bits, words, int64_t(p0) + q + 1) : uint64_t(0)};
    }
    // The lanes of pixel block p0 + bit on a visible tap block.
    FSW_AVX2_INLINE __m256i lanes(const TapWord& w, int bit) const {
        return _mm256_load_si256(reinterpret_cast<const __m256i*>(
            kTapLanes[r][((w.t0 >> bit) & 1) | ((w.t1 >> bit) & 1) << 1]));
    }
};

// The pixels [first, end] of a row visit (first <= end): its blocks of eight, and the lanes of
// a block inside it and not opaque.
struct RowVisit {
    int first, end, firstBlock, lastBlock;
    __m256i lo, hi, lane;
    FSW_AVX2_INLINE RowVisit(int firstPixel, int endPixel)
        : first(firstPixel),
          end(endPixel),
          firstBlock(firstPixel / 8),
          lastBlock(endPixel / 8),
          lo(_mm256_set1_epi32(firstPixel)),
          hi(_mm256_set1_epi32(endPixel + 1)),
          lane(_mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)) {}
    // Word w of the row's blocks: blocks 64 w .. 64 w + 63, those of the row set in `range`.
    int firstWord() const { return firstBlock / 64; }
    int lastWord() const { return lastBlock / 64; }
    FSW_AVX2_INLINE uint64_t range(int w) const {
        return blockRange(64 * w, firstBlock, lastBlock);
    }
    // The pixels of the row the blocks m of word w span (m not zero), for prefetching.
    FSW_AVX2_INLINE void pixels(int w, uint64_t m, int& xa, int& xb) const {
        xa = std::max(first, 8 * (64 * w + __builtin_ctzll(m)));
        xb = std::min(end, 8 * (64 * w + 63 - __builtin_clzll(m)) + 7);
    }
    // Block `block`'s pixels x (a lane each) and, where `terminate`, their links as read
    // (`links0`; else x, none opaque); returns the lanes inside the row and not opaque.
    FSW_AVX2_INLINE __m256i openLanes(int block, bool terminate, const int* next, __m256i& x,
                                      __m256i& links0) const {
        x = _mm256_add_epi32(_mm256_set1_epi32(8 * block), lane);
        links0 =
            terminate ? _mm256_loadu_si256(reinterpret_cast<const __m256i*>(next + 8 * block)) : x;
        const __m256i inside =
            _mm256_andnot_si256(_mm256_cmpgt_epi32(lo, x), _mm256_cmpgt_epi32(hi, x));
        return _mm256_and_si256(inside, _mm256_cmpeq_epi32(links0, x));
    }
};

// 1 when the eight links `links` of the pixels x mark them all opaque, else 0.
FSW_AVX2_INLINE uint64_t allOpaque(__m256i links, __m256i x) {
    const __m256i open = _mm256_cmpeq_epi32(links, x);
    return uint64_t(_mm256_testz_si256(open, open));
}

}  // namespace fsw::avx2

#endif
