// The classic renderer's inner loop, eight pixels at a time (AVX2), unshaded or shaded: the
// portable loop's arithmetic operation for operation, so both give bit-identical images.
#pragma once
#include <cstddef>
#include <cstdint>

#include "render/common/row_visit.hpp"
#include "render/common/slice_placement.hpp"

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

// Which pixels of a slice row pair are composited: those of [first, end] whose tap block is
// visible and which are not opaque (RowVisitPixels). Tap i0 = x + off of pixel x lies in
// min-max block i0 / 8; block b is visible when bit b % 64 of tapBits[b / 64] is set (tapWords
// words).
struct ClassicRowPixels : RowVisitPixels {
    const uint64_t* tapBits = nullptr;
    int tapWords = 0;
};

// Composites the pixels `px` of `run` front to back onto a row of the intermediate image stored
// planar (planar_rows.hpp, whole blocks), marking the pixels that reach `run.ert` opaque in
// `links` (data()[x] != x: opaque; the links are not walked, only read and written as flags).
// Works in aligned blocks of eight pixels, visited by the set bits of the visible and open
// blocks (no branch per run of blocks), so the taps are read from up to 7 floats before
// row[first + off] (SliceStack::kHeadPad) to 7 floats past row[end + off + 1] (kTailPad), the
// gradients likewise. Returns the samples walked (the pixels composited or tested). Only call
// when avx2Enabled().
int64_t compositeClassicRowAvx2(const ClassicRun& run, const ClassicRowPixels& px,
                                OpaqueLinks& links, float* planarRow);

}  // namespace fsw
