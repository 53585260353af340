// Brute-force analytic ray casting (the reference image).
#include "fsw/reference_raycaster.hpp"

#include <algorithm>
#include <cmath>

#include "classify/shading.hpp"
#include "util/parallel.hpp"

namespace fsw {

Image renderReference(const Field& field, const TransferFunction& tf, const View& view,
                      const ReferenceOptions& opt) {
    const Dims dims = field.dims();
    const Vec3d sp = field.spacing();
    const Mat4 M = viewMatrix(view, dims, sp);
    const Mat4 Minv = inverseAffine(M);
    const double dref = std::min({sp[0], sp[1], sp[2]});
    // Ray direction in object coordinates: image depth axis mapped back.
    const Vec3 dirObj = Minv.applyLinear({0, 0, 1});
    double physLen = 0;
    for (int a = 0; a < 3; ++a) physLen += std::pow(dirObj[a] * sp[a], 2);
    physLen = std::sqrt(physLen);                 // physical length per unit of image depth
    const double dz = opt.step * dref / physLen;  // image-depth step for the requested step
    const HeadlightShader shader(opt.shading, normalMatrix(M));
    const double lo = field.hasKnownRange() ? field.knownMin() : 0.0;
    const double hi = field.hasKnownRange() ? field.knownMax() : 1.0;
    const double inv = hi > lo ? 1.0 / (hi - lo) : 0.0;
    Image out(view.width, view.height);
    parallelFor(view.height, opt.threads, 1, [&](int64_t y0, int64_t y1) {
        for (int64_t y = y0; y < y1; ++y)
            for (int x = 0; x < view.width; ++x) {
                // Ray p(z) = Minv (x, y, z): clip z to the box [0, n - 1]^3.
                const Vec3 origin = Minv.apply({double(x), double(y), 0.0});
                double t0 = -1e300, t1 = 1e300;
                bool miss = false;
                for (int a = 0; a < 3 && !miss; ++a) {
                    const double hiA = double(dims[a] - 1);
                    if (std::abs(dirObj[a]) < 1e-15) {
                        if (origin[a] < 0 || origin[a] > hiA) miss = true;
                        continue;
                    }
                    double ta = (0 - origin[a]) / dirObj[a], tb = (hiA - origin[a]) / dirObj[a];
                    if (ta > tb) std::swap(ta, tb);
                    t0 = std::max(t0, ta);
                    t1 = std::min(t1, tb);
                }
                if (miss || t0 > t1) continue;
                float* px = out.at(x, int(y));
                // Midpoint samples of equal segments covering [t0, t1].
                const int n = std::max(1, int(std::ceil((t1 - t0) / dz)));
                const double seg = (t1 - t0) / n;
                // Opacity correction exponent: this segment's physical length / dref.
                const double expo = seg * physLen / dref;
                for (int s = 0; s < n && px[3] < 0.9999f; ++s) {
                    const double z = t0 + (s + 0.5) * seg;
                    const Vec3 p{origin[0] + z * dirObj[0], origin[1] + z * dirObj[1],
                                 origin[2] + z * dirObj[2]};
                    const auto e = tf.evaluate(std::clamp((field.value(p) - lo) * inv, 0.0, 1.0));
                    if (e[3] <= 0) continue;
                    const double a = e[3] >= 1 ? 1.0 : 1.0 - std::pow(1.0 - e[3], expo);
                    float c[4] = {float(e[0] * a), float(e[1] * a), float(e[2] * a), float(a)};
                    if (opt.shading.enabled) {
                        const Vec3 g = field.gradient(p);
                        const float gf[3] = {float(g[0]), float(g[1]), float(g[2])};
                        shader.shade(gf, c);
                    }
                    const float tr = 1.0f - px[3];
                    for (int ch = 0; ch < 4; ++ch) px[ch] += tr * c[ch];
                }
            }
    });
    return out;
}

}  // namespace fsw
