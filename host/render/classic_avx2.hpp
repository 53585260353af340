// The classic renderer's inner loop, eight pixels at a time (AVX2), unshaded or shaded: the
// portable loop's arithmetic operation for operation, so both give bit-identical images.
#pragma once
#include <cstddef>
#include <cstdint>

#include "render/slice_placement.hpp"

namespace fsw {

class HeadlightShader;

// One slice row's sampling and classification. Pixel x samples the taps row[x + off],
// row[x + off + 1] and the same one row (`rowStride`) below with the bilinear weights wi, wj
// (float taps, or coded ones); a sample in (lo, hi) is classified by `table` (ClassificationLut's
// layout: kEntries x premultiplied RGBA, linear between entries). With a `shader`, the sample is
// shaded with the gradient interpolated likewise from `gradients` (SliceStack::gradients at
// the row's first voxel, 3 floats per voxel). With `terminate` a pixel reaching `ert` is
// marked opaque.
struct ClassicRun {
    const float* row = nullptr;
    int off = 0;
    int64_t rowStride = 0;
    float wi = 0, wj = 0;
    const float* table = nullptr;
    float lo = 0, hi = 0;
    bool terminate = false;
    float ert = 1;
    const HeadlightShader* shader = nullptr;
    const float* gradients = nullptr;
    // With `codes` (SliceStack::codes at the row's first voxel) the taps are these instead of
    // `row`'s floats, and the sample is (bilerp(codes) - codeZero) * codeScale.
    const uint8_t* codes = nullptr;
    float codeZero = 0, codeScale = 0;
};

// Composites pixels [u, end] of `run` front to back onto a row of the intermediate image
// stored planar (planar_rows.hpp, whole blocks), skipping the opaque pixels of `links`. Works
// in aligned blocks of eight pixels, so the taps are read from up to 7 floats before
// row[u + off] (SliceStack::kHeadPad) to 7 floats past row[end + off + 1] (kTailPad), the
// gradients likewise. Returns the samples walked (the pixels of [u, end] not opaque). Only call
// when avx2Enabled().
int64_t compositeClassicRunAvx2(const ClassicRun& run, OpaqueLinks& links, int u, int end,
                                float* planarRow);

}  // namespace fsw
