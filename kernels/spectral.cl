// Spectral operations on OpenCL: the twins of host/spectral/ (resize.hpp, factors.hpp), same
// names, same per-bin rules, same float arithmetic (no FMA contraction), so results agree
// with the CPU's float path to rounding (tests/spectral/test_spectral_opencl.cpp).
//
// Data: float2 (complex interleaved), dense, axis 0 fastest. An operation along one axis sees
// the stored array as lines: index = i + inner * (q + len * o), i < inner (the faster axes),
// q < len (the axis), o < outer (the slower axes). Work items: x = i + inner * q, y = o.
//
// zero_pad  one work item per OUTPUT element; padSource(): bins with 2|xi| < n copy, the even
//           n's Nyquist bin is split into halves (weight wHalf), the rest is 0. halved != 0:
//           the halved axis 0 of a half spectrum (xi = q).
// crop      one work item per output element; cropSource(): the output's even-m Nyquist bin
//           is the sum of the pair +-m/2 (half layout: the conjugate of the mirrored stored
//           bin (m/2, -k1, -k2)).
// multiply_along_axis       data[.., q, ..] *= factors[q] (complex)
// multiply_real_along_axis  data[.., q, ..] *= factors[q] (real: windows)
// multiply_slices           data[i + plane k] *= factors[i]
// hermitian_fixup           enforceHermitian, in place

#pragma OPENCL FP_CONTRACT OFF

inline float2 cmul(float2 a, float2 b) {
    return (float2)(a.x * b.x - a.y * b.y, a.x * b.y + a.y * b.x);
}

inline long signed_index(long q, long n) {
    return 2 * q <= n ? q : q - n;
}

inline long bin_index(long xi, long n) {
    return ((xi % n) + n) % n;
}

__kernel void zero_pad(__global const float2* in, __global float2* out, int inner, int lenIn,
                       int lenOut, int outer, int n, int m, int halved, float wFull,
                       float wHalf) {
    const long x = get_global_id(0), o = get_global_id(1);
    if (x >= (long)inner * lenOut || o >= outer) return;
    const long i = x % inner, q = x / inner;
    const long xi = halved ? q : signed_index(q, m);
    const long twice = 2 * (xi < 0 ? -xi : xi);
    float2 v = (float2)(0.0f, 0.0f);
    if (twice < n) {
        v = wFull * in[i + inner * (bin_index(xi, n) + (long)lenIn * o)];
    } else if (twice == n) {
        v = wHalf * in[i + inner * (n / 2 + (long)lenIn * o)];
    }
    out[x + (long)inner * lenOut * o] = v;
}

__kernel void crop(__global const float2* in, __global float2* out, int inner, int lenIn,
                   int lenOut, int outer, int n, int m, int halved, float scale, int n1, int n2) {
    const long x = get_global_id(0), o = get_global_id(1);
    if (x >= (long)inner * lenOut || o >= outer) return;
    const long i = x % inner, q = x / inner;
    const long xi = halved ? q : signed_index(q, m);
    const float2 src = in[i + inner * (bin_index(xi, n) + (long)lenIn * o)];
    float2 v;
    if (2 * xi == m) {
        float2 partner;
        if (halved) {
            // inner == 1: the partner of (m/2, k1, k2) is conj of (m/2, -k1, -k2).
            const long k1 = o % n1, k2 = o / n1;
            const long mirror = bin_index(-k1, n1) + n1 * bin_index(-k2, n2);
            const float2 p = in[m / 2 + (long)lenIn * mirror];
            partner = (float2)(p.x, -p.y);
        } else {
            partner = in[i + inner * ((n - m / 2) + (long)lenIn * o)];
        }
        v = scale * (src + partner);
    } else {
        v = scale * src;
    }
    out[x + (long)inner * lenOut * o] = v;
}

__kernel void multiply_along_axis(__global float2* data, __global const float2* factors,
                                  int inner, int len, int outer) {
    const long x = get_global_id(0), o = get_global_id(1);
    if (x >= (long)inner * len || o >= outer) return;
    const long idx = x + (long)inner * len * o;
    data[idx] = cmul(data[idx], factors[x / inner]);
}

__kernel void multiply_real_along_axis(__global float2* data, __global const float* factors,
                                       int inner, int len, int outer) {
    const long x = get_global_id(0), o = get_global_id(1);
    if (x >= (long)inner * len || o >= outer) return;
    const long idx = x + (long)inner * len * o;
    data[idx] = data[idx] * factors[x / inner];
}

__kernel void multiply_slices(__global float2* data, __global const float2* factors, int plane,
                              int slices) {
    const long i = get_global_id(0), k = get_global_id(1);
    if (i >= plane || k >= slices) return;
    const long idx = i + (long)plane * k;
    data[idx] = cmul(data[idx], factors[i]);
}

// enforceHermitian (hermitian.hpp): X[k] = X[-k]* = (X[k] + conj(X[-k])) / 2, self-conjugate
// bins keep their real part; in the half layout only bins whose mirror is stored. One work
// item per stored bin (x = k0, y = k1 + s1 k2); the item with the lower index of a pair writes
// both, so pairs never race.
__kernel void hermitian_fixup(__global float2* data, int s0, int s1, int s2, int n0, int n1,
                              int n2) {
    const long k0 = get_global_id(0), y = get_global_id(1);
    if (k0 >= s0 || y >= (long)s1 * s2) return;
    const long k1 = y % s1, k2 = y / s1;
    const long m0 = bin_index(-k0, n0);
    if (m0 >= s0) return;
    const long m = m0 + (long)s0 * (bin_index(-k1, n1) + (long)s1 * bin_index(-k2, n2));
    const long idx = k0 + (long)s0 * y;
    if (m < idx) return;
    if (m == idx) {
        data[idx].y = 0.0f;
        return;
    }
    const float2 a = data[idx], b = data[m];
    const float2 avg = (float2)((a.x + b.x) / 2.0f, (a.y - b.y) / 2.0f);
    data[idx] = avg;
    data[m] = (float2)(avg.x, -avg.y);
}
