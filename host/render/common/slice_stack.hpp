// The volume permuted to standard object space (i, j, k) for one principal axis: a stack
// of K slices of I x J normalized floats, padded with one zero column and row so bilinear
// taps never leave the array (and with zeros before and after the stack, for vector loops),
// min-max blocks for skipping transparent regions, optionally central-difference gradients
// (with respect to i, j, k) and 8-bit codes.
#pragma once
#include <array>
#include <memory>
#include <cstdint>
#include <functional>
#include <vector>

#include "fsw/volume.hpp"

namespace fsw {

struct SliceStack {
    static constexpr int kBlock = 8;  // voxels per min-max block along i
    // Zero floats before the first slice and after the last, so vector loops may read a few
    // taps before a row start or past a row end.
    static constexpr int kHeadPad = 8;
    static constexpr int kTailPad = 16;

    int I = 0, J = 0, K = 0;
    int64_t rowStride = 0, sliceStride = 0;  // (I + 1), (I + 1) (J + 1)
    std::vector<float> values;  // kHeadPad zeros, the padded slices (i fastest), kTailPad zeros
    // The same voxels as 8-bit codes in the same layout (empty unless buildCodes was called):
    // the classic renderer's samples are then interpolated from the codes and normalized after,
    // s = (bilerp(codes) - codeZero) * codeScale, reading a quarter of the bytes.
    std::vector<uint8_t> codes;
    float codeZero = 0, codeScale = 0;
    // The normalized value of an (interpolated) code.
    float codeValue(float code) const { return (code - codeZero) * codeScale; }
    int blocksPerRow = 0;
    // Block b of row pair (j0, j0 + 1) of slice k covers voxels i in [8b, 8b + 8]:
    // index (k * J + j0) * blocksPerRow + b.
    std::vector<float> blockMin, blockMax;
    std::vector<float> gradients;  // 3 floats (d/di, d/dj, d/dk) per padded voxel; may be empty

    // The bytes the stack holds.
    uint64_t bytes() const {
        return (values.size() + blockMin.size() + blockMax.size() + gradients.size()) *
                   sizeof(float) +
               codes.size();
    }

    // Position of voxel (i, j, k) in `values` (gradients: 3 x that).
    int64_t index(int i, int j, int k) const {
        return kHeadPad + i + rowStride * j + sliceStride * k;
    }
    std::size_t blockIndex(int k, int j0, int b) const {
        return (std::size_t(k) * J + j0) * blocksPerRow + b;
    }

    // Builds the stack from a normalized volume (x fastest, `dims`) for the permutation
    // `perm` ((i, j, k) = (p[perm[0]], p[perm[1]], p[perm[2]])).
    static SliceStack build(const std::vector<float>& normalized, const Dims& dims,
                            const std::array<int, 3>& perm, int threads);
    // Adds central-difference gradients (one-sided at the borders).
    void buildGradients(int threads);
    // Adds the codes of an 8-bit volume (x fastest, the dims and permutation of build), whose
    // normalized value is (code - zero) * scale (zero: the code of normalized 0, exactly), and
    // makes the min-max blocks those of the codes' samples.
    void buildCodes(const uint8_t* voxels, const Dims& dims, const std::array<int, 3>& perm,
                    float zero, float scale, int threads);
    // Stacks of at least this many bytes of floats get codes where the volume has 8 bits (a
    // setting, for tests): below it the floats stay in the caches and decoding only costs.
    static std::size_t& codedTapsMinBytes();
};

// The runs of visible min-max blocks of every row pair (k, j0) of a slice stack for one
// transfer function: a renderer walks these instead of testing every block (VolPack's
// run-length skipping of transparent voxels, at block granularity); the AVX2 loops visit the
// same blocks by their bits (avx2_row_blocks.hpp), the portable loops by the runs.
struct VisibleBlockRuns {
    // Row pair r = k * J + j0 has runs offsets[r] .. offsets[r + 1] - 1, each a [b0, b1) pair in
    // bounds, stored contiguously in row-pair order (a band's rows share cache lines).
    std::vector<uint32_t> offsets;
    std::vector<uint16_t> bounds;
    // The same as bits: block b of row pair r is visible when bit b % 64 of
    // bits[r * words + b / 64] is set.
    int words = 0;
    std::vector<uint64_t> bits;
    // Per slice k, the first and last j0 whose row pair has a run (first > last: none), so that
    // a renderer need not visit the empty row pairs above and below them one by one.
    std::vector<std::array<int, 2>> rowsWithRuns;

    // The bytes the runs hold.
    uint64_t bytes() const {
        return offsets.size() * sizeof(uint32_t) + bounds.size() * sizeof(uint16_t) +
               bits.size() * sizeof(uint64_t) + rowsWithRuns.size() * sizeof(rowsWithRuns[0]);
    }

    // `transparent(lo, hi)`: whether a block with that min and max is skipped.
    static VisibleBlockRuns build(const SliceStack& s,
                                  const std::function<bool(float, float)>& transparent,
                                  int threads);
    const uint16_t* runs(std::size_t rowPair) const {
        return bounds.data() + 2 * std::size_t(offsets[rowPair]);
    }
    int count(std::size_t rowPair) const { return int(offsets[rowPair + 1] - offsets[rowPair]); }
    const uint64_t* blockBits(std::size_t rowPair) const {
        return bits.data() + rowPair * std::size_t(words);
    }
};

// The bytes of a renderer's stacks (by principal axis, built or not) and their block runs.
inline uint64_t stacksBytes(const std::array<std::unique_ptr<SliceStack>, 3>& stacks,
                            const std::array<VisibleBlockRuns, 3>& runs) {
    uint64_t b = 0;
    for (std::size_t a = 0; a < 3; ++a) {
        if (stacks[a]) b += stacks[a]->bytes();
        b += runs[a].bytes();
    }
    return b;
}

}  // namespace fsw
