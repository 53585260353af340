// The warp of every renderer on OpenCL: the same arithmetic as host/render/warp/warp.cpp,
// operation for operation, so the images agree with the CPU's to float rounding. One work item
// per output pixel, bilinear or Catmull-Rom resampling of the intermediate image through the
// inverse warp, colour clamped to [0, alpha].
//
// Build-time defines (host/render/common/render_opencl.cpp): FSW_REAL, FSW_FP64 as for the
// renderers' programs; common.cl (prepended) holds `real`.

// Catmull-Rom weights for fractional offset t in [0, 1) of taps -1, 0, 1, 2.
inline void catmullRom(const float t, float w[4]) {
    const float t2 = t * t, t3 = t2 * t;
    w[0] = 0.5f * (-t3 + 2 * t2 - t);
    w[1] = 0.5f * (3 * t3 - 5 * t2 + 2);
    w[2] = 0.5f * (-3 * t3 + 4 * t2 + t);
    w[3] = 0.5f * (t3 - t2);
}

inline float4 texel(__global const float4* img, const int W, const int H, const int x,
                    const int y) {
    if (x < 0 || y < 0 || x >= W || y >= H) return (float4)(0.0f);
    return img[(long)y * W + x];
}

// (u, v) = (a00 x + a01 y + b0, a10 x + a11 y + b1): the inverse warp, output pixel (x, y).
__kernel void warp(__global const float4* inter, const int W, const int H,
                   __global float4* out, const int width, const int height, const real a00,
                   const real a01, const real a10, const real a11, const real b0,
                   const real b1, const int catmull) {
    const int x = get_global_id(0), y = get_global_id(1);
    if (x >= width || y >= height) return;
    float4 res = (float4)(0.0f);
    const real u = a00 * x + a01 * (real)y + b0;
    const real v = a10 * x + a11 * (real)y + b1;
    if (!(u < -2 || v < -2 || u > W + 1 || v > H + 1)) {
        const int iu = (int)floor(u), iv = (int)floor(v);
        const float fu = (float)(u - iu), fv = (float)(v - iv);
        float4 acc = (float4)(0.0f);
        if (!catmull) {
            const float wu[2] = {1 - fu, fu}, wv[2] = {1 - fv, fv};
            for (int dy = 0; dy < 2; ++dy)
                for (int dx = 0; dx < 2; ++dx) {
                    const float w = wu[dx] * wv[dy];
                    acc += w * texel(inter, W, H, iu + dx, iv + dy);
                }
        } else {
            float wu[4], wv[4];
            catmullRom(fu, wu);
            catmullRom(fv, wv);
            for (int dy = 0; dy < 4; ++dy)
                for (int dx = 0; dx < 4; ++dx) {
                    const float w = wu[dx] * wv[dy];
                    acc += w * texel(inter, W, H, iu + dx - 1, iv + dy - 1);
                }
        }
        // Catmull-Rom overshoots: keep premultiplied colour within [0, alpha].
        res.w = clamp(acc.w, 0.0f, 1.0f);
        res.x = clamp(acc.x, 0.0f, res.w);
        res.y = clamp(acc.y, 0.0f, res.w);
        res.z = clamp(acc.z, 0.0f, res.w);
    }
    out[(long)y * width + x] = res;
}
