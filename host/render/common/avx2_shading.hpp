// HeadlightShader::shade for eight samples at once (AVX2), lane for lane the same double
// arithmetic, so shaded AVX2 loops give the portable loops' images bit for bit. Include only
// from files whose functions are compiled for AVX2.
#pragma once
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>

#include <cmath>
#include <cstdint>

#include "classify/shading.hpp"
#include "render/common/avx2_composite.hpp"

namespace fsw::avx2 {

// The shader's constants, broadcast.
struct ShadeConstants {
    __m256d n[9];                              // normal matrix, row major
    __m256d ambient, diffuse, specular, flat;  // flat: ambient + diffuse (no gradient)
    int power = -1;                            // whole shininess in [0, 256], else -1
    double shininess = 0;
};

FSW_AVX2_INLINE ShadeConstants shadeConstants(const HeadlightShader& shader) {
    ShadeConstants k;
    const Shading& s = shader.shading();
    const Mat4& m = shader.normal();
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) k.n[3 * r + c] = _mm256_set1_pd(m[r][c]);
    k.ambient = _mm256_set1_pd(s.ambient);
    k.diffuse = _mm256_set1_pd(s.diffuse);
    k.specular = _mm256_set1_pd(s.specular);
    k.flat = _mm256_set1_pd(s.ambient + s.diffuse);
    k.shininess = s.shininess;
    if (s.shininess >= 0 && s.shininess <= 256 && s.shininess == std::floor(s.shininess))
        k.power = int(s.shininess);
    return k;
}

// x, y, z of eight consecutive 3-float vectors at p (24 floats).
FSW_AVX2_INLINE void deinterleave3(const float* p, __m256& x, __m256& y, __m256& z) {
    const __m256 a = _mm256_loadu_ps(p), b = _mm256_loadu_ps(p + 8), c = _mm256_loadu_ps(p + 16);
    // Each blend holds one component's eight values at distinct positions; a permute orders them.
    x = _mm256_permutevar8x32_ps(_mm256_blend_ps(_mm256_blend_ps(a, b, 0x92), c, 0x24),
                                 _mm256_setr_epi32(0, 3, 6, 1, 4, 7, 2, 5));
    y = _mm256_permutevar8x32_ps(_mm256_blend_ps(_mm256_blend_ps(a, b, 0x24), c, 0x49),
                                 _mm256_setr_epi32(1, 4, 7, 2, 5, 0, 3, 6));
    z = _mm256_permutevar8x32_ps(_mm256_blend_ps(_mm256_blend_ps(a, b, 0x49), c, 0x92),
                                 _mm256_setr_epi32(2, 5, 0, 3, 6, 1, 4, 7));
}

// The bilinear gradients of eight consecutive pixels whose taps start at g (3 floats per
// voxel; +3: the next voxel, +rowStride3: the row below): bilerp8 per component.
FSW_AVX2_INLINE void gradient8(const float* g, int64_t rowStride3, __m256 wi, __m256 wj,
                               __m256 out[3]) {
    __m256 p0[3], p1[3], q0[3], q1[3];
    deinterleave3(g, p0[0], p0[1], p0[2]);
    deinterleave3(g + 3, p1[0], p1[1], p1[2]);
    deinterleave3(g + rowStride3, q0[0], q0[1], q0[2]);
    deinterleave3(g + rowStride3 + 3, q1[0], q1[1], q1[2]);
    for (int a = 0; a < 3; ++a) out[a] = bilerp8(p0[a], p1[a], q0[a], q1[a], wi, wj);
}

// specularPower(x, e) on four lanes.
FSW_AVX2_INLINE __m256d specularPower4(__m256d x, const ShadeConstants& k) {
    if (k.power >= 0) {
        unsigned n = unsigned(k.power);
        __m256d r = _mm256_set1_pd(1.0), b = x;
        while (n) {
            if (n & 1u) r = _mm256_mul_pd(r, b);
            b = _mm256_mul_pd(b, b);
            n >>= 1;
        }
        return r;
    }
    alignas(32) double v[4];
    _mm256_store_pd(v, x);
    for (double& e : v) e = std::pow(e, k.shininess);
    return _mm256_load_pd(v);
}

// m[0] x + m[1] y + m[2] z, left to right.
FSW_AVX2_INLINE __m256d dot3(const __m256d* m, __m256d x, __m256d y, __m256d z) {
    return _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(m[0], x), _mm256_mul_pd(m[1], y)),
                         _mm256_mul_pd(m[2], z));
}

// The factors lit and spec of HeadlightShader::shade for gradients g (four lanes, double).
FSW_AVX2_INLINE void litSpec4(const ShadeConstants& k, __m256d gx, __m256d gy, __m256d gz,
                              __m256d& lit, __m256d& spec) {
    const __m256d nx = dot3(k.n, gx, gy, gz), ny = dot3(k.n + 3, gx, gy, gz),
                  nz = dot3(k.n + 6, gx, gy, gz);
    const __m256d len2 = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(nx, nx), _mm256_mul_pd(ny, ny)),
                                       _mm256_mul_pd(nz, nz));
    const __m256d ok = _mm256_cmp_pd(len2, _mm256_set1_pd(1e-12), _CMP_GT_OQ);
    const __m256d absNz = _mm256_andnot_pd(_mm256_set1_pd(-0.0), nz);
    const __m256d ndotl = _mm256_div_pd(absNz, _mm256_sqrt_pd(len2));
    lit = _mm256_blendv_pd(k.flat, _mm256_add_pd(k.ambient, _mm256_mul_pd(k.diffuse, ndotl)), ok);
    spec = _mm256_and_pd(ok, _mm256_mul_pd(k.specular, specularPower4(ndotl, k)));
}

// lit and spec of eight pixels with gradients g, stored per lane.
FSW_AVX2_INLINE void litSpec8(const ShadeConstants& k, const __m256 g[3], double lit[8],
                              double spec[8]) {
    __m256d l, s;
    litSpec4(k, _mm256_cvtps_pd(_mm256_castps256_ps128(g[0])),
             _mm256_cvtps_pd(_mm256_castps256_ps128(g[1])),
             _mm256_cvtps_pd(_mm256_castps256_ps128(g[2])), l, s);
    _mm256_storeu_pd(lit, l);
    _mm256_storeu_pd(spec, s);
    litSpec4(k, _mm256_cvtps_pd(_mm256_extractf128_ps(g[0], 1)),
             _mm256_cvtps_pd(_mm256_extractf128_ps(g[1], 1)),
             _mm256_cvtps_pd(_mm256_extractf128_ps(g[2], 1)), l, s);
    _mm256_storeu_pd(lit + 4, l);
    _mm256_storeu_pd(spec + 4, s);
}

// One premultiplied RGBA sample shaded: rgb = min(float(rgb lit + spec alpha), alpha).
FSW_AVX2_INLINE __m128 shade1(__m128 c, const double* lit, const double* spec) {
    const __m256d cd = _mm256_cvtps_pd(c);
    const __m256d alpha = _mm256_permute4x64_pd(cd, 0xFF);
    const __m256d v = _mm256_add_pd(_mm256_mul_pd(cd, _mm256_broadcast_sd(lit)),
                                    _mm256_mul_pd(_mm256_broadcast_sd(spec), alpha));
    const __m128 a = _mm_permute_ps(c, 0xFF);
    return _mm_blend_ps(_mm_min_ps(_mm256_cvtpd_ps(v), a), c, 0x8);
}

// shade1 of a pair (pixel l in the low half, l + 1 in the high half).
FSW_AVX2_INLINE __m256 shadePair(__m256 c, const double* lit, const double* spec, int l) {
    const __m128 lo = shade1(_mm256_castps256_ps128(c), lit + l, spec + l);
    const __m128 hi = shade1(_mm256_extractf128_ps(c, 1), lit + l + 1, spec + l + 1);
    return _mm256_set_m128(hi, lo);
}

}  // namespace fsw::avx2

#endif
