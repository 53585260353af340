// Intermediate image -> final image; output pixels that cannot reach the intermediate image, or
// whose filter taps all fall on its zero parts, are left zero without filtering.
//
// Per output row, the span of pixels whose (u, v) can reach the intermediate image is computed
// first (clipSpan); pixels outside it are zeroed, but only where the image may be nonzero: a
// fresh image is zero already, and a reused one whose record of nonzero spans is known
// (ImageSpanAccess::knownSpans, kept by the last warp into it) is zeroed only within them.
// Inside it each pixel's floor(v) selects a precomputed, conservative range of floor(u) whose
// taps can touch nonzero texels (the per-row extents dilated by the filter's footprint); pixels
// outside that range are zero, the others are filtered. Filtering a pixel whose taps are all zero
// gives +0 exactly, so the conservative test changes no result. The per-row extents come from the
// intermediate image's own record where its writer kept one (the AVX2 compositors), else from a
// scan. Each output row's span of filtered pixels is recorded. The filter sums run in the same
// order as a plain per-pixel loop (w = wu[dx] * wv[dy], acc += w * t, dy outer, dx inner), four
// channels at a time with SSE2 where available.
//
// This file: the entry points, the row setup, the portable loop (warpSpanScalar) and the
// dispatch per row (warpRow): the edges by the portable loop, the interior by the AVX2 loop
// (warp_avx2.cpp) where avx2Enabled(), then the SSE2 loop (warp_sse2.cpp) or the portable one.
#include "render/warp/warp.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <vector>

#include "render/warp/warp_rows.hpp"
#include "util/image_spans.hpp"
#include "util/parallel.hpp"
#include "util/simd.hpp"

namespace fsw {

namespace warp {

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

}  // namespace

// The portable loop (warp_rows.hpp): one pixel at a time, each tested against the image and the
// reach table, its taps bounds-checked unless Interior; the SIMD loops reproduce its values.
template <bool Bilinear, bool Interior>
void warpSpanScalar(const WarpRow& r, float* orow, int x0, int x1, Drawn& drawn) {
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

// For the dispatch below and the SIMD loops' last pixels (warp_sse2.cpp).
template void warpSpanScalar<true, true>(const WarpRow&, float*, int, int, Drawn&);
template void warpSpanScalar<true, false>(const WarpRow&, float*, int, int, Drawn&);
template void warpSpanScalar<false, true>(const WarpRow&, float*, int, int, Drawn&);
template void warpSpanScalar<false, false>(const WarpRow&, float*, int, int, Drawn&);

namespace {

// One row's pixels [xa, xb]: the interior (every tap inside the intermediate image) by the
// fastest loop there is, the pixels before and after it by the portable loop.
template <bool Bilinear>
void warpRow(const WarpRow& r, float* orow, int xa, int xb, Drawn& drawn) {
    // Interior pixels: taps iu + tapLo..tapHi inside [0, W), i.e. -tapLo <= u < W - tapHi.
    const double lo = Bilinear ? 0 : 1, hiU = r.W - (Bilinear ? 1 : 2),
                 hiV = r.H - (Bilinear ? 1 : 2);
    int ia = xa, ib = xb;
    narrowSpan(r.a00, r.cu, r.b0, lo, hiU, ia, ib);
    narrowSpan(r.a10, r.cv, r.b1, lo, hiV, ia, ib);
    if (ia > ib) {
        warpSpanScalar<Bilinear, false>(r, orow, xa, xb, drawn);
        return;
    }
    warpSpanScalar<Bilinear, false>(r, orow, xa, ia - 1, drawn);
#if defined(FSW_HAVE_AVX2_WARP)
    if (avx2Enabled()) ia = warpInteriorAvx2<Bilinear>(r, orow, ia, ib, drawn);
#endif
#if defined(__SSE2__)
    warpInteriorSse2<Bilinear>(r, orow, ia, ib, drawn);
#else
    warpSpanScalar<Bilinear, true>(r, orow, ia, ib, drawn);
#endif
    warpSpanScalar<Bilinear, false>(r, orow, ib + 1, xb, drawn);
}

}  // namespace

}  // namespace warp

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
    warp::WarpRow base{};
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
        warp::WarpRow r = base;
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
            warp::clipSpan(a00, r.cu + b0, -2, W + 1, xa, xb);
            warp::clipSpan(a10, r.cv + b1, -2, H + 1, xa, xb);
            // Zero the pixels [lo, hi] outside the span that may be nonzero.
            auto zero = [&](int lo, int hi) {
                lo = std::max(lo, r.zeroLo);
                hi = std::min(hi, r.zeroHi);
                if (lo <= hi)
                    std::memset(orow + std::size_t(lo) * 4, 0,
                                std::size_t(hi - lo + 1) * 4 * sizeof(float));
            };
            warp::Drawn drawn;
            if (xa > xb) {
                zero(0, width - 1);
            } else {
                zero(0, xa - 1);
                zero(xb + 1, width - 1);
                if (bilinear)
                    warp::warpRow<true>(r, orow, xa, xb, drawn);
                else
                    warp::warpRow<false>(r, orow, xa, xb, drawn);
            }
            span = drawn.last < 0 ? std::array<int, 2>{0, -1}
                                  : std::array<int, 2>{drawn.first, drawn.last};
        }
    });
    ImageSpanAccess::declareKnown(out);
}

}  // namespace fsw
