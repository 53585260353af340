// Blinn-Phong shading with a headlight: light and eye both along the viewing direction,
// so the half vector equals the light vector. Two-sided (|n . l|).
#pragma once
#include <cmath>

#include "fsw/math.hpp"
#include "fsw/render.hpp"

namespace fsw {

// x^e: binary exponentiation for a whole e in [0, 256] (std::pow costs ~20x more; the
// OpenCL kernels repeat this exact sequence of products), std::pow otherwise.
inline double specularPower(double x, double e) {
    if (e >= 0 && e <= 256 && e == std::floor(e)) {
        unsigned n = unsigned(e);
        double r = 1, b = x;
        while (n) {
            if (n & 1u) r *= b;
            b *= b;
            n >>= 1;
        }
        return r;
    }
    return std::pow(x, e);
}

class HeadlightShader {
  public:
    // `normalMatrix` maps a gradient in the renderer's index coordinates to image
    // coordinates (the inverse transpose of the linear part of the map to the image).
    HeadlightShader(const Shading& s, const Mat4& normalMatrix) : s_(s), n_(normalMatrix) {}

    const Shading& shading() const { return s_; }
    const Mat4& normal() const { return n_; }

    // Shades premultiplied rgba in place given the index-space gradient g.
    void shade(const float g[3], float rgba[4]) const {
        const double nx = n_[0][0] * g[0] + n_[0][1] * g[1] + n_[0][2] * g[2];
        const double ny = n_[1][0] * g[0] + n_[1][1] * g[1] + n_[1][2] * g[2];
        const double nz = n_[2][0] * g[0] + n_[2][1] * g[1] + n_[2][2] * g[2];
        const double len2 = nx * nx + ny * ny + nz * nz;
        double lit = s_.ambient + s_.diffuse, spec = 0;
        if (len2 > 1e-12) {
            const double ndotl = std::abs(nz) / std::sqrt(len2);  // light along image z
            lit = s_.ambient + s_.diffuse * ndotl;
            spec = s_.specular * specularPower(ndotl, s_.shininess);
        }
        // std::fmin(v, alpha) without its libm call: a NaN on one side gives the other (the
        // renderers shade only alpha > 0, where this is v < alpha ? v : alpha, as their AVX2
        // loops compute it).
        const float a = rgba[3];
        for (int c = 0; c < 3; ++c) {
            const float v = float(rgba[c] * lit + spec * a);
            rgba[c] = (v < a || a != a) ? v : a;
        }
    }

    // The same in float arithmetic (for the Fourier renderer's inner loop; differs from
    // shade() by float rounding, ~1e-7 relative).
    void shadeFloat(const float g[3], float rgba[4]) const {
        const float nx = f_[0] * g[0] + f_[1] * g[1] + f_[2] * g[2];
        const float ny = f_[3] * g[0] + f_[4] * g[1] + f_[5] * g[2];
        const float nz = f_[6] * g[0] + f_[7] * g[1] + f_[8] * g[2];
        const float len2 = nx * nx + ny * ny + nz * nz;
        float lit = f_[9] + f_[10], spec = 0;
        if (len2 > 1e-12f) {
            const float ndotl = std::fabs(nz) / std::sqrt(len2);
            lit = f_[9] + f_[10] * ndotl;
            spec = f_[11] * float(specularPower(ndotl, s_.shininess));
        }
        for (int c = 0; c < 3; ++c) {
            const float v = rgba[c] * lit + spec * rgba[3];
            rgba[c] = v < rgba[3] ? v : rgba[3];
        }
    }

  private:
    Shading s_;
    Mat4 n_;
    // Float copies: the normal matrix's 3x3 (row major), ambient, diffuse, specular.
    float f_[12] = {float(n_[0][0]), float(n_[0][1]),   float(n_[0][2]),   float(n_[1][0]),
                    float(n_[1][1]), float(n_[1][2]),   float(n_[2][0]),   float(n_[2][1]),
                    float(n_[2][2]), float(s_.ambient), float(s_.diffuse), float(s_.specular)};
};

// Inverse transpose of the linear part of m (translation dropped).
Mat4 normalMatrix(const Mat4& m);

}  // namespace fsw
