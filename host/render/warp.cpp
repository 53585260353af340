// Intermediate image -> final image.
#include "render/warp.hpp"

#include <algorithm>
#include <cmath>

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

}  // namespace

Image warpImage(const Image& inter, const ShearWarp& sw, int width, int height, WarpFilter filter,
                int threads, std::array<double, 2> uvScale) {
    Image out(width, height);
    // Inverse warp is affine: (u, v) = A (x, y) + b, scaled for a zoomed intermediate image.
    const std::array<double, 6> A = sw.inverseWarpAffine();
    const double a00 = A[0] * uvScale[0], a01 = A[1] * uvScale[0];
    const double a10 = A[2] * uvScale[1], a11 = A[3] * uvScale[1];
    const double b0 = A[4] * uvScale[0], b1 = A[5] * uvScale[1];
    const int W = inter.width(), H = inter.height();
    parallelFor(height, threads, 4, [&](int64_t y0, int64_t y1) {
        for (int64_t y = y0; y < y1; ++y)
            for (int x = 0; x < width; ++x) {
                const double u = a00 * x + a01 * double(y) + b0;
                const double v = a10 * x + a11 * double(y) + b1;
                if (u < -2 || v < -2 || u > W + 1 || v > H + 1) continue;
                const int iu = int(std::floor(u)), iv = int(std::floor(v));
                const float fu = float(u - iu), fv = float(v - iv);
                float acc[4] = {0, 0, 0, 0};
                if (filter == WarpFilter::Bilinear) {
                    const float wu[2] = {1 - fu, fu}, wv[2] = {1 - fv, fv};
                    for (int dy = 0; dy < 2; ++dy)
                        for (int dx = 0; dx < 2; ++dx) {
                            const float* t = texel(inter, iu + dx, iv + dy);
                            const float w = wu[dx] * wv[dy];
                            for (int c = 0; c < 4; ++c) acc[c] += w * t[c];
                        }
                } else {
                    float wu[4], wv[4];
                    catmullRom(fu, wu);
                    catmullRom(fv, wv);
                    for (int dy = 0; dy < 4; ++dy)
                        for (int dx = 0; dx < 4; ++dx) {
                            const float* t = texel(inter, iu + dx - 1, iv + dy - 1);
                            const float w = wu[dx] * wv[dy];
                            for (int c = 0; c < 4; ++c) acc[c] += w * t[c];
                        }
                }
                // Catmull-Rom overshoots: keep premultiplied colour within [0, alpha].
                float* p = out.at(x, int(y));
                p[3] = std::clamp(acc[3], 0.0f, 1.0f);
                for (int c = 0; c < 3; ++c) p[c] = std::clamp(acc[c], 0.0f, p[3]);
            }
    });
    return out;
}

}  // namespace fsw
