// The classic renderer's unshaded inner loop, eight pixels at a time (AVX2): the portable
// loop's arithmetic operation for operation, so both give bit-identical images.
#pragma once
#include <cstddef>
#include <cstdint>

#include "render/slice_placement.hpp"

namespace fsw {

// One run of a slice row composited onto a row of the intermediate image (premultiplied RGBA
// per pixel at dst + 4 x). Pixel x of [u, end] samples the
// taps row[x + off], row[x + off + 1] and the same one row (`rowStride`) below with the
// bilinear weights wi, wj; a sample in (lo, hi) is classified by `table` (ClassificationLut's
// layout: kEntries x premultiplied RGBA, linear between entries) and composited front to back.
// Opaque pixels of `links` are skipped; with `terminate` a pixel reaching `ert` is marked
// opaque. The taps are read 8 floats past row[end + off + 1] (SliceStack::kTailPad). Returns
// the samples walked
// (the pixels of [u, end] not opaque). Only call when avx2Enabled().
int64_t compositeRunUnshadedAvx2(const float* row, int off, int64_t rowStride, float wi, float wj,
                                 const float* table, float lo, float hi, bool terminate, float ert,
                                 OpaqueLinks& links, int u, int end, float* dst);

}  // namespace fsw
