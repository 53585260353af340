// Permuted, padded slice stacks with min-max blocks and gradients.
#include "render/common/slice_stack.hpp"

#include <algorithm>

#include "util/parallel.hpp"

namespace fsw {

namespace {

// The voxels of `src` (x fastest, `dims`) permuted into the padded stack layout of `s` at `dst`.
template <typename T>
void permuteInto(const SliceStack& s, const T* src, const Dims& dims,
                 const std::array<int, 3>& perm, T* dst, int threads) {
    // Object stride of each permuted axis.
    const int64_t objStride[3] = {1, dims[0], dims[0] * dims[1]};
    const int64_t di = objStride[perm[0]], dj = objStride[perm[1]], dk = objStride[perm[2]];
    parallelFor(s.K, threads, 1, [&](int64_t k0, int64_t k1) {
        for (int64_t k = k0; k < k1; ++k)
            for (int j = 0; j < s.J; ++j) {
                T* out = dst + s.index(0, j, int(k));
                const T* row = src + (dk * k + dj * j);
                for (int i = 0; i < s.I; ++i) out[i] = row[di * i];
            }
    });
}

// The min-max blocks of `s` from the taps `data` (its layout), as the samples `value(tap)`
// of constant blocks would be. Block b of row pair (j0, j0 + 1) covers taps i in [8 b, 8 b + 8].
template <typename T, typename Value>
void blockExtremes(SliceStack& s, const T* data, Value value, int threads) {
    constexpr int kBlock = SliceStack::kBlock;
    s.blockMin.assign(std::size_t(s.K) * s.J * s.blocksPerRow, 0.0f);
    s.blockMax.assign(s.blockMin.size(), 0.0f);
    parallelFor(s.K, threads, 1, [&](int64_t k0, int64_t k1) {
        for (int64_t k = k0; k < k1; ++k)
            for (int j0 = 0; j0 < s.J; ++j0) {
                const int j1 = std::min(j0 + 1, s.J - 1);
                for (int b = 0; b < s.blocksPerRow; ++b) {
                    const int ia = b * kBlock, ib = std::min(ia + kBlock, s.I - 1);
                    T lo = data[s.index(ia, j0, int(k))], hi = lo;
                    for (int j : {j0, j1})
                        for (int i = ia; i <= ib; ++i) {
                            const T v = data[s.index(i, j, int(k))];
                            lo = std::min(lo, v);
                            hi = std::max(hi, v);
                        }
                    const std::size_t bi = s.blockIndex(int(k), j0, b);
                    s.blockMin[bi] = value(lo);
                    s.blockMax[bi] = value(hi);
                }
            }
    });
}

}  // namespace

std::size_t& SliceStack::codedTapsMinBytes() {
    static std::size_t bytes = std::size_t(16) << 20;
    return bytes;
}

void SliceStack::buildCodes(const uint8_t* voxels, const Dims& dims, const std::array<int, 3>& perm,
                            float zero, float scale, int threads) {
    codes.assign(values.size(), 0);
    codeZero = zero;
    codeScale = scale;
    permuteInto(*this, voxels, dims, perm, codes.data(), threads);
    // The blocks from the codes: a constant block samples to exactly its normalized code, which
    // may differ from its float value in the last bit.
    blockExtremes(
        *this, codes.data(), [&](uint8_t c) { return codeValue(float(c)); }, threads);
}

SliceStack SliceStack::build(const std::vector<float>& src, const Dims& dims,
                             const std::array<int, 3>& perm, int threads) {
    SliceStack s;
    s.I = int(dims[perm[0]]);
    s.J = int(dims[perm[1]]);
    s.K = int(dims[perm[2]]);
    s.rowStride = s.I + 1;
    s.sliceStride = s.rowStride * (s.J + 1);
    s.values.assign(kHeadPad + std::size_t(s.sliceStride) * s.K + kTailPad, 0.0f);
    permuteInto(s, src.data(), dims, perm, s.values.data(), threads);
    // Tap index i0 runs over [0, I - 1] (I - 1 when a slice sits on an integer offset).
    s.blocksPerRow = (s.I + kBlock - 1) / kBlock;
    blockExtremes(
        s, s.values.data(), [](float v) { return v; }, threads);
    return s;
}

VisibleBlockRuns VisibleBlockRuns::build(const SliceStack& s,
                                         const std::function<bool(float, float)>& transparent,
                                         int threads) {
    VisibleBlockRuns r;
    const std::size_t rows = std::size_t(s.K) * std::size_t(s.J);
    // Pass 1: which blocks are visible, and the runs per row pair; pass 2: the runs in place.
    std::vector<uint8_t> visible(s.blockMin.size());
    std::vector<uint32_t> count(rows + 1, 0);
    r.words = (s.blocksPerRow + 63) / 64;
    r.bits.assign(rows * std::size_t(r.words), 0);
    parallelFor(int64_t(rows), threads, 64, [&](int64_t r0, int64_t r1) {
        for (int64_t row = r0; row < r1; ++row) {
            const std::size_t b0 = std::size_t(row) * std::size_t(s.blocksPerRow);
            uint64_t* rowBits = &r.bits[std::size_t(row) * std::size_t(r.words)];
            uint32_t n = 0;
            bool inRun = false;
            for (int b = 0; b < s.blocksPerRow; ++b) {
                const bool vis =
                    !transparent(s.blockMin[b0 + std::size_t(b)], s.blockMax[b0 + std::size_t(b)]);
                visible[b0 + std::size_t(b)] = vis;
                rowBits[b / 64] |= uint64_t(vis) << (b % 64);
                if (vis && !inRun) ++n;
                inRun = vis;
            }
            count[std::size_t(row)] = n;
        }
    });
    r.offsets.assign(rows + 1, 0);
    for (std::size_t row = 0; row < rows; ++row) r.offsets[row + 1] = r.offsets[row] + count[row];
    r.rowsWithRuns.assign(std::size_t(s.K), {s.J, -1});
    for (int k = 0; k < s.K; ++k)
        for (int j = 0; j < s.J; ++j)
            if (count[std::size_t(k) * std::size_t(s.J) + std::size_t(j)]) {
                std::array<int, 2>& range = r.rowsWithRuns[std::size_t(k)];
                range[0] = std::min(range[0], j);
                range[1] = j;
            }
    r.bounds.assign(2 * std::size_t(r.offsets[rows]), 0);
    parallelFor(int64_t(rows), threads, 64, [&](int64_t r0, int64_t r1) {
        for (int64_t row = r0; row < r1; ++row) {
            const std::size_t b0 = std::size_t(row) * std::size_t(s.blocksPerRow);
            uint16_t* out = &r.bounds[2 * std::size_t(r.offsets[std::size_t(row)])];
            int n = 0;
            bool inRun = false;
            for (int b = 0; b < s.blocksPerRow; ++b) {
                const bool vis = visible[b0 + std::size_t(b)] != 0;
                if (vis && !inRun) out[2 * n] = uint16_t(b);
                if (!vis && inRun) out[2 * n++ + 1] = uint16_t(b);
                inRun = vis;
            }
            if (inRun) out[2 * n++ + 1] = uint16_t(s.blocksPerRow);
        }
    });
    return r;
}

void SliceStack::buildGradients(int threads) {
    if (!gradients.empty()) return;
    gradients.assign(values.size() * 3, 0.0f);
    auto diff = [](const float* p, int64_t stride, int pos, int n) -> float {
        if (n < 2) return 0.0f;
        if (pos == 0) return p[stride] - p[0];
        if (pos == n - 1) return p[0] - p[-stride];
        return 0.5f * (p[stride] - p[-stride]);
    };
    parallelFor(K, threads, 1, [&](int64_t k0, int64_t k1) {
        for (int64_t k = k0; k < k1; ++k)
            for (int j = 0; j < J; ++j)
                for (int i = 0; i < I; ++i) {
                    const int64_t idx = index(i, j, int(k));
                    const float* p = &values[std::size_t(idx)];
                    float* g = &gradients[std::size_t(idx) * 3];
                    g[0] = diff(p, 1, i, I);
                    g[1] = diff(p, rowStride, j, J);
                    g[2] = diff(p, sliceStride, int(k), K);
                }
    });
}

}  // namespace fsw
