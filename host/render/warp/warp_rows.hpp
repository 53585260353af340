// What the warp's loops share (warp.cpp, warp_sse2.cpp, warp_avx2.cpp; private to them): a
// row's inputs (WarpRow), the span of the pixels a row filtered (Drawn), the test whether a
// skipped pixel must be zeroed, the four-channel filter accumulator of the portable and SSE2
// loops (Acc, storeZero), and the loops' declarations.
//
// The loops, each the same arithmetic per value (no FMA: -ffp-contract=off), so the images are
// bit-identical whichever runs (tests/render/warp/test_warp.cpp, tests/render/common/test_simd.cpp):
//   warpSpanScalar    warp.cpp       any pixels, one at a time, with the edge cases
//   warpInteriorSse2  warp_sse2.cpp  interior pixels, two at a time (x86-64 baseline)
//   warpInteriorAvx2  warp_avx2.cpp  interior pixels, four at a time, where avx2Enabled()
#pragma once
#include <algorithm>
#include <array>
#include <cstddef>
#include <limits>

#include "fsw/image.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace fsw::warp {

// What one row of the warp needs.
struct WarpRow {
    const float* inter;  // intermediate image, W x H
    const Image* interImage;
    int W, H;
    std::size_t stride;               // floats per intermediate row
    const std::array<int, 2>* reach;  // see warpImageInto
    int reachPad;
    // u = (a00 x + cu) + b0, v = (a10 x + cv) + b1, with cu = a01 y, cv = a11 y.
    double a00, a10, cu, cv, b0, b1;
    int zeroLo, zeroHi;  // the pixels that may be nonzero before: skipped ones are zeroed here
};

// The span of a row's filtered pixels, pixels visited in increasing order.
struct Drawn {
    int first = std::numeric_limits<int>::max(), last = -1;
    void add(int x0, int x1) {
        first = std::min(first, x0);
        last = x1;
    }
};

// Pixel x skipped: zero unless known to be zero already.
inline bool mayBeNonzero(const WarpRow& r, int x) {
    return x >= r.zeroLo && x <= r.zeroHi;
}

// RGBA filter accumulator: acc += w * t per channel, then the clamps (Catmull-Rom overshoots:
// premultiplied colour within [0, alpha], alpha within [0, 1]).
#if defined(__SSE2__)
struct Acc {
    __m128 v = _mm_setzero_ps();
    void add(float w, const float* t) {
        v = _mm_add_ps(v, _mm_mul_ps(_mm_set1_ps(w), _mm_loadu_ps(t)));
    }
    void store(float* p) const {
        // std::clamp(x, lo, hi) is (x < lo ? lo : hi < x ? hi : x) = minps(hi, maxps(lo, x)),
        // NaN and signed zeros included.
        const __m128 zero = _mm_setzero_ps();
        const __m128 a = _mm_shuffle_ps(v, v, _MM_SHUFFLE(3, 3, 3, 3));
        const __m128 alpha = _mm_min_ps(_mm_set1_ps(1.0f), _mm_max_ps(zero, a));
        // Upper bounds (alpha, alpha, alpha, 1): the alpha lane's own clamp gives alpha again.
        const __m128 lane3 = _mm_castsi128_ps(_mm_set_epi32(-1, 0, 0, 0));
        const __m128 hi =
            _mm_or_ps(_mm_andnot_ps(lane3, alpha), _mm_and_ps(lane3, _mm_set1_ps(1.0f)));
        _mm_storeu_ps(p, _mm_min_ps(hi, _mm_max_ps(zero, v)));
    }
};
inline void storeZero(float* p) {
    _mm_storeu_ps(p, _mm_setzero_ps());
}
#else
struct Acc {
    float v[4] = {0, 0, 0, 0};
    void add(float w, const float* t) {
        for (int c = 0; c < 4; ++c) v[c] += w * t[c];
    }
    void store(float* p) const {
        p[3] = std::clamp(v[3], 0.0f, 1.0f);
        for (int c = 0; c < 3; ++c) p[c] = std::clamp(v[c], 0.0f, p[3]);
    }
};
inline void storeZero(float* p) {
    p[0] = p[1] = p[2] = p[3] = 0.0f;
}
#endif

// Output pixels [x0, x1] of a row, one at a time (the portable loop). Interior: every tap of every
// pixel lies inside the intermediate image (0 <= u, v, so floor is truncation, and no bounds
// checks). Instantiated for all four combinations.
template <bool Bilinear, bool Interior>
void warpSpanScalar(const WarpRow& r, float* orow, int x0, int x1, Drawn& drawn);

#if defined(__SSE2__)
// Interior pixels [x0, x1], two at a time, the last odd one by warpSpanScalar<Bilinear, true>.
template <bool Bilinear>
void warpInteriorSse2(const WarpRow& r, float* orow, int x0, int x1, Drawn& drawn);
#endif

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define FSW_HAVE_AVX2_WARP 1
// Interior pixels from x0 on, four at a time; returns the first pixel not done (fewer than four
// left). Compiled for AVX2 (target attribute): call only when avx2Enabled().
template <bool Bilinear>
__attribute__((target("avx2"))) int warpInteriorAvx2(const WarpRow& r, float* orow, int x0, int x1,
                                                     Drawn& drawn);
#endif

}  // namespace fsw::warp
