// The volume permuted to standard object space (i, j, k) for one principal axis: a stack
// of K slices of I x J normalized floats, padded with one zero column and row so bilinear
// taps never leave the array (and with zeros before and after the stack, for vector loops),
// min-max blocks for skipping transparent regions, optionally central-difference gradients
// (with respect to i, j, k) and 8-bit codes.
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "fsw/render.hpp"
#include "fsw/volume.hpp"
#include "fsw/volume_view.hpp"

namespace fsw {

// A renderer's own copy of its volume, from which the slice stacks of every principal axis are
// built: the normalized floats, or for an 8-bit volume with a range only its codes (a quarter
// of the bytes), each code standing for the float normalizedSamples gives it, so that a float
// stack built from either is the same bit for bit.
struct StackSource {
    Dims dims{};
    std::vector<float> normalized;        // x fastest; empty when coded
    std::vector<uint8_t> codes;           // an 8-bit volume's voxels, x fastest
    std::array<float, 256> codeValues{};  // the normalized float of each code
    float codeZero = 0, codeScale = 0;    // the coded taps' normalization (SliceStack::codeValue)

    // Codes for an 8-bit view whose range is not a point, normalized floats otherwise.
    static StackSource of(const VolumeView& v, int threads);
    static StackSource ofNormalized(std::vector<float> normalized, const Dims& dims);
    bool coded() const { return !codes.empty(); }
    uint64_t bytes() const { return normalized.size() * sizeof(float) + codes.size(); }
};

struct SliceStack {
    static constexpr int kBlock = 8;  // voxels per min-max block along i
    // Zero floats before the first slice and after the last, so vector loops may read a few
    // taps before a row start or past a row end.
    static constexpr int kHeadPad = 8;
    static constexpr int kTailPad = 16;

    int I = 0, J = 0, K = 0;
    std::array<int, 3> perm{0, 1, 2};        // (i, j, k) = object axes (perm[0], perm[1], perm[2])
    int64_t rowStride = 0, sliceStride = 0;  // (I + 1), (I + 1) (J + 1)
    // kHeadPad zeros, the padded slices (i fastest), kTailPad zeros; empty in a stack of codes
    // alone (build with codedTaps), until addValues.
    std::vector<float> values;
    // The same voxels as 8-bit codes in the same layout (empty unless the source is coded and
    // they were asked for): CPU frames then interpolate their samples from the codes and
    // normalize after, s = (bilerp(codes) - codeZero) * codeScale, reading a quarter of the bytes.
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

    // The stack of `src` for the permutation `perm`: with `codedTaps` (a coded source only)
    // its codes alone, their min-max blocks those of the codes' samples; else its floats.
    static SliceStack build(const StackSource& src, const std::array<int, 3>& perm, bool codedTaps,
                            int threads);
    // Adds the floats (an OpenCL frame of a stack of codes); the blocks stay as they are.
    void addValues(const StackSource& src, int threads);
    // Adds the codes of a coded source, and makes the min-max blocks those of the codes'
    // samples: a constant block samples to exactly its normalized code, which may differ from
    // its float value in the last bit.
    void addCodes(const StackSource& src, int threads);
    // Adds central-difference gradients (one-sided at the borders) of the floats, or of the
    // codes' floats (src.codeValues) in a stack of codes: the same gradients either way.
    void buildGradients(const StackSource& src, int threads);
    // The bytes of the floats of a stack of `dims` permuted by `perm`.
    static uint64_t valueBytes(const Dims& dims, const std::array<int, 3>& perm);
    // The bytes a stack built so would hold: codes or floats, the min-max blocks and, with
    // `gradients`, 3 floats a voxel.
    static uint64_t estimateBytes(const Dims& dims, const std::array<int, 3>& perm, bool coded,
                                  bool gradients);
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

// Makes room for the stack of principal axis `axis` (`need` more bytes) under `budget`
// (0: held + the available memory), where the renderer holds `held` bytes besides its stacks:
// drops the stacks (and block runs) of the other axes when all would not fit, and throws
// InputError ("<who>: ... needs N MiB ... budget M MiB") when the axis's own stack would not.
void makeRoomForStack(std::array<std::unique_ptr<SliceStack>, 3>& stacks,
                      std::array<VisibleBlockRuns, 3>& runs, int axis, uint64_t need, uint64_t held,
                      uint64_t budget, const char* who);

// What a frame needs of the stack of its principal axis.
struct StackRequest {
    int axis = 2;
    std::array<int, 3> perm{0, 1, 2};
    bool gradients = false;  // shading
    // A CPU frame samples coded taps where the stack qualifies (a coded source, the stack's
    // floats at least SliceStack::codedTapsMinBytes); an OpenCL frame needs the floats.
    bool cpuFrame = true;
    uint64_t budget = 0;  // RenderOptions::memoryBudget
    // A brick's whole volume, whose stack's size decides the coded taps (0: the source's own).
    Dims wholeDims{0, 0, 0};
    const char* who = "";
    int threads = 0;

    // The request of a frame of principal axis `axis` (permutation `perm`) under `opt`.
    static StackRequest of(int axis, const std::array<int, 3>& perm, const RenderOptions& opt,
                           bool cpuFrame, const char* who, int threads) {
        StackRequest q;
        q.axis = axis;
        q.perm = perm;
        q.gradients = opt.shading.enabled;
        q.cpuFrame = cpuFrame;
        q.budget = opt.memoryBudget;
        q.who = who;
        q.threads = threads;
        return q;
    }
};

// The stack of the request's axis, built or completed from `src` as the frame needs, after
// makeRoomForStack. `blocksChanged` is set when its min-max blocks are new (block runs made
// for the old ones are stale).
SliceStack& stackForFrame(std::array<std::unique_ptr<SliceStack>, 3>& stacks,
                          std::array<VisibleBlockRuns, 3>& runs, const StackSource& src,
                          const StackRequest& q, bool& blocksChanged);

}  // namespace fsw
