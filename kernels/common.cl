// Shared by every fsw OpenCL program (prepended by programSource() in host/opencl/kernels.hpp):
// the arithmetic rules, the real type, and the classification and shading that repeat the
// CPU's (host/classify/classification_lut.hpp, host/classify/shading.hpp) operation for
// operation.
//
// Build-time defines:
//   FSW_REAL         double or float: shading arithmetic (double on fp64 devices, as on the CPU)
//   FSW_FP64         1 when FSW_REAL is double
//   FSW_LUT_ENTRIES  entries of the classification LUT (4096)

// No fused multiply-adds: the CPU code (x86-64 baseline) rounds every product.
#pragma OPENCL FP_CONTRACT OFF

#if FSW_FP64
#pragma OPENCL EXTENSION cl_khr_fp64 : enable
#endif
typedef FSW_REAL real;

// Shading parameters: the 3x3 normal matrix (row major), ambient, diffuse, specular, shininess.
#define SHADE_PARAMS 13

// ClassificationLut::lookup.
inline float4 classify(__global const float4* lut, const float s) {
    const float x = clamp(s, 0.0f, 1.0f) * (float)(FSW_LUT_ENTRIES - 1);
    const int i = min((int)x, FSW_LUT_ENTRIES - 2);
    const float w = x - (float)i;
    const float4 a = lut[i], b = lut[i + 1];
    return a + w * (b - a);
}

// specularPower: the same products for a whole exponent, pow otherwise.
inline real specularPower(real x, real e) {
    if (e >= 0 && e <= 256 && e == floor(e)) {
        uint n = (uint)e;
        real r = 1, b = x;
        while (n) {
            if (n & 1u) r *= b;
            b *= b;
            n >>= 1;
        }
        return r;
    }
    return pow(x, e);
}

// HeadlightShader::shade: two-sided Blinn-Phong, light and eye along image z.
inline float4 shadeSample(__global const real* P, const float g[3], const float4 c) {
    const real nx = P[0] * g[0] + P[1] * g[1] + P[2] * g[2];
    const real ny = P[3] * g[0] + P[4] * g[1] + P[5] * g[2];
    const real nz = P[6] * g[0] + P[7] * g[1] + P[8] * g[2];
    const real len2 = nx * nx + ny * ny + nz * nz;
    real lit = P[9] + P[10], spec = 0;
    if (len2 > (real)1e-12) {
        const real ndotl = fabs(nz) / sqrt(len2);
        lit = P[9] + P[10] * ndotl;
        spec = P[11] * specularPower(ndotl, P[12]);
    }
    float4 r;
    r.x = (float)(c.x * lit + spec * c.w);
    r.y = (float)(c.y * lit + spec * c.w);
    r.z = (float)(c.z * lit + spec * c.w);
    r.w = c.w;
    r.x = fmin(r.x, r.w);
    r.y = fmin(r.y, r.w);
    r.z = fmin(r.z, r.w);
    return r;
}
