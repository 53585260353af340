// Permuted, padded slice stacks with min-max blocks and gradients.
#include "render/common/slice_stack.hpp"

#include <algorithm>
#include <sstream>

#include "fsw/error.hpp"
#include "util/memory.hpp"
#include "util/parallel.hpp"
#include "volume/view_samples.hpp"

namespace fsw {

namespace {

// The voxels of `src` (x fastest, `dims`) permuted into the padded stack layout of `s` at `dst`,
// each converted by `convert`.
template <typename T, typename U, typename Convert>
void permuteInto(const SliceStack& s, const T* src, const Dims& dims,
                 const std::array<int, 3>& perm, U* dst, Convert convert, int threads) {
    // Object stride of each permuted axis.
    const int64_t objStride[3] = {1, dims[0], dims[0] * dims[1]};
    const int64_t di = objStride[perm[0]], dj = objStride[perm[1]], dk = objStride[perm[2]];
    parallelFor(s.K, threads, 1, [&](int64_t k0, int64_t k1) {
        for (int64_t k = k0; k < k1; ++k)
            for (int j = 0; j < s.J; ++j) {
                U* out = dst + s.index(0, j, int(k));
                const T* row = src + (dk * k + dj * j);
                for (int i = 0; i < s.I; ++i) out[i] = convert(row[di * i]);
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

StackSource StackSource::of(const VolumeView& v, int threads) {
    StackSource src;
    src.dims = v.dims();
    const double lo = v.range().lo, hi = v.range().hi;
    if (v.type() != ScalarType::UInt8 || !(hi > lo))
        return ofNormalized(normalizedSamples(v, threads), v.dims());
    src.codes = denseCodes(v, threads);
    // The very expression of normalizedSamples, per code.
    const double inv = 1.0 / (hi - lo);
    for (int c = 0; c < 256; ++c)
        src.codeValues[std::size_t(c)] = float(std::clamp((c - lo) * inv, -1e30, 1e30));
    src.codeZero = float(lo);
    src.codeScale = float(inv);
    return src;
}

StackSource StackSource::ofNormalized(std::vector<float> normalized, const Dims& dims) {
    StackSource src;
    src.dims = dims;
    src.normalized = std::move(normalized);
    return src;
}

uint64_t SliceStack::valueBytes(const Dims& dims, const std::array<int, 3>& perm) {
    const uint64_t I = uint64_t(dims[perm[0]]), J = uint64_t(dims[perm[1]]);
    const uint64_t K = uint64_t(dims[perm[2]]);
    return (kHeadPad + (I + 1) * (J + 1) * K + kTailPad) * sizeof(float);
}

uint64_t SliceStack::estimateBytes(const Dims& dims, const std::array<int, 3>& perm, bool coded,
                                   bool gradients) {
    const uint64_t values = valueBytes(dims, perm), taps = values / sizeof(float);
    const uint64_t I = uint64_t(dims[perm[0]]), J = uint64_t(dims[perm[1]]);
    const uint64_t blocks = uint64_t(dims[perm[2]]) * J * ((I + kBlock - 1) / kBlock);
    return (coded ? taps : values) + 2 * blocks * sizeof(float) + (gradients ? 3 * values : 0);
}

void makeRoomForStack(std::array<std::unique_ptr<SliceStack>, 3>& stacks,
                      std::array<VisibleBlockRuns, 3>& runs, int axis, uint64_t need, uint64_t held,
                      uint64_t budget, const char* who) {
    const uint64_t stacked = stacksBytes(stacks, runs);
    const bool given = budget != 0;
    if (!given) {
        const uint64_t avail = availableMemoryBytes();
        budget = avail == UINT64_MAX ? UINT64_MAX : held + stacked + avail;
    }
    if (held + stacked + need <= budget) return;
    const std::size_t a = std::size_t(axis);
    const uint64_t own = (stacks[a] ? stacks[a]->bytes() : 0) + runs[a].bytes();
    if (held + own + need > budget) {
        constexpr double kMiB = 1024.0 * 1024.0;
        std::ostringstream m;
        m.precision(1);
        m << std::fixed << who << ": the slice stack of principal axis "
          << "xyz"[a] << " needs " << double(own + need) / kMiB
          << " MiB besides the renderer's copy of the volume (" << double(held) / kMiB
          << " MiB), over ";
        if (given)
            m << "the memory budget of " << double(budget) / kMiB
              << " MiB (RenderOptions::memoryBudget, --max-memory)";
        else
            m << "the " << double(budget - held - stacked) / kMiB
              << " MiB of memory available (besides what the renderer holds)";
        throw InputError(m.str());
    }
    for (std::size_t other = 0; other < 3; ++other)
        if (other != a) {
            stacks[other].reset();
            runs[other] = VisibleBlockRuns();
        }
}

SliceStack& stackForFrame(std::array<std::unique_ptr<SliceStack>, 3>& stacks,
                          std::array<VisibleBlockRuns, 3>& runs, const StackSource& src,
                          const StackRequest& q, bool& blocksChanged) {
    std::unique_ptr<SliceStack>& s = stacks[std::size_t(q.axis)];
    const uint64_t values = SliceStack::valueBytes(src.dims, q.perm);
    const uint64_t deciding =
        q.wholeDims[0] > 0 ? SliceStack::valueBytes(q.wholeDims, q.perm) : values;
    const bool coded = q.cpuFrame && src.coded() && deciding >= SliceStack::codedTapsMinBytes();
    uint64_t need = 0;
    if (!s)
        need = SliceStack::estimateBytes(src.dims, q.perm, coded, q.gradients);
    else
        need = (coded && s->codes.empty() ? values / sizeof(float) : 0) +
               (!coded && s->values.empty() ? values : 0) +
               (q.gradients && s->gradients.empty() ? 3 * values : 0);
    if (need) makeRoomForStack(stacks, runs, q.axis, need, src.bytes(), q.budget, q.who);
    blocksChanged = false;
    if (!s) {
        s = std::make_unique<SliceStack>(SliceStack::build(src, q.perm, coded, q.threads));
        blocksChanged = true;
    } else if (coded && s->codes.empty()) {
        s->addCodes(src, q.threads);
        blocksChanged = true;
    }
    if (!coded) s->addValues(src, q.threads);
    if (q.gradients) s->buildGradients(src, q.threads);
    return *s;
}

void SliceStack::addCodes(const StackSource& src, int threads) {
    if (!codes.empty() || !src.coded()) return;
    codes.assign(std::size_t(valueBytes(src.dims, perm) / sizeof(float)), 0);
    codeZero = src.codeZero;
    codeScale = src.codeScale;
    permuteInto(
        *this, src.codes.data(), src.dims, perm, codes.data(), [](uint8_t c) { return c; },
        threads);
    blockExtremes(
        *this, codes.data(), [&](uint8_t c) { return codeValue(float(c)); }, threads);
}

void SliceStack::addValues(const StackSource& src, int threads) {
    if (!values.empty()) return;
    values.assign(std::size_t(valueBytes(src.dims, perm) / sizeof(float)), 0.0f);
    if (src.coded())
        permuteInto(
            *this, src.codes.data(), src.dims, perm, values.data(),
            [&](uint8_t c) { return src.codeValues[c]; }, threads);
    else
        permuteInto(
            *this, src.normalized.data(), src.dims, perm, values.data(), [](float v) { return v; },
            threads);
}

SliceStack SliceStack::build(const StackSource& src, const std::array<int, 3>& perm, bool codedTaps,
                             int threads) {
    SliceStack s;
    const Dims& dims = src.dims;
    s.perm = perm;
    s.I = int(dims[perm[0]]);
    s.J = int(dims[perm[1]]);
    s.K = int(dims[perm[2]]);
    s.rowStride = s.I + 1;
    s.sliceStride = s.rowStride * (s.J + 1);
    // Tap index i0 runs over [0, I - 1] (I - 1 when a slice sits on an integer offset).
    s.blocksPerRow = (s.I + kBlock - 1) / kBlock;
    if (codedTaps && src.coded()) {
        s.addCodes(src, threads);
        return s;
    }
    s.addValues(src, threads);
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

void SliceStack::buildGradients(const StackSource& src, int threads) {
    if (!gradients.empty()) return;
    gradients.assign(std::size_t(valueBytes(src.dims, perm) / sizeof(float)) * 3, 0.0f);
    // Central differences of the taps `p` (one-sided at the borders; pads never read).
    auto build = [&](const auto* data, auto value) {
        auto diff = [&](const auto* p, int64_t stride, int pos, int n) -> float {
            if (n < 2) return 0.0f;
            if (pos == 0) return value(p[stride]) - value(p[0]);
            if (pos == n - 1) return value(p[0]) - value(p[-stride]);
            return 0.5f * (value(p[stride]) - value(p[-stride]));
        };
        parallelFor(K, threads, 1, [&](int64_t k0, int64_t k1) {
            for (int64_t k = k0; k < k1; ++k)
                for (int j = 0; j < J; ++j)
                    for (int i = 0; i < I; ++i) {
                        const int64_t idx = index(i, j, int(k));
                        const auto* p = data + idx;
                        float* g = &gradients[std::size_t(idx) * 3];
                        g[0] = diff(p, 1, i, I);
                        g[1] = diff(p, rowStride, j, J);
                        g[2] = diff(p, sliceStride, int(k), K);
                    }
        });
    };
    if (!values.empty())
        build(values.data(), [](float v) { return v; });
    else
        build(codes.data(), [&](uint8_t c) { return src.codeValues[c]; });
}

}  // namespace fsw
