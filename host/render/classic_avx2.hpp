// The classic renderer's unshaded inner loop, eight pixels at a time (AVX2): the portable
// loop's arithmetic operation for operation, so both give bit-identical images.
#pragma once
#include <cstddef>
#include <cstdint>

#include "render/slice_placement.hpp"

namespace fsw {

// One slice row's sampling and classification. Pixel x samples the taps row[x + off],
// row[x + off + 1] and the same one row (`rowStride`) below with the bilinear weights wi, wj
// (float taps); a sample in (lo, hi) is
// classified by `table` (ClassificationLut's layout: kEntries x premultiplied RGBA, linear
// between entries). With `terminate` a pixel reaching `ert` is marked opaque.
struct UnshadedRun {
    const float* row = nullptr;
    int off = 0;
    int64_t rowStride = 0;
    float wi = 0, wj = 0;
    const float* table = nullptr;
    float lo = 0, hi = 0;
    bool terminate = false;
    float ert = 1;
};

// Composites pixels [u, end] of `run` front to back onto a row of the intermediate image
// (premultiplied RGBA per pixel at dst + 4 x), skipping the opaque pixels of `links`. The taps
// are read up to 7 floats past row[end + off + 1] (SliceStack::kTailPad). Returns the samples
// walked (the pixels of [u, end] not opaque). Only call when avx2Enabled().
int64_t compositeRunUnshadedAvx2(const UnshadedRun& run, OpaqueLinks& links, int u, int end,
                                 float* dst);

}  // namespace fsw
