// Pre-integrated shear-warp on OpenCL: the same arithmetic as
// host/render/preintegrated/preintegrated_renderer.cpp, operation for operation, so the images
// agree with the CPU backend to float rounding
// (tests/render/preintegrated/test_preintegrated_opencl.cpp). The warp is kernels/warp.cl.
//
// composite: one work item per intermediate-image pixel walks the slabs (slice k and the next
//   slice in compositing order) front to back: bilinear taps of both slices of the padded
//   stack, the back slice's scalar (and gradient) kept in registers as the next slab's front
//   (the buffer slice of a single ray), nearest or bilinear lookup in the pre-integration
//   table, optional headlight shading from the mean of the two interpolated gradients,
//   front-to-back "over", early ray termination. (The CPU's empty-space skipping only skips
//   slabs whose table entries are all zero, so it is left out here.)
//
// Built after kernels/common.cl (programSource): the arithmetic rules (no FMA contraction),
// the `real` type, SlicePlace and covers(), the taps (bilerp, bilerpGradient), shadeSample and
// the compositing (compositeSample, finishRay) come from there.

// Clamped to [0, 1]; NaN reads as 0 (TableView::clamp01).
inline float clamp01(const float s) {
    return s > 0.0f ? fmin(s, 1.0f) : 0.0f;
}

// TableView::nearest / TableView::bilinear: entry (qf, qb) at qb * N + qf.
inline float4 lookupNearest(__global const float4* T, const int N, const float sf, const float sb) {
    const float scale = (float)(N - 1);
    const int qf = (int)(clamp01(sf) * scale + 0.5f);
    const int qb = (int)(clamp01(sb) * scale + 0.5f);
    return T[(long)qb * N + qf];
}

inline float4 lookupBilinear(__global const float4* T, const int N, const float sf,
                             const float sb) {
    const float scale = (float)(N - 1);
    const float xf = clamp01(sf) * scale, xb = clamp01(sb) * scale;
    const int qf = min((int)xf, N - 2), qb = min((int)xb, N - 2);
    const float wf = xf - (float)qf, wb = xb - (float)qb;
    __global const float4* e0 = T + (long)qb * N + qf;
    __global const float4* e1 = e0 + N;
    const float4 t = e0[0] + wf * (e0[1] - e0[0]);
    const float4 b = e1[0] + wf * (e1[1] - e1[0]);
    return t + wb * (b - t);
}

__kernel void composite(__global const float* values,      // padded slice stack
                        __global const float* gradients,   // 3 per padded voxel (if shade)
                        __global const float4* table,      // N x N premultiplied RGBA
                        __global const SlicePlace* place,  // per slice k
                        __global const real* shadeParams,  // SHADE_PARAMS (if shade)
                        __global float4* inter,            // W x H, premultiplied RGBA
                        __global uint* samples,            // += slabs looked up
                        const int W, const int H, const int K, const int rowStride,
                        const long sliceStride, const int frontIsK0, const int shade,
                        const int terminate, const float ert, const int N, const int bilinear) {
    const int u = get_global_id(0), v = get_global_id(1);
    if (u >= W || v >= H) return;
    float4 acc = (float4)(0.0f);
    uint n = 0;
    int have = 0;  // sPrev / gPrev hold the front slice of this slab
    float sPrev = 0.0f;
    float gPrev[3] = {0.0f, 0.0f, 0.0f};
    SlicePlace Pb = place[frontIsK0 ? 0 : K - 1];  // the back slice of the slab before
    for (int kk = 0; kk + 1 < K; ++kk) {
        const int kf = frontIsK0 ? kk : K - 1 - kk;
        const int kb = frontIsK0 ? kk + 1 : K - 2 - kk;
        const SlicePlace Pf = Pb;
        Pb = place[kb];
        if (!covers(Pf, u, v) || !covers(Pb, u, v)) {
            have = 0;
            continue;
        }
        float sf;
        float gf[3];
        if (have) {
            sf = sPrev;
            for (int a = 0; a < 3; ++a) gf[a] = gPrev[a];
        } else {
            const long idx =
                (long)(u - Pf.offU) + (long)rowStride * (v - Pf.offV) + sliceStride * kf;
            sf = bilerp(values + idx, rowStride, Pf.wi, Pf.wj);
            if (shade)
                bilerpGradient(gradients + idx * 3, rowStride, Pf.wi, Pf.wj, gf);
            else
                gf[0] = gf[1] = gf[2] = 0.0f;
        }
        const long idb = (long)(u - Pb.offU) + (long)rowStride * (v - Pb.offV) + sliceStride * kb;
        const float sb = bilerp(values + idb, rowStride, Pb.wi, Pb.wj);
        float gb[3] = {0.0f, 0.0f, 0.0f};
        if (shade) bilerpGradient(gradients + idb * 3, rowStride, Pb.wi, Pb.wj, gb);
        sPrev = sb;
        for (int a = 0; a < 3; ++a) gPrev[a] = gb[a];
        have = 1;
        float4 c = bilinear ? lookupBilinear(table, N, sf, sb) : lookupNearest(table, N, sf, sb);
        ++n;
        if (c.w > 0) {
            if (shade) {
                float g[3];
                for (int a = 0; a < 3; ++a) g[a] = 0.5f * (gf[a] + gb[a]);
                c = shadeSample(shadeParams, g, c);
            }
            if (compositeSample(&acc, c, terminate, ert)) break;
        }
    }
    finishRay(inter, (long)v * W + u, acc, samples, n);
}
