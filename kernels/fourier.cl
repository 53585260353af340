// Fourier-domain shear-warp on OpenCL: the per-slice spectral synthesis and the compositing
// (host/render/fourier/fourier_opencl.cpp runs them around clFFT; the warp is kernels/warp.cl).
// The arithmetic repeats the CPU's (host/render/fourier/fourier_slices.cpp, fourier_renderer.cpp)
// operation for operation; the images differ from the CPU's by clFFT vs FFTW rounding only.
//
// synthesize  one work item per bin (c, r) of a zoomed Iz x Jz half spectrum (c < Iz/2+1) of
//             every slot of a batch: zero padding of the slice's Pi x Pj half spectrum (bins
//             c < cols = Pi/2+1, source row rowSrc[r] or none, weights rowW[r] colW[c] with
//             the even-Nyquist split and the 1 / (Kr Pi Pj) scale), the phase shift
//             phI[c] phJ[r], and with shading (channels 4) the derivative ramps i rampI[c],
//             i rampJ[r] and the DK channel from the k-derivative volume. Slots past the
//             batch's slices are written as zeros. Output: transform t = slot * channels +
//             channel, bin (c, r) at (t Jz + r) (Iz/2+1) + c (clFFT's Hermitian interleaved).
// composite   one work item per intermediate pixel (U, V): walks the batch's slices front to
//             back over the real slices (t = slot * channels + channel, sample (ti, tj) at
//             (t Jz + tj) Iz + ti), LUT lookup, optional headlight Blinn-Phong, premultiplied
//             "over" into the accumulated image, early ray termination.
//
// Built after kernels/common.cl (programSource), with its build-time defines (FSW_REAL, FSW_FP64,
// FSW_LUT_ENTRIES): the arithmetic rules, `real`, classify(), shadeSample() and the compositing
// (rayTerminated, compositeSample) come from there.

// One kept slice (FourierSlice on the host): slice `index` of the K-resampled volume; zoomed
// sample (ti, tj) lands on intermediate pixel (ti + ni, tj + nj); valid ti0..ti1, tj0..tj1.
typedef struct {
    int index, ni, nj, ti0, ti1, tj0, tj1, pad;
} FourierSliceInfo;

inline float2 cmul(const float2 a, const float2 b) {
    return (float2)(a.x * b.x - a.y * b.y, a.x * b.y + a.y * b.x);
}

__kernel void synthesize(__global const float2* mixed,    // density: cols x Pj x Kr
                         __global const float2* mixedDk,  // k derivative (if channels 4)
                         __global const FourierSliceInfo* slices,  // the frame's, in order
                         __global const float2* phI,      // per slice: cols factors
                         __global const float2* phJ,      // per slice: Jz factors (dst rows)
                         __global const int* rowSrc,      // per zoomed row: source row or -1
                         __global const float* rowW,      // per zoomed row: weight * scale
                         __global const float* rampJ,     // per zoomed row: 2 pi eta / Pj
                         __global const float* colW,      // per column: 1 or 1/2
                         __global const float* rampI,     // per column: 2 pi xi / Pi
                         __global float2* out,            // slots x channels x Jz x halfIz
                         const int cols, const int halfIz, const int Jz, const int Pj,
                         const int first, const int count, const int slots,
                         const int channels) {
    const int c = get_global_id(0), y = get_global_id(1);
    if (c >= halfIz || y >= Jz * slots) return;
    const int r = y % Jz, s = y / Jz;
    const long plane = (long)halfIz * Jz;
    const long o = (long)(s * channels) * plane + (long)r * halfIz + c;
    float2 d = (float2)(0.0f), di = (float2)(0.0f), dj = (float2)(0.0f), dk = (float2)(0.0f);
    const int src = rowSrc[r];
    if (s < count && c < cols && src >= 0) {
        const int sl = first + s;
        const long sb = ((long)slices[sl].index * Pj + src) * cols + c;
        const float w = rowW[r] * colW[c];
        const float2 ph = cmul(phI[(long)sl * cols + c], phJ[(long)sl * Jz + r]);
        d = cmul(mixed[sb] * w, ph);
        if (channels == 4) {
            const float ri = rampI[c], rj = rampJ[r];
            di = (float2)(-d.y * ri, d.x * ri);  // d * i ri
            dj = (float2)(-d.y * rj, d.x * rj);
            dk = cmul(mixedDk[sb] * w, ph);
        }
    }
    out[o] = d;
    if (channels == 4) {
        out[o + plane] = di;
        out[o + 2 * plane] = dj;
        out[o + 3 * plane] = dk;
    }
}

__kernel void composite(__global const float* slicesReal,  // slots x channels x Jz x Iz
                        __global const FourierSliceInfo* slices,
                        __global const float4* lut,        // FSW_LUT_ENTRIES premultiplied RGBA
                        __global const real* shadeParams,  // SHADE_PARAMS (if shade)
                        __global float4* inter,            // W x H, premultiplied RGBA
                        const int W, const int H, const int Iz, const int Jz, const int first,
                        const int count, const int channels, const int terminate,
                        const float ert) {
    const int u = get_global_id(0), v = get_global_id(1);
    if (u >= W || v >= H) return;
    const long p = (long)v * W + u;
    float4 acc = inter[p];
    if (rayTerminated(acc, terminate, ert)) return;
    const long plane = (long)Iz * Jz;
    for (int s = 0; s < count; ++s) {
        const FourierSliceInfo S = slices[first + s];
        const int tj = v - S.nj, ti = u - S.ni;
        if (tj < S.tj0 || tj > S.tj1 || ti < S.ti0 || ti > S.ti1) continue;
        const long idx = (long)(s * channels) * plane + (long)tj * Iz + ti;
        float4 c = classify(lut, slicesReal[idx]);
        if (c.w <= 0) continue;
        if (channels == 4) {
            const float g[3] = {slicesReal[idx + plane], slicesReal[idx + 2 * plane],
                                slicesReal[idx + 3 * plane]};
            c = shadeSample(shadeParams, g, c);
        }
        if (compositeSample(&acc, c, terminate, ert)) break;
    }
    inter[p] = acc;
}
