// Shared by every fsw OpenCL program (prepended by programSource() in host/opencl/kernels.hpp):
// the arithmetic rules, the real type, the classification and shading that repeat the CPU's
// (host/classify/classification_lut.hpp, host/classify/shading.hpp) operation for operation,
// the slice renderers' placement and bilinear taps (classic.cl, preintegrated.cl), and the
// compositing every renderer's composite ends a sample with (classic.cl, preintegrated.cl,
// fourier.cl).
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

// Placement of slice k on the intermediate image (SlicePlacement on the host,
// host/render/common/slice_placement.hpp): pixel (u, v) is covered when firstU <= u <= lastU and
// firstV <= v <= lastV; its upper-left tap is (u - offU, v - offV), with bilinear weights wi, wj
// of the taps +1.
typedef struct {
    int firstU, lastU, firstV, lastV;
    int offU, offV;
    float wi, wj;
} SlicePlace;

inline int covers(const SlicePlace P, const int u, const int v) {
    return v >= P.firstV && v <= P.lastV && u >= P.firstU && u <= P.lastU;
}

// Bilinear interpolation of the taps p[0], p[1] and the same one row (rowStride) below.
inline float bilerp(__global const float* p, const int rowStride, const float wi, const float wj) {
    const float top = p[0] + wi * (p[1] - p[0]);
    __global const float* q = p + rowStride;
    const float bot = q[0] + wi * (q[1] - q[0]);
    return top + wj * (bot - top);
}

// bilerp of the three gradient components (3 floats per voxel) at G.
inline void bilerpGradient(__global const float* G, const int rowStride, const float wi,
                           const float wj, float g[3]) {
    __global const float* G1 = G + (long)rowStride * 3;
    for (int a = 0; a < 3; ++a) {
        const float t = G[a] + wi * (G[3 + a] - G[a]);
        const float b = G1[a] + wi * (G1[3 + a] - G1[a]);
        g[a] = t + wj * (b - t);
    }
}

// Early ray termination (as on the CPU): with `terminate`, a ray whose accumulated opacity has
// reached `ert` takes no more samples.
inline int rayTerminated(const float4 acc, const int terminate, const float ert) {
    return terminate && acc.w >= ert;
}

// One sample composited front to back: the premultiplied colour c "over" the accumulated *acc,
// acc += (1 - acc.alpha) c, the CPU's operations. Returns whether the ray terminates there.
inline int compositeSample(float4* acc, const float4 c, const int terminate, const float ert) {
    const float tr = 1.0f - acc->w;
    *acc += tr * c;
    return rayTerminated(*acc, terminate, ert);
}

// The end of a ray: its pixel p of the intermediate image, and its n samples added to the
// frame's count (one atomic per work item that took any).
inline void finishRay(__global float4* inter, const long p, const float4 acc,
                      __global uint* samples, const uint n) {
    inter[p] = acc;
    if (n) atomic_add(samples, n);
}
