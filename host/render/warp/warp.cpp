// Intermediate image -> final image; output pixels that cannot reach the intermediate image, or
// whose filter taps all fall on its zero parts, are left zero without filtering.
//
// Per output row, the span of pixels whose (u, v) can reach the intermediate image is computed
// first (clipSpan); pixels outside it are zeroed, but only where the image may be nonzero: a
// fresh image is zero already, and a reused one whose record of nonzero spans is known
// (ImageSpanAccess::knownSpans, kept by the last warp into it) is zeroed only within them.
// Inside it each
// pixel's floor(v) selects a precomputed, conservative range of floor(u) whose taps can touch
// nonzero texels (the per-row extents dilated by the filter's footprint); pixels outside that range
// are zero, the others are filtered. Filtering a pixel whose taps are all zero gives +0 exactly, so
// the conservative test changes no result. The per-row extents come from the intermediate image's
// own record where its writer kept one (the AVX2 compositors), else from a scan. Each output row's
// span of filtered pixels is recorded. The filter sums run in the same order as a plain per-pixel
// loop (w = wu[dx] * wv[dy], acc += w * t, dy outer, dx inner), four channels at a time with SSE2
// where available.
#include "render/warp/warp.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "util/image_spans.hpp"
#include "util/parallel.hpp"
#include "util/simd.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#endif

namespace fsw {

namespace {

// Catmull-Rom weights for fractional offset t in [0, 1) of taps -1, 0, 1, 2.
inline void catmullRom(float t, float w[4]) {
    const float t2 = t * t, t3 = t2 * t;
    w[0] = 0.5f * (-t3 + 2 * t2 - t);
    w[1] = 0.5f * (3 * t3 - 5 * t2 + 2);
    w[2] = 0.5f * (-3 * t3 + 4 * t2 + t);
    w[3] = 0.5f * (t3 - t2);
}

inline const float* texel(const Image& img, int x, int y) {
    static const float zero[4] = {0, 0, 0, 0};
    if (x < 0 || y < 0 || x >= img.width() || y >= img.height()) return zero;
    return img.at(x, y);
}

// Narrows [xa, xb] to the integers x with lo <= a x + c <= hi, plus one on each side.
inline void clipSpan(double a, double c, double lo, double hi, int& xa, int& xb) {
    if (std::abs(a) < 1e-12) {
        if (c < lo - 1e-6 || c > hi + 1e-6) xb = xa - 1;
        return;
    }
    double t0 = (lo - c) / a, t1 = (hi - c) / a;
    if (t0 > t1) std::swap(t0, t1);
    if (!(t1 >= double(xa) - 1) || !(t0 <= double(xb) + 1)) {
        xb = xa - 1;
        return;
    }
    t0 = std::max(t0, double(xa));
    t1 = std::min(t1, double(xb));
    xa = std::max(xa, int(std::floor(t0)) - 1);
    xb = std::min(xb, int(std::ceil(t1)) + 1);
}

// floor(t) for t in [-2, W + 1] (no libm call without SSE4.1).
inline int floorInt(double t) {
    const int i = int(t);
    return i - (double(i) > t ? 1 : 0);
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

// The first x in [xa, xb + 1] where pred holds, for a predicate false then true on [xa, xb].
template <class Pred>
int firstTrue(int xa, int xb, Pred pred) {
    int lo = xa, hi = xb + 1;
    while (lo < hi) {
        const int m = lo + (hi - lo) / 2;
        if (pred(m))
            hi = m;
        else
            lo = m + 1;
    }
    return lo;
}

// Narrows [xa, xb] to the x with lo <= g(x) < hi, where g(x) = (a x + c) + d as computed per
// pixel (monotone in x: each rounding step is).
inline void narrowSpan(double a, double c, double d, double lo, double hi, int& xa, int& xb) {
    if (xa > xb) return;
    auto g = [=](int x) { return a * x + c + d; };
    int s, e;
    if (a >= 0) {
        s = firstTrue(xa, xb, [&](int x) { return g(x) >= lo; });
        e = firstTrue(xa, xb, [&](int x) { return g(x) >= hi; }) - 1;
    } else {
        s = firstTrue(xa, xb, [&](int x) { return g(x) < hi; });
        e = firstTrue(xa, xb, [&](int x) { return g(x) < lo; }) - 1;
    }
    xa = s;
    xb = e;
}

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

// Output pixels [x0, x1] of a row. Interior: every tap of every pixel lies inside the
// intermediate image (0 <= u, v, so floor is truncation, and no bounds checks).
template <bool Bilinear, bool Interior>
void warpSpan(const WarpRow& r, float* orow, int x0, int x1, Drawn& drawn) {
    const double a00 = r.a00, a10 = r.a10, cu = r.cu, cv = r.cv, b0 = r.b0, b1 = r.b1;
    const double uMax = r.W + 1, vMax = r.H + 1;
    const int W = r.W, H = r.H;
    const std::size_t stride = r.stride;
    const float* const inter = r.inter;
    const std::array<int, 2>* const reach = r.reach + r.reachPad;
    for (int x = x0; x <= x1; ++x) {
        const double u = a00 * x + cu + b0;
        const double v = a10 * x + cv + b1;
        float* const p = orow + std::size_t(x) * 4;
        if (!Interior && (u < -2 || v < -2 || u > uMax || v > vMax)) {
            if (mayBeNonzero(r, x)) storeZero(p);
            continue;
        }
        const int iu = Interior ? int(u) : floorInt(u), iv = Interior ? int(v) : floorInt(v);
        const std::array<int, 2> rc = reach[iv];
        if (iu < rc[0] || iu > rc[1]) {  // every tap on zero texels
            if (mayBeNonzero(r, x)) storeZero(p);
            continue;
        }
        drawn.add(x, x);
        const float fu = float(u - iu), fv = float(v - iv);
        Acc acc;
        if (Bilinear) {
            const float wu[2] = {1 - fu, fu}, wv[2] = {1 - fv, fv};
            if (Interior || (iu >= 0 && iv >= 0 && iu + 1 < W && iv + 1 < H)) {
                const float* t = inter + std::size_t(iv) * stride + std::size_t(iu) * 4;
                acc.add(wu[0] * wv[0], t);
                acc.add(wu[1] * wv[0], t + 4);
                acc.add(wu[0] * wv[1], t + stride);
                acc.add(wu[1] * wv[1], t + stride + 4);
            } else {
                for (int dy = 0; dy < 2; ++dy)
                    for (int dx = 0; dx < 2; ++dx)
                        acc.add(wu[dx] * wv[dy], texel(*r.interImage, iu + dx, iv + dy));
            }
        } else {
            float wu[4], wv[4];
            catmullRom(fu, wu);
            catmullRom(fv, wv);
            if (Interior || (iu >= 1 && iv >= 1 && iu + 2 < W && iv + 2 < H)) {
                const float* t = inter + std::size_t(iv - 1) * stride + std::size_t(iu - 1) * 4;
                for (int dy = 0; dy < 4; ++dy, t += stride)
                    for (int dx = 0; dx < 4; ++dx) acc.add(wu[dx] * wv[dy], t + dx * 4);
            } else {
                for (int dy = 0; dy < 4; ++dy)
                    for (int dx = 0; dx < 4; ++dx)
                        acc.add(wu[dx] * wv[dy], texel(*r.interImage, iu + dx - 1, iv + dy - 1));
            }
        }
        acc.store(p);
    }
}

#if defined(__SSE2__)
// acc += w * t with the weight in lane `L` of `w`.
template <int L>
inline __m128 addTap(__m128 acc, __m128 w, const float* t) {
    return _mm_add_ps(acc,
                      _mm_mul_ps(_mm_shuffle_ps(w, w, _MM_SHUFFLE(L, L, L, L)), _mm_loadu_ps(t)));
}

// Bilinear: wts = {wu0 wv0, wu1 wv0, wu0 wv1, wu1 wv1}, taps in that order.
inline __m128 bilinearSum(__m128 wts, const float* t, std::size_t stride) {
    __m128 acc = addTap<0>(_mm_setzero_ps(), wts, t);
    acc = addTap<1>(acc, wts, t + 4);
    acc = addTap<2>(acc, wts, t + stride);
    return addTap<3>(acc, wts, t + stride + 4);
}

// Catmull-Rom: taps from t (offset (-1, -1)); wu = {wu0..wu3}, wv likewise.
inline __m128 catmullRomSum(__m128 wu, __m128 wv, const float* t, std::size_t stride) {
    __m128 acc = _mm_setzero_ps();
    for (int dy = 0; dy < 4; ++dy, t += stride) {
        const float wvy =
            _mm_cvtss_f32(dy == 0   ? wv
                          : dy == 1 ? _mm_shuffle_ps(wv, wv, _MM_SHUFFLE(1, 1, 1, 1))
                          : dy == 2 ? _mm_shuffle_ps(wv, wv, _MM_SHUFFLE(2, 2, 2, 2))
                                    : _mm_shuffle_ps(wv, wv, _MM_SHUFFLE(3, 3, 3, 3)));
        const __m128 w = _mm_mul_ps(wu, _mm_set1_ps(wvy));  // wu[dx] * wv[dy]
        acc = addTap<0>(acc, w, t);
        acc = addTap<1>(acc, w, t + 4);
        acc = addTap<2>(acc, w, t + 8);
        acc = addTap<3>(acc, w, t + 12);
    }
    return acc;
}

// Two Catmull-Rom sums at once (independent chains, each in catmullRomSum's order).
inline void catmullRomSum2(__m128 wuA, __m128 wvA, const float* tA, __m128 wuB, __m128 wvB,
                           const float* tB, std::size_t stride, __m128& accA, __m128& accB) {
    __m128 a = _mm_setzero_ps(), b = _mm_setzero_ps();
    alignas(16) float wvs[8];
    _mm_store_ps(wvs, wvA);
    _mm_store_ps(wvs + 4, wvB);
    for (int dy = 0; dy < 4; ++dy, tA += stride, tB += stride) {
        const __m128 wa = _mm_mul_ps(wuA, _mm_set1_ps(wvs[dy]));
        const __m128 wb = _mm_mul_ps(wuB, _mm_set1_ps(wvs[4 + dy]));
        a = addTap<0>(a, wa, tA);
        b = addTap<0>(b, wb, tB);
        a = addTap<1>(a, wa, tA + 4);
        b = addTap<1>(b, wb, tB + 4);
        a = addTap<2>(a, wa, tA + 8);
        b = addTap<2>(b, wb, tB + 8);
        a = addTap<3>(a, wa, tA + 12);
        b = addTap<3>(b, wb, tB + 12);
    }
    accA = a;
    accB = b;
}

// Interior pixels [x0, x1], two at a time: the coordinates in double lanes, the weights of
// both pixels together; the same operations per value as warpSpan<Bilinear, true>.
template <bool Bilinear>
void warpSpanInterior2(const WarpRow& r, float* orow, int x0, int x1, Drawn& drawn) {
    const __m128d a00 = _mm_set1_pd(r.a00), a10 = _mm_set1_pd(r.a10);
    const __m128d cu = _mm_set1_pd(r.cu), cv = _mm_set1_pd(r.cv);
    const __m128d b0 = _mm_set1_pd(r.b0), b1 = _mm_set1_pd(r.b1);
    const std::size_t stride = r.stride;
    const float* const inter = r.inter;
    const std::array<int, 2>* const reach = r.reach + r.reachPad;
    const __m128 one = _mm_set1_ps(1.0f);
    int x = x0;
    for (; x + 1 <= x1; x += 2) {
        const __m128d xv = _mm_set_pd(double(x + 1), double(x));
        const __m128d u = _mm_add_pd(_mm_add_pd(_mm_mul_pd(a00, xv), cu), b0);
        const __m128d v = _mm_add_pd(_mm_add_pd(_mm_mul_pd(a10, xv), cv), b1);
        const __m128i iu = _mm_cvttpd_epi32(u), iv = _mm_cvttpd_epi32(v);  // floor: u, v >= 0
        const __m128 fu = _mm_cvtpd_ps(_mm_sub_pd(u, _mm_cvtepi32_pd(iu)));
        const __m128 fv = _mm_cvtpd_ps(_mm_sub_pd(v, _mm_cvtepi32_pd(iv)));
        const __m128 f = _mm_movelh_ps(fu, fv);  // fu_a, fu_b, fv_a, fv_b
        alignas(16) int ii[4];
        _mm_store_si128(reinterpret_cast<__m128i*>(ii), _mm_unpacklo_epi64(iu, iv));
        __m128 w[4];  // Bilinear: weights of pixel a, b; Catmull-Rom: wu_a, wu_b, wv_a, wv_b
        if (Bilinear) {
            const __m128 g = _mm_sub_ps(one, f);      // 1 - f
            const __m128 lo = _mm_unpacklo_ps(g, f);  // 1-fu_a, fu_a, 1-fu_b, fu_b
            const __m128 hi = _mm_unpackhi_ps(g, f);  // 1-fv_a, fv_a, 1-fv_b, fv_b
            w[0] = _mm_mul_ps(_mm_shuffle_ps(lo, lo, _MM_SHUFFLE(1, 0, 1, 0)),
                              _mm_shuffle_ps(hi, hi, _MM_SHUFFLE(1, 1, 0, 0)));
            w[1] = _mm_mul_ps(_mm_shuffle_ps(lo, lo, _MM_SHUFFLE(3, 2, 3, 2)),
                              _mm_shuffle_ps(hi, hi, _MM_SHUFFLE(3, 3, 2, 2)));
        } else {
            // catmullRom() on the four lanes, then a transpose to per-pixel weight vectors.
            const __m128 half = _mm_set1_ps(0.5f);
            const __m128 t2 = _mm_mul_ps(f, f), t3 = _mm_mul_ps(t2, f);
            const __m128 negT3 = _mm_xor_ps(t3, _mm_set1_ps(-0.0f));  // -t3
            w[0] = _mm_mul_ps(half,
                              _mm_sub_ps(_mm_add_ps(negT3, _mm_mul_ps(_mm_set1_ps(2.0f), t2)), f));
            w[1] = _mm_mul_ps(half, _mm_add_ps(_mm_sub_ps(_mm_mul_ps(_mm_set1_ps(3.0f), t3),
                                                          _mm_mul_ps(_mm_set1_ps(5.0f), t2)),
                                               _mm_set1_ps(2.0f)));
            w[2] = _mm_mul_ps(half, _mm_add_ps(_mm_add_ps(_mm_mul_ps(_mm_set1_ps(-3.0f), t3),
                                                          _mm_mul_ps(_mm_set1_ps(4.0f), t2)),
                                               f));
            w[3] = _mm_mul_ps(half, _mm_sub_ps(t3, t2));
            _MM_TRANSPOSE4_PS(w[0], w[1], w[2], w[3]);
        }
        if (!Bilinear) {
            const std::array<int, 2> ra = reach[ii[2]], rb = reach[ii[3]];
            if (ii[0] >= ra[0] && ii[0] <= ra[1] && ii[1] >= rb[0] && ii[1] <= rb[1]) {
                Acc accA, accB;
                catmullRomSum2(w[0], w[2],
                               inter + std::size_t(ii[2] - 1) * stride + std::size_t(ii[0] - 1) * 4,
                               w[1], w[3],
                               inter + std::size_t(ii[3] - 1) * stride + std::size_t(ii[1] - 1) * 4,
                               stride, accA.v, accB.v);
                accA.store(orow + std::size_t(x) * 4);
                accB.store(orow + std::size_t(x + 1) * 4);
                drawn.add(x, x + 1);
                continue;
            }
        }
        for (int k = 0; k < 2; ++k) {
            float* const p = orow + std::size_t(x + k) * 4;
            const int pu = ii[k], pv = ii[2 + k];
            const std::array<int, 2> rc = reach[pv];
            if (pu < rc[0] || pu > rc[1]) {  // every tap on zero texels
                if (mayBeNonzero(r, x + k)) storeZero(p);
                continue;
            }
            drawn.add(x + k, x + k);
            Acc acc;
            if (Bilinear)
                acc.v = bilinearSum(w[k], inter + std::size_t(pv) * stride + std::size_t(pu) * 4,
                                    stride);
            else
                acc.v = catmullRomSum(
                    w[k], w[2 + k], inter + std::size_t(pv - 1) * stride + std::size_t(pu - 1) * 4,
                    stride);
            acc.store(p);
        }
    }
    if (x <= x1) warpSpan<Bilinear, true>(r, orow, x, x1, drawn);
}
#endif

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define FSW_HAVE_AVX2_WARP 1

// Acc::store's clamps (alpha to [0, 1], colour to [0, alpha]) of two pixels, then the store.
__attribute__((target("avx2"))) inline void storeClamped2(float* p, __m256 acc) {
    const __m256 zero = _mm256_setzero_ps(), ones = _mm256_set1_ps(1.0f);
    const __m256 alpha = _mm256_min_ps(ones, _mm256_max_ps(zero, _mm256_permute_ps(acc, 0xFF)));
    const __m256 hi = _mm256_blend_ps(alpha, ones, 0x88);
    _mm256_storeu_ps(p, _mm256_min_ps(hi, _mm256_max_ps(zero, acc)));
}

// Interior pixels from x0 on, four at a time (AVX2: two pixels per register), the same
// operations per value as warpSpanInterior2. A group whose pixels all miss the reach table is
// zero; any other group is filtered whole (a pixel whose taps are all zero filters to +0,
// what storeZero writes). Returns the first pixel not done (fewer than four left).
template <bool Bilinear>
__attribute__((target("avx2"))) int warpInteriorAvx2(const WarpRow& r, float* orow, int x0, int x1,
                                                     Drawn& drawn) {
    const __m256d a00 = _mm256_set1_pd(r.a00), a10 = _mm256_set1_pd(r.a10);
    const __m256d cu = _mm256_set1_pd(r.cu), cv = _mm256_set1_pd(r.cv);
    const __m256d b0 = _mm256_set1_pd(r.b0), b1 = _mm256_set1_pd(r.b1);
    const __m256d step = _mm256_setr_pd(0, 1, 2, 3);
    const std::size_t stride = r.stride;
    const float* const inter = r.inter;
    const std::array<int, 2>* const reach = r.reach + r.reachPad;
    const __m256 zero = _mm256_setzero_ps();
    int x = x0;
    for (; x + 3 <= x1; x += 4) {
        const __m256d xv = _mm256_add_pd(_mm256_set1_pd(double(x)), step);
        const __m256d u = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(a00, xv), cu), b0);
        const __m256d v = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(a10, xv), cv), b1);
        const __m128i iu = _mm256_cvttpd_epi32(u), iv = _mm256_cvttpd_epi32(v);  // u, v >= 0
        alignas(16) int pu[4], pv[4];
        _mm_store_si128(reinterpret_cast<__m128i*>(pu), iu);
        _mm_store_si128(reinterpret_cast<__m128i*>(pv), iv);
        bool any = false;
        for (int k = 0; k < 4; ++k) {
            const std::array<int, 2> rc = reach[pv[k]];
            any |= pu[k] >= rc[0] && pu[k] <= rc[1];
        }
        float* const p = orow + std::size_t(x) * 4;
        if (!any) {
            if (x + 3 >= r.zeroLo && x <= r.zeroHi) {
                _mm256_storeu_ps(p, zero);
                _mm256_storeu_ps(p + 8, zero);
            }
            continue;
        }
        drawn.add(x, x + 3);
        const __m128 fu = _mm256_cvtpd_ps(_mm256_sub_pd(u, _mm256_cvtepi32_pd(iu)));
        const __m128 fv = _mm256_cvtpd_ps(_mm256_sub_pd(v, _mm256_cvtepi32_pd(iv)));
        if (Bilinear) {
            const __m128 one = _mm_set1_ps(1.0f);
            const __m128 gu = _mm_sub_ps(one, fu), gv = _mm_sub_ps(one, fv);
            // wu[dx] * wv[dy] of the four pixels, one vector per tap.
            const __m256 w[4] = {_mm256_castps128_ps256(_mm_mul_ps(gu, gv)),
                                 _mm256_castps128_ps256(_mm_mul_ps(fu, gv)),
                                 _mm256_castps128_ps256(_mm_mul_ps(gu, fv)),
                                 _mm256_castps128_ps256(_mm_mul_ps(fu, fv))};
            for (int pair = 0; pair < 2; ++pair) {
                const __m256i sel =
                    _mm256_setr_epi32(2 * pair, 2 * pair, 2 * pair, 2 * pair, 2 * pair + 1,
                                      2 * pair + 1, 2 * pair + 1, 2 * pair + 1);
                const float* ta =
                    inter + std::size_t(pv[2 * pair]) * stride + std::size_t(pu[2 * pair]) * 4;
                const float* tb = inter + std::size_t(pv[2 * pair + 1]) * stride +
                                  std::size_t(pu[2 * pair + 1]) * 4;
                const std::size_t off[4] = {0, 4, stride, stride + 4};
                __m256 acc = zero;
                for (int t = 0; t < 4; ++t)
                    acc = _mm256_add_ps(
                        acc, _mm256_mul_ps(_mm256_permutevar8x32_ps(w[t], sel),
                                           _mm256_loadu2_m128(tb + off[t], ta + off[t])));
                storeClamped2(p + 8 * pair, acc);
            }
        } else {
            // catmullRom() on eight lanes (fu of the four pixels, then fv), then per 128-bit
            // half a transpose: pixel k's wu in the low half of wk, its wv in the high half.
            const __m256 f = _mm256_set_m128(fv, fu);
            const __m256 half = _mm256_set1_ps(0.5f);
            const __m256 t2 = _mm256_mul_ps(f, f), t3 = _mm256_mul_ps(t2, f);
            const __m256 negT3 = _mm256_xor_ps(t3, _mm256_set1_ps(-0.0f));
            const __m256 c0 = _mm256_mul_ps(
                half,
                _mm256_sub_ps(_mm256_add_ps(negT3, _mm256_mul_ps(_mm256_set1_ps(2.0f), t2)), f));
            const __m256 c1 = _mm256_mul_ps(
                half, _mm256_add_ps(_mm256_sub_ps(_mm256_mul_ps(_mm256_set1_ps(3.0f), t3),
                                                  _mm256_mul_ps(_mm256_set1_ps(5.0f), t2)),
                                    _mm256_set1_ps(2.0f)));
            const __m256 c2 = _mm256_mul_ps(
                half, _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(_mm256_set1_ps(-3.0f), t3),
                                                  _mm256_mul_ps(_mm256_set1_ps(4.0f), t2)),
                                    f));
            const __m256 c3 = _mm256_mul_ps(half, _mm256_sub_ps(t3, t2));
            const __m256 lo01 = _mm256_unpacklo_ps(c0, c1), lo23 = _mm256_unpacklo_ps(c2, c3);
            const __m256 hi01 = _mm256_unpackhi_ps(c0, c1), hi23 = _mm256_unpackhi_ps(c2, c3);
            const __m256 wk[4] = {_mm256_shuffle_ps(lo01, lo23, _MM_SHUFFLE(1, 0, 1, 0)),
                                  _mm256_shuffle_ps(lo01, lo23, _MM_SHUFFLE(3, 2, 3, 2)),
                                  _mm256_shuffle_ps(hi01, hi23, _MM_SHUFFLE(1, 0, 1, 0)),
                                  _mm256_shuffle_ps(hi01, hi23, _MM_SHUFFLE(3, 2, 3, 2))};
            for (int pair = 0; pair < 2; ++pair) {
                const int ka = 2 * pair, kb = ka + 1;
                const __m256 wu = _mm256_permute2f128_ps(wk[ka], wk[kb], 0x20);
                const __m256 wv = _mm256_permute2f128_ps(wk[ka], wk[kb], 0x31);
                const float* ta =
                    inter + std::size_t(pv[ka] - 1) * stride + std::size_t(pu[ka] - 1) * 4;
                const float* tb =
                    inter + std::size_t(pv[kb] - 1) * stride + std::size_t(pu[kb] - 1) * 4;
                __m256 acc = zero;
                for (int dy = 0; dy < 4; ++dy, ta += stride, tb += stride) {
                    // wu[dx] * wv[dy] per half, then each dx's weight across its half.
                    const __m256 w =
                        _mm256_mul_ps(wu, _mm256_permutevar_ps(wv, _mm256_set1_epi32(dy)));
                    for (int dx = 0; dx < 4; ++dx)
                        acc = _mm256_add_ps(
                            acc, _mm256_mul_ps(_mm256_permutevar_ps(w, _mm256_set1_epi32(dx)),
                                               _mm256_loadu2_m128(tb + 4 * dx, ta + 4 * dx)));
                }
                storeClamped2(p + 8 * pair, acc);
            }
        }
    }
    return x;
}
#endif

template <bool Bilinear>
void warpRow(const WarpRow& r, float* orow, int xa, int xb, Drawn& drawn) {
    // Interior pixels: taps iu + tapLo..tapHi inside [0, W), i.e. -tapLo <= u < W - tapHi.
    const double lo = Bilinear ? 0 : 1, hiU = r.W - (Bilinear ? 1 : 2),
                 hiV = r.H - (Bilinear ? 1 : 2);
    int ia = xa, ib = xb;
    narrowSpan(r.a00, r.cu, r.b0, lo, hiU, ia, ib);
    narrowSpan(r.a10, r.cv, r.b1, lo, hiV, ia, ib);
    if (ia > ib) {
        warpSpan<Bilinear, false>(r, orow, xa, xb, drawn);
        return;
    }
    warpSpan<Bilinear, false>(r, orow, xa, ia - 1, drawn);
#if defined(FSW_HAVE_AVX2_WARP)
    if (avx2Enabled()) ia = warpInteriorAvx2<Bilinear>(r, orow, ia, ib, drawn);
#endif
#if defined(__SSE2__)
    warpSpanInterior2<Bilinear>(r, orow, ia, ib, drawn);
#else
    warpSpan<Bilinear, true>(r, orow, ia, ib, drawn);
#endif
    warpSpan<Bilinear, false>(r, orow, ib + 1, xb, drawn);
}

}  // namespace

Image warpImage(const Image& inter, const ShearWarp& sw, int width, int height, WarpFilter filter,
                int threads, std::array<double, 2> uvScale) {
    Image out;
    warpImageInto(out, inter, sw, width, height, filter, threads, uvScale);
    return out;
}

void warpImageInto(Image& out, const Image& inter, const ShearWarp& sw, int width, int height,
                   WarpFilter filter, int threads, std::array<double, 2> uvScale) {
    // A fresh image is zero; a reused one gets its unreached pixels zeroed row by row, where
    // its record says they may be nonzero (everywhere when it has none).
    const bool reused = out.width() == width && out.height() == height;
    const bool recorded = reused && ImageSpanAccess::knownSpans(out);
    if (!reused) out = Image(width, height);
    // Inverse warp is affine: (u, v) = A (x, y) + b, scaled for a zoomed intermediate image.
    const std::array<double, 6> A = sw.inverseWarpAffine();
    const double a00 = A[0] * uvScale[0], a01 = A[1] * uvScale[0];
    const double a10 = A[2] * uvScale[1], a11 = A[3] * uvScale[1];
    const double b0 = A[4] * uvScale[0], b1 = A[5] * uvScale[1];
    const int W = inter.width(), H = inter.height();
    const bool bilinear = filter == WarpFilter::Bilinear;
    // Columns [lo, hi] of each intermediate row outside which it is all zero: the image's own
    // record, else a scan.
    const std::vector<std::array<int, 2>>* known = ImageSpanAccess::knownSpans(inter);
    std::vector<std::array<int, 2>> scanned;
    if (!known) scanned.assign(std::size_t(H), {W, -1});
    if (!known)
        parallelFor(H, threads, 16, [&](int64_t r0, int64_t r1) {
            for (int64_t r = r0; r < r1; ++r) {
                const float* row = inter.at(0, int(r));
                auto nonzero = [&](int x) {
                    const float* p = row + std::size_t(x) * 4;
                    return p[0] != 0 || p[1] != 0 || p[2] != 0 || p[3] != 0;
                };
                int lo = 0, hi = W - 1;
                while (lo < W && !nonzero(lo)) ++lo;
                while (hi > lo && !nonzero(hi)) --hi;
                if (lo < W) scanned[std::size_t(r)] = {lo, hi};
            }
        });
    const std::vector<std::array<int, 2>>& extent = known ? *known : scanned;
    const int tapLo = bilinear ? 0 : -1, tapHi = bilinear ? 1 : 2;  // taps iu + tapLo..tapHi
    // reach[iv + kPad]: the floor(u) whose taps (rows iv + tapLo..tapHi) can touch a nonzero
    // texel lie in [lo, hi] (the hull of the dilated extents; empty when lo > hi).
    // floor(v) lies in [-2, H + 1] for the pixels tested.
    constexpr int kPad = 3;
    std::vector<std::array<int, 2>> reach(std::size_t(H + 2 * kPad));
    for (int iv = -kPad; iv < H + kPad; ++iv) {
        int lo = W + 8, hi = -8;
        for (int r = std::max(0, iv + tapLo); r <= std::min(H - 1, iv + tapHi); ++r) {
            const auto& e = extent[std::size_t(r)];
            if (e[0] > e[1]) continue;
            lo = std::min(lo, e[0] - tapHi);
            hi = std::max(hi, e[1] - tapLo);
        }
        reach[std::size_t(iv + kPad)] = {lo, hi};
    }
    WarpRow base{};
    base.inter = inter.pixels().data();
    base.interImage = &inter;
    base.W = W;
    base.H = H;
    base.stride = std::size_t(W) * 4;
    base.reach = reach.data();
    base.reachPad = kPad;
    base.a00 = a00;
    base.a10 = a10;
    base.b0 = b0;
    base.b1 = b1;
    // The record of the output's nonzero spans: read per row (the last frame's), rewritten in
    // place with this frame's, declared known when every row is done.
    std::vector<std::array<int, 2>>& spans = ImageSpanAccess::spans(out);
    float* const outData = ImageSpanAccess::pixels(out);
    parallelFor(height, threads, 4, [&](int64_t y0, int64_t y1) {
        WarpRow r = base;
        for (int64_t y = y0; y < y1; ++y) {
            float* const orow = outData + std::size_t(y) * std::size_t(width) * 4;
            std::array<int, 2>& span = spans[std::size_t(y)];
            const std::array<int, 2> before = !reused    ? std::array<int, 2>{0, -1}
                                              : recorded ? span
                                                         : std::array<int, 2>{0, width - 1};
            r.zeroLo = std::max(before[0], 0);
            r.zeroHi = std::min(before[1], width - 1);
            r.cu = a01 * double(y);
            r.cv = a11 * double(y);
            // Pixels whose (u, v) can reach the intermediate image, widened by one pixel
            // against rounding (the per-pixel tests decide).
            int xa = 0, xb = width - 1;
            clipSpan(a00, r.cu + b0, -2, W + 1, xa, xb);
            clipSpan(a10, r.cv + b1, -2, H + 1, xa, xb);
            // Zero the pixels [lo, hi] outside the span that may be nonzero.
            auto zero = [&](int lo, int hi) {
                lo = std::max(lo, r.zeroLo);
                hi = std::min(hi, r.zeroHi);
                if (lo <= hi)
                    std::memset(orow + std::size_t(lo) * 4, 0,
                                std::size_t(hi - lo + 1) * 4 * sizeof(float));
            };
            Drawn drawn;
            if (xa > xb) {
                zero(0, width - 1);
            } else {
                zero(0, xa - 1);
                zero(xb + 1, width - 1);
                if (bilinear)
                    warpRow<true>(r, orow, xa, xb, drawn);
                else
                    warpRow<false>(r, orow, xa, xb, drawn);
            }
            span = drawn.last < 0 ? std::array<int, 2>{0, -1}
                                  : std::array<int, 2>{drawn.first, drawn.last};
        }
    });
    ImageSpanAccess::declareKnown(out);
}

}  // namespace fsw
