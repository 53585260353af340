// The warp: resamples the intermediate (sheared) image into the final image through the
// 2D affine map of the factorization, with a bilinear or Catmull-Rom filter.
#pragma once
#include "fsw/factorization.hpp"
#include "fsw/image.hpp"
#include "fsw/render.hpp"

namespace fsw {

// `uvScale` compensates a zoomed intermediate image: intermediate pixel (u', v') holds
// sheared position (u' / uvScale[0], v' / uvScale[1]) (1 for the classic renderer).
Image warpImage(const Image& intermediate, const ShearWarp& sw, int width, int height,
                WarpFilter filter, int threads, std::array<double, 2> uvScale = {1.0, 1.0});
// The same into `out`, reusing its buffer when it is width x height already.
void warpImageInto(Image& out, const Image& intermediate, const ShearWarp& sw, int width,
                   int height, WarpFilter filter, int threads,
                   std::array<double, 2> uvScale = {1.0, 1.0});

}  // namespace fsw
