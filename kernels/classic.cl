// Classic shear-warp on OpenCL: the same arithmetic as host/render/classic/classic_renderer.cpp,
// operation for operation, so the images agree with the CPU backend to float rounding
// (tests/render/classic/test_classic_opencl.cpp).
//
// composite: one work item per intermediate-image pixel walks the slices front to back:
//   bilinear taps of the padded slice stack, lookup in the opacity-corrected premultiplied
//   LUT, optional Blinn-Phong headlight shading from interpolated gradients, front-to-back
//   "over", early ray termination. (The CPU's empty-space skipping only skips samples whose
//   LUT entries are all transparent, i.e. that contribute nothing, so it is left out here.)
// (The warp of every renderer is kernels/warp.cl.)
//
// Built after kernels/common.cl (programSource), with its build-time defines (FSW_REAL, FSW_FP64,
// FSW_LUT_ENTRIES; host/render/common/render_opencl.cpp): the arithmetic rules, `real`,
// SlicePlace, the taps (bilerp, bilerpGradient), classify(), shadeSample() and the compositing
// (compositeSample, finishRay) come from there.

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
        if (!covers(P, u, v)) continue;
        const int i0 = u - P.offU, j0 = v - P.offV;
        const long idx = (long)i0 + (long)rowStride * j0 + sliceStride * k;
        float4 c = classify(lut, bilerp(values + idx, rowStride, P.wi, P.wj));
        ++n;
        if (c.w > 0) {
            if (shade) {
                float g[3];
                bilerpGradient(gradients + idx * 3, rowStride, P.wi, P.wj, g);
                c = shadeSample(shadeParams, g, c);
            }
            if (compositeSample(&acc, c, terminate, ert)) break;
        }
    }
    finishRay(inter, (long)v * W + u, acc, samples, n);
}
