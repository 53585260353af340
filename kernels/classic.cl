// Classic shear-warp on OpenCL: the same arithmetic as host/render/classic/classic_renderer.cpp and
// host/render/warp/warp.cpp, operation for operation, so the images agree with the CPU backend to
// float rounding (tests/render/classic/test_classic_opencl.cpp).
//
// composite: one work item per intermediate-image pixel walks the slices front to back:
//   bilinear taps of the padded slice stack, lookup in the opacity-corrected premultiplied
//   LUT, optional Blinn-Phong headlight shading from interpolated gradients, front-to-back
//   "over", early ray termination. (The CPU's empty-space skipping only skips samples whose
//   LUT entries are all transparent, i.e. that contribute nothing, so it is left out here.)
// (The warp of every renderer is kernels/warp.cl.)
//
// Build-time defines (host/render/classic/classic_opencl.cpp):
//   FSW_REAL         double or float: warp coordinates and shading (double on fp64 devices,
//                    as on the CPU)
//   FSW_FP64         1 when FSW_REAL is double
//   FSW_LUT_ENTRIES  entries of the classification LUT (4096)

// common.cl (prepended) holds the arithmetic rules, `real`, classify() and shadeSample().

// Placement of slice k on the intermediate image (AxisPlacement on the CPU): pixel (u, v)
// is covered when firstU <= u <= lastU and firstV <= v <= lastV; its upper-left tap is
// (u - offU, v - offV), with bilinear weights wi, wj of the taps +1.
typedef struct {
    int firstU, lastU, firstV, lastV;
    int offU, offV;
    float wi, wj;
} SlicePlace;

__kernel void composite(__global const float* values,    // padded slice stack
                        __global const float* gradients, // 3 per padded voxel (if shade)
                        __global const float4* lut,      // FSW_LUT_ENTRIES premultiplied RGBA
                        __global const SlicePlace* place,// per slice k
                        __global const real* shadeParams,// SHADE_PARAMS (if shade)
                        __global float4* inter,          // W x H, premultiplied RGBA
                        __global uint* samples,          // += samples classified
                        const int W, const int H, const int K, const int rowStride,
                        const long sliceStride, const int frontIsK0, const int shade,
                        const int terminate, const float ert) {
    const int u = get_global_id(0), v = get_global_id(1);
    if (u >= W || v >= H) return;
    float4 acc = (float4)(0.0f);
    uint n = 0;
    for (int kk = 0; kk < K; ++kk) {
        const int k = frontIsK0 ? kk : K - 1 - kk;
        const SlicePlace P = place[k];
        if (v < P.firstV || v > P.lastV || u < P.firstU || u > P.lastU) continue;
        const int i0 = u - P.offU, j0 = v - P.offV;
        const long idx = (long)i0 + (long)rowStride * j0 + sliceStride * k;
        const float p0 = values[idx], p1 = values[idx + 1];
        const float q0 = values[idx + rowStride], q1 = values[idx + rowStride + 1];
        const float top = p0 + P.wi * (p1 - p0);
        const float bot = q0 + P.wi * (q1 - q0);
        const float s = top + P.wj * (bot - top);
        float4 c = classify(lut, s);
        ++n;
        if (c.w > 0) {
            if (shade) {
                __global const float* G00 = gradients + idx * 3;
                __global const float* G01 = G00 + (long)rowStride * 3;
                float g[3];
                for (int a = 0; a < 3; ++a) {
                    const float t = G00[a] + P.wi * (G00[3 + a] - G00[a]);
                    const float b2 = G01[a] + P.wi * (G01[3 + a] - G01[a]);
                    g[a] = t + P.wj * (b2 - t);
                }
                c = shadeSample(shadeParams, g, c);
            }
            const float tr = 1.0f - acc.w;
            acc += tr * c;
            if (terminate && acc.w >= ert) break;
        }
    }
    inter[(long)v * W + u] = acc;
    if (n) atomic_add(samples, n);
}
