// The pre-integrated renderer's inner loop (nearest or bilinear table lookup, shaded or not), eight
// slabs at a time (AVX2): the portable loop's arithmetic operation for operation, so both give
// bit-identical images. Both scalars of a slab are interpolated afresh (the portable loop's
// buffer slices hold the very same values).
#pragma once
#include <cstddef>
#include <cstdint>

#include "render/preintegrated/preintegrated_table.hpp"
#include "render/common/row_visit.hpp"
#include "render/common/slice_placement.hpp"

namespace fsw {

class HeadlightShader;

// One slab row: pixel x's front scalar interpolates front[x + offF], front[x + offF + 1] and
// the same one row (`rowStride`) below with weights wiF, wjF; the back scalar likewise. The
// min-max blocks of the front and back row pairs (blockMinF, ...; block b covers taps
// [8b, 8b + 8]) skip eight pixels at once where `zero` says every slab they hold is
// transparent (no skipping when zero is null).
struct SlabRun {
    const float* front = nullptr;
    const float* back = nullptr;
    // With codes (SliceStack::codes at the rows' first voxels) the taps are these instead of
    // front's and back's floats, and a scalar is (bilerp(codes) - codeZero) * codeScale.
    const uint8_t* codesFront = nullptr;
    const uint8_t* codesBack = nullptr;
    float codeZero = 0, codeScale = 0;
    int offF = 0, offB = 0;
    int64_t rowStride = 0;
    float wiF = 0, wjF = 0, wiB = 0, wjB = 0;
    const float *blockMinF = nullptr, *blockMaxF = nullptr;
    const float *blockMinB = nullptr, *blockMaxB = nullptr;
    const ZeroRanges* zero = nullptr;
    TableView table;
    bool bilinear = false;  // TableView::bilinear, else nearest
    bool terminate = false;
    float ert = 1;
    // With a shader, each slab is shaded with the mean of its front and back gradients,
    // interpolated likewise from gradFront / gradBack (SliceStack::gradients at the rows'
    // first voxels, 3 floats per voxel).
    const HeadlightShader* shader = nullptr;
    const float *gradFront = nullptr, *gradBack = nullptr;
};

// Composites pixels [u, end] of `run` front to back onto a row of the intermediate image stored
// planar (planar_rows.hpp, whole blocks), skipping the opaque pixels of `links`. Works in
// aligned blocks of eight pixels, so taps are read from up to 7 floats before the first
// (SliceStack::kHeadPad) to 7 floats past the last (kTailPad). Returns the slabs looked up: the
// pixels not opaque in the blocks not skipped. Only call when avx2Enabled().
int64_t compositeSlabRunAvx2(const SlabRun& run, OpaqueLinks& links, int u, int end,
                             float* planarRow);

// Which pixels of a slab row are composited: those of [first, end] whose front or back tap
// block is visible (frontBits, backBits: VisibleBlockRuns::bits of the two row pairs,
// tapWords words each) and which are not opaque (RowVisitPixels; the prefetch is of the next
// slab's back slice, `nextSlice` taps past this one's).
struct SlabRowPixels : RowVisitPixels {
    const uint64_t *frontBits = nullptr, *backBits = nullptr;
    int tapWords = 0;
};

// Composites the pixels `px` of `run` (its min-max blocks and `zero` unused) by the set bits of
// their blocks: one loop per row whatever its runs (links read and written as flags, not
// walked). Returns the slabs looked up. Only call when avx2Enabled().
int64_t compositeSlabRowAvx2(const SlabRun& run, const SlabRowPixels& px, OpaqueLinks& links,
                             float* planarRow);

}  // namespace fsw
