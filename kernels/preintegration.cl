// Pre-integration tables on OpenCL: the same arithmetic as host/classify/preintegration.cpp,
// operation for operation and with the same names, so the tables agree with the CPU's to float
// rounding on fp64 devices (tests/classify/test_preintegration.cpp). One work item per table entry
// (s_f, s_b) = (get_global_id(0), get_global_id(1)) / (size - 1), written at (sb * size + sf).
//
// preintegrateExact: the TF's linear pieces between s_f and s_b (host/classify/
//   preintegration_opencl.hpp, 10 reals each), closed-form optical depth, colour composited
//   front to back over the substeps derived from the a-priori error estimate.
// preintegrateFast: differences of the integral functions T and K at the table nodes (hi + lo
//   pairs, computed on the host in double).
//
// Built from this file alone (not common.cl). Build-time defines
// (host/classify/preintegration_opencl.cpp):
//   FSW_REAL          double or float (double on fp64 devices, as on the CPU)
//   FSW_FP64          1 when FSW_REAL is double
//   COLOUR_TOLERANCE  kPreintegrationColourTolerance
//   MAX_SUBSTEPS      substeps per piece at most

// No fused multiply-adds: the CPU code (x86-64 baseline) rounds every product.
#pragma OPENCL FP_CONTRACT OFF

#if FSW_FP64
#pragma OPENCL EXTENSION cl_khr_fp64 : enable
#endif
typedef FSW_REAL real;

#define PIECE_STRIDE 10
#define U_MIN ((real)1e-6)
#define MIN_TRANSMITTANCE ((real)1e-9)

inline real clampU(const real u) {
    return u > U_MIN ? u : U_MIN;
}

inline real meanNegLog(const real u0, const real u1) {
    const real m = (real)0.5 * (u0 + u1);
    const real r = (real)0.5 * fabs(u1 - u0) / m;
    if (r < (real)0.1) {
        const real r2 = r * r;
        return -(log(m) -
                 r2 * ((real)(1.0 / 6) + r2 * ((real)(1.0 / 20) +
                                               r2 * ((real)(1.0 / 42) + r2 * ((real)(1.0 / 72))))));
    }
    return -((u1 * log(u1) - u1) - (u0 * log(u0) - u0)) / (u1 - u0);
}

inline real emissionSkew(const real x, const real al, const real e) {
    if (x < (real)0.1)
        return x * x *
               ((real)(-1.0 / 12) +
                x * ((real)(1.0 / 24) +
                     x * ((real)(-1.0 / 80) +
                          x * ((real)(1.0 / 360) +
                               x * ((real)(-1.0 / 2016) + x * ((real)(1.0 / 13440)))))));
    return (al - x * e) / x - (real)0.5 * al;
}

inline float4 pointEntry(__global const real* node, const real d) {
    const real al = -expm1(d * log(clampU(node[3])));
    return (float4)((float)(node[0] * al), (float)(node[1] * al), (float)(node[2] * al), (float)al);
}

inline void pieceValues(__global const real* p, const real s, real v[4]) {
    const real w = (s - p[0]) / (p[1] - p[0]);
    for (int c = 0; c < 4; ++c) v[c] = p[2 + c] + (p[6 + c] - p[2 + c]) * w;
}

inline int integratePiece(__global const real* p, const real a, const real b, const real lam,
                          real* T, real C[3]) {
    real va[4], vb[4];
    pieceValues(p, a, va);
    pieceValues(p, b, vb);
    const real ua = clampU(va[3]), ub = clampU(vb[3]);
    const real dc = fmax(fabs(vb[0] - va[0]), fmax(fabs(vb[1] - va[1]), fabs(vb[2] - va[2])));
    const real dtau = fabs(log(ua) - log(ub));
    const real est = *T * dc * lam * dtau / ((real)12.0 * (real)COLOUR_TOLERANCE);
    const int n = est > (real)1.0 ? (int)fmin(ceil(sqrt(est)), (real)MAX_SUBSTEPS) : 1;
    const real h = (real)1.0 / (real)n;
    real u0 = ua, c0[3] = {va[0], va[1], va[2]};
    for (int j = 0; j < n; ++j) {
        const int last = j + 1 == n;
        const real t = (real)(j + 1) * h;
        const real u1 = last ? ub : ua + (ub - ua) * t;
        real c1[3];
        for (int c = 0; c < 3; ++c) c1[c] = last ? vb[c] : va[c] + (vb[c] - va[c]) * t;
        const real x = lam * h * meanNegLog(u0, u1);
        const real em1 = expm1(-x);
        const real al = -em1, e = (real)1.0 + em1;
        const real g = emissionSkew(x, al, e);
        for (int c = 0; c < 3; ++c)
            C[c] += *T * ((real)0.5 * (c0[c] + c1[c]) * al + (c1[c] - c0[c]) * g);
        *T *= e;
        if (*T < MIN_TRANSMITTANCE) return 1;
        u0 = u1;
        for (int c = 0; c < 3; ++c) c0[c] = c1[c];
    }
    return 0;
}

__kernel void preintegrateExact(__global const real* pieces,  // nPieces x PIECE_STRIDE
                                __global const real* nodes,   // size x (r, g, b, u)
                                __global float4* out,         // size x size premultiplied RGBA
                                const int nPieces, const int size, const real d) {
    const int qf = get_global_id(0), qb = get_global_id(1);
    if (qf >= size || qb >= size) return;
    __global float4* o = out + ((long)qb * size + qf);
    if (qf == qb) {
        *o = pointEntry(nodes + 4 * qf, d);
        return;
    }
    const real sf = (real)qf / (real)(size - 1), sb = (real)qb / (real)(size - 1);
    const real inv = (real)1.0 / fabs(sb - sf);
    const int forward = qb > qf;
    real T = 1, C[3] = {0, 0, 0};
    for (int i = 0; i < nPieces; ++i) {
        __global const real* p = pieces + PIECE_STRIDE * (forward ? i : nPieces - 1 - i);
        real a, b;
        if (forward) {
            if (p[1] <= sf) continue;
            if (p[0] >= sb) break;
            a = fmax(p[0], sf);
            b = fmin(p[1], sb);
        } else {
            if (p[0] >= sf) continue;
            if (p[1] <= sb) break;
            a = fmin(p[1], sf);
            b = fmax(p[0], sb);
        }
        if (integratePiece(p, a, b, d * fabs(b - a) * inv, &T, C)) break;
    }
    *o = (float4)((float)C[0], (float)C[1], (float)C[2], (float)((real)1.0 - T));
}

__kernel void preintegrateFast(__global const real* tHi, __global const real* tLo,  // size
                               __global const real* kHi, __global const real* kLo,  // size x 3
                               __global const real* nodes,  // size x (r, g, b, u)
                               __global float4* out, const int size, const real d) {
    const int qf = get_global_id(0), qb = get_global_id(1);
    if (qf >= size || qb >= size) return;
    __global float4* o = out + ((long)qb * size + qf);
    if (qf == qb) {
        *o = pointEntry(nodes + 4 * qf, d);
        return;
    }
    const int lo = min(qf, qb), hi = max(qf, qb);
    const real dT = (tHi[hi] - tHi[lo]) + (tLo[hi] - tLo[lo]);
    const real D = d * dT * (real)(size - 1) / (real)(hi - lo);
    const real al = -expm1(-D);
    float r[3];
    for (int c = 0; c < 3; ++c) {
        const int ih = 3 * hi + c, il = 3 * lo + c;
        const real dK = (kHi[ih] - kHi[il]) + (kLo[ih] - kLo[il]);
        const real mean = dT > (real)0.0 ? fmin(fmax(dK / dT, (real)0.0), (real)1.0) : (real)0.0;
        r[c] = (float)(al * mean);
    }
    *o = (float4)(r[0], r[1], r[2], (float)al);
}
