// Intermediate image -> final image; output pixels that cannot reach the intermediate image, or
// whose filter taps all fall on its zero parts, are left zero without filtering.
#include "render/warp.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "util/parallel.hpp"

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

}  // namespace

Image warpImage(const Image& inter, const ShearWarp& sw, int width, int height, WarpFilter filter,
                int threads, std::array<double, 2> uvScale) {
    Image out;
    warpImageInto(out, inter, sw, width, height, filter, threads, uvScale);
    return out;
}

void warpImageInto(Image& out, const Image& inter, const ShearWarp& sw, int width, int height,
                   WarpFilter filter, int threads, std::array<double, 2> uvScale) {
    // Pixels no tap reaches stay zero.
    if (out.width() != width || out.height() != height)
        out = Image(width, height);
    else
        std::fill(out.pixels().begin(), out.pixels().end(), 0.0f);
    // Inverse warp is affine: (u, v) = A (x, y) + b, scaled for a zoomed intermediate image.
    const std::array<double, 6> A = sw.inverseWarpAffine();
    const double a00 = A[0] * uvScale[0], a01 = A[1] * uvScale[0];
    const double a10 = A[2] * uvScale[1], a11 = A[3] * uvScale[1];
    const double b0 = A[4] * uvScale[0], b1 = A[5] * uvScale[1];
    const int W = inter.width(), H = inter.height();
    const bool bilinear = filter == WarpFilter::Bilinear;
    // Columns [lo, hi] of each intermediate row outside which it is all zero: output pixels
    // whose taps all fall there stay zero (as the full filter sum of zeros would leave them).
    std::vector<std::array<int, 2>> extent(std::size_t(H), {W, -1});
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
            if (lo < W) extent[std::size_t(r)] = {lo, hi};
        }
    });
    const int tapLo = bilinear ? 0 : -1, tapHi = bilinear ? 1 : 2;  // taps iu + tapLo..tapHi
    auto allZero = [&](int iu, int iv) {
        for (int r = std::max(0, iv + tapLo); r <= std::min(H - 1, iv + tapHi); ++r) {
            const auto& e = extent[std::size_t(r)];
            if (iu + tapHi >= e[0] && iu + tapLo <= e[1]) return false;
        }
        return true;
    };
    parallelFor(height, threads, 4, [&](int64_t y0, int64_t y1) {
        for (int64_t y = y0; y < y1; ++y) {
            // Pixels whose (u, v) can reach the intermediate image, widened by one pixel
            // against rounding (the per-pixel test below decides).
            int xa = 0, xb = width - 1;
            clipSpan(a00, a01 * double(y) + b0, -2, W + 1, xa, xb);
            clipSpan(a10, a11 * double(y) + b1, -2, H + 1, xa, xb);
            for (int x = xa; x <= xb; ++x) {
                const double u = a00 * x + a01 * double(y) + b0;
                const double v = a10 * x + a11 * double(y) + b1;
                if (u < -2 || v < -2 || u > W + 1 || v > H + 1) continue;
                const int iu = int(std::floor(u)), iv = int(std::floor(v));
                if (allZero(iu, iv)) continue;
                const float fu = float(u - iu), fv = float(v - iv);
                float acc[4] = {0, 0, 0, 0};
                if (bilinear) {
                    const float wu[2] = {1 - fu, fu}, wv[2] = {1 - fv, fv};
                    const bool inside = iu >= 0 && iv >= 0 && iu + 1 < W && iv + 1 < H;
                    for (int dy = 0; dy < 2; ++dy)
                        for (int dx = 0; dx < 2; ++dx) {
                            const float* t = inside ? inter.at(iu + dx, iv + dy)
                                                    : texel(inter, iu + dx, iv + dy);
                            const float w = wu[dx] * wv[dy];
                            for (int c = 0; c < 4; ++c) acc[c] += w * t[c];
                        }
                } else {
                    float wu[4], wv[4];
                    catmullRom(fu, wu);
                    catmullRom(fv, wv);
                    const bool inside = iu >= 1 && iv >= 1 && iu + 2 < W && iv + 2 < H;
                    for (int dy = 0; dy < 4; ++dy)
                        for (int dx = 0; dx < 4; ++dx) {
                            const float* t = inside ? inter.at(iu + dx - 1, iv + dy - 1)
                                                    : texel(inter, iu + dx - 1, iv + dy - 1);
                            const float w = wu[dx] * wv[dy];
                            for (int c = 0; c < 4; ++c) acc[c] += w * t[c];
                        }
                }
                // Catmull-Rom overshoots: keep premultiplied colour within [0, alpha].
                float* p = out.at(x, int(y));
                p[3] = std::clamp(acc[3], 0.0f, 1.0f);
                for (int c = 0; c < 3; ++c) p[c] = std::clamp(acc[c], 0.0f, p[3]);
            }
        }
    });
}

}  // namespace fsw
