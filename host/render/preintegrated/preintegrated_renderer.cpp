// Pre-integrated shear-warp (Schulze et al. 2003) on the CPU: slabs between adjacent slices
// composited front to back onto the intermediate image, each classified by one lookup in the
// pre-integration table at the bilinearly interpolated (front, back) scalars of its ray, then
// warped. As in the classic renderer each thread owns whole rows of the intermediate image
// and walks every slab for them, so the image does not depend on the thread count. The
// buffer slices shrink accordingly to the row being composited: two slice-sized rows indexed
// by the slice's own column (Slice) or one intermediate-image-sized row indexed by the pixel
// (Image); an entry carries the slice it holds, and a scalar that is not buffered (the pixel
// was skipped or not covered by the previous slab) is interpolated afresh by the very same
// expression, so both buffers, and no buffer, give bit-identical images.
#include "render/preintegrated/preintegrated_renderer.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstring>
#include <numeric>
#include <optional>

#include "classify/shading.hpp"
#include "render/common/frame_stats.hpp"
#include "render/common/planar_rows.hpp"
#include "render/common/slice_placement.hpp"
#include "render/common/slice_stack.hpp"
#include "render/preintegrated/preintegrated_avx2.hpp"
#include "render/preintegrated/preintegrated_opencl.hpp"
#include "render/preintegrated/preintegrated_table.hpp"
#include "render/warp/warp.hpp"
#include "util/image_spans.hpp"
#include "util/parallel.hpp"
#include "util/prefetch.hpp"
#include "util/simd.hpp"
#include "util/timer.hpp"
#include "volume/view_samples.hpp"

namespace fsw {

namespace {

// Bilinear interpolation at tap p (upper-left) with weights wi, wj of the taps +1: the
// classic renderer's expression, operation for operation.
inline float bilerp(const float* p, int64_t rowStride, float wi, float wj) {
    const float top = p[0] + wi * (p[1] - p[0]);
    const float* q = p + rowStride;
    const float bot = q[0] + wi * (q[1] - q[0]);
    return top + wj * (bot - top);
}

// bilerp of 8-bit taps, normalized after: the classic renderer's coded expression.
inline float bilerpCoded(const uint8_t* p, int64_t rowStride, float wi, float wj,
                         const SliceStack& S) {
    const float top = float(p[0]) + wi * (float(p[1]) - float(p[0]));
    const uint8_t* q = p + rowStride;
    const float bot = float(q[0]) + wi * (float(q[1]) - float(q[0]));
    return S.codeValue(top + wj * (bot - top));
}

inline void bilerpGradient(const float* G, int64_t rowStride, float wi, float wj, float g[3]) {
    const float* G1 = G + rowStride * 3;
    for (int a = 0; a < 3; ++a) {
        const float t = G[a] + wi * (G[3 + a] - G[a]);
        const float b = G1[a] + wi * (G1[3 + a] - G1[a]);
        g[a] = t + wj * (b - t);
    }
}

// What the row loop needs for one frame.
struct Frame {
    const SliceStack* S = nullptr;
    const AxisPlacement* pi = nullptr;
    const AxisPlacement* pj = nullptr;
    const SlicePlacements* placements = nullptr;  // for a brick's windows
    int W = 0;
    bool frontIsK0 = true;
    TableView table;
    const ZeroRanges* zero = nullptr;
    bool skipEmpty = true, terminate = true;
    float ert = 0.99f;
    const HeadlightShader* shader = nullptr;  // null: unshaded
    Image* inter = nullptr;
    std::array<int, 2>* interSpans = nullptr;  // its rows' nonzero spans (AVX2 bands)
    bool vector = false;                       // the AVX2 loop
    bool bilinear = false;                     // TableLookup::Bilinear
    // Blocks outside these runs hold only scalars whose slabs with any other such block are
    // transparent (slabRuns); null: none known.
    const VisibleBlockRuns* runs = nullptr;
};

// Per-thread buffer rows. Slice: two rows of I entries (slice order m in row m & 1, at the
// slice's tap column); Image: one row of W entries at the pixel. tag = slice order held.
struct RowBuffers {
    std::vector<float> value, gradient;
    std::vector<int> tag;
    int n = 0;  // entries per buffer row
};

template <bool kShade, TableLookup kLookup, bool kImageBuffer>
int64_t compositeRows(const Frame& f, int v0, int v1) {
    const SliceStack& S = *f.S;
    const int I = S.I, J = S.J, K = S.K, W = f.W;
    const int64_t rs = S.rowStride;
    // Locals, so that stores through float pointers need not reload them.
    const TableView table = f.table;
    const bool skipEmpty = f.skipEmpty, terminate = f.terminate, frontIsK0 = f.frontIsK0;
    const float ert = f.ert;
    OpaqueLinks links;
    RowBuffers buf;
    buf.n = kImageBuffer ? W : I;
    const int rows = kImageBuffer ? 1 : 2;
    buf.value.assign(std::size_t(buf.n) * rows, 0.0f);
    buf.tag.assign(buf.value.size(), -1);
    if (kShade) buf.gradient.assign(buf.value.size() * 3, 0.0f);
    int64_t samples = 0;
    for (int v = v0; v < v1; ++v) {
        float* row = f.inter->at(0, v);
        std::memset(row, 0, std::size_t(W) * 16);  // the image is resized, not cleared
        links.reset(W);
        std::fill(buf.tag.begin(), buf.tag.end(), -1);
        for (int kk = 0; kk + 1 < K; ++kk) {
            const int kf = frontIsK0 ? kk : K - 1 - kk;
            const int kb = frontIsK0 ? kk + 1 : K - 2 - kk;
            const AxisPlacement &PJf = f.pj[kf], &PJb = f.pj[kb];
            if (v < PJf.first() || v > PJf.last(J) || v < PJb.first() || v > PJb.last(J)) continue;
            const PixelWindow w = f.placements->window(std::min(kf, kb));
            if (v < w.v0 || v > w.v1) continue;
            const AxisPlacement &PIf = f.pi[kf], &PIb = f.pi[kb];
            const int j0f = PJf.tap(v), j0b = PJb.tap(v);
            const float wif = PIf.w, wjf = PJf.w, wib = PIb.w, wjb = PJb.w;
            const int tf0 = PIf.tap(0), tb0 = PIb.tap(0);  // tap column = u + t0
            const int uEnd = std::min({PIf.last(I), PIb.last(I), w.u1});
            const int64_t rowF = S.index(0, j0f, kf), rowB = S.index(0, j0b, kb);
            // Coded taps where the stack has codes, else its floats.
            const bool coded = !S.codes.empty();
            const uint8_t* codeF = coded ? S.codes.data() + rowF : nullptr;
            const uint8_t* codeB = coded ? S.codes.data() + rowB : nullptr;
            const float* baseF = coded ? nullptr : S.values.data() + rowF;
            const float* baseB = coded ? nullptr : S.values.data() + rowB;
            const float* gradF = kShade ? &S.gradients[std::size_t(rowF) * 3] : nullptr;
            const float* gradB = kShade ? &S.gradients[std::size_t(rowB) * 3] : nullptr;
            const std::size_t blockF = S.blockIndex(kf, j0f, 0), blockB = S.blockIndex(kb, j0b, 0);
            // Where the front and back scalars of pixel u are buffered: row fRow + u + fOff
            // (the front slice's tap column for Slice, the pixel for Image), likewise back.
            const std::size_t n = std::size_t(buf.n);
            const std::size_t fRow = kImageBuffer ? 0 : n * std::size_t(kk & 1);
            const std::size_t bRow = kImageBuffer ? 0 : n * std::size_t((kk + 1) & 1);
            const int fOff = kImageBuffer ? 0 : tf0, bOff = kImageBuffer ? 0 : tb0;
            int runEnd = -1;  // the current pair of min-max blocks covers pixels < runEnd
            bool runVisible = true;
            int u = links.find(std::max({PIf.first(), PIb.first(), w.u0}));
            while (u <= uEnd) {
                const int i0f = u + tf0, i0b = u + tb0;
                if (skipEmpty) {
                    if (u >= runEnd) {
                        const int bf = i0f / SliceStack::kBlock, bb = i0b / SliceStack::kBlock;
                        runEnd = u + std::min((bf + 1) * SliceStack::kBlock - i0f,
                                              (bb + 1) * SliceStack::kBlock - i0b);
                        const std::size_t xf = blockF + std::size_t(bf),
                                          xb = blockB + std::size_t(bb);
                        runVisible = !f.zero->transparent(std::min(S.blockMin[xf], S.blockMin[xb]),
                                                          std::max(S.blockMax[xf], S.blockMax[xb]));
                    }
                    if (!runVisible) {
                        u = links.find(std::min(uEnd + 1, runEnd));
                        continue;
                    }
                }
                // Front scalar: buffered by the previous slab, or interpolated afresh.
                const std::size_t fi = fRow + std::size_t(u + fOff);
                float sf, gf[3] = {0, 0, 0};
                if (buf.tag[fi] == kk) {
                    sf = buf.value[fi];
                    if (kShade)
                        for (int a = 0; a < 3; ++a) gf[a] = buf.gradient[fi * 3 + a];
                } else {
                    sf = coded ? bilerpCoded(codeF + i0f, rs, wif, wjf, S)
                               : bilerp(baseF + i0f, rs, wif, wjf);
                    if (kShade) bilerpGradient(gradF + std::size_t(i0f) * 3, rs, wif, wjf, gf);
                }
                const float sb = coded ? bilerpCoded(codeB + i0b, rs, wib, wjb, S)
                                       : bilerp(baseB + i0b, rs, wib, wjb);
                float gb[3] = {0, 0, 0};
                if (kShade) bilerpGradient(gradB + std::size_t(i0b) * 3, rs, wib, wjb, gb);
                const std::size_t bi = bRow + std::size_t(u + bOff);
                buf.value[bi] = sb;
                buf.tag[bi] = kk + 1;
                if (kShade)
                    for (int a = 0; a < 3; ++a) buf.gradient[bi * 3 + a] = gb[a];
                float c[4];
                if (kLookup == TableLookup::Nearest)
                    table.nearest(sf, sb, c);
                else
                    table.bilinear(sf, sb, c);
                ++samples;
                if (c[3] > 0) {
                    if (kShade) {
                        float g[3];
                        for (int a = 0; a < 3; ++a) g[a] = 0.5f * (gf[a] + gb[a]);
                        f.shader->shade(g, c);
                    }
                    float* d = row + std::size_t(u) * 4;
                    const float tr = 1.0f - d[3];
                    for (int ch = 0; ch < 4; ++ch) d[ch] += tr * c[ch];
                    if (terminate && d[3] >= ert) links.markOpaque(u);
                }
                u = terminate ? links.find(u + 1) : u + 1;
            }
        }
    }
    return samples;
}

// The AVX2 path (shaded or not): bands of eight rows walked slab by slab, so that a slice's
// rows are read in memory order (every pixel still sees the slabs in the same order: the image
// is that of compositeRows). Needs no buffer slices: both scalars are interpolated afresh.
constexpr int kBand = 8;

int64_t compositeBandsAvx2(const Frame& f, int band0, int band1) {
    const SliceStack& S = *f.S;
    const int I = S.I, J = S.J, K = S.K, W = f.W;
    const int H = f.inter->height();
    const bool terminate = f.terminate;
    std::array<OpaqueLinks, kBand> bandLinks;
    // The frame-wide settings of every slab row; each row sets its taps and weights.
    SlabRun frameRun;
    frameRun.rowStride = S.rowStride;
    frameRun.codeZero = S.codeZero;
    frameRun.codeScale = S.codeScale;
    frameRun.table = f.table;
    frameRun.bilinear = f.bilinear;
    frameRun.terminate = terminate;
    frameRun.ert = f.ert;
    frameRun.shader = f.shader;
    const int64_t nextSlice = f.frontIsK0 ? S.sliceStride : -S.sliceStride;
    // The band's rows are composited planar (planar_rows.hpp), then copied into the image.
    const planar::Band planarBand(W, kBand);
    // Blocks of eight pixels not yet all opaque, a bit each, per band row (the row loop).
    OpenBlocks openBlocks(W, kBand);
    int64_t samples = 0;
    for (int band = band0; band < band1; ++band) {
        const int vBegin = band * kBand, vEnd = std::min(H, vBegin + kBand);
        planarBand.clear(vEnd - vBegin);
        for (int v = vBegin; v < vEnd; ++v) bandLinks[std::size_t(v - vBegin)].reset(W);
        openBlocks.reset();
        for (int kk = 0; kk + 1 < K; ++kk) {
            const int kf = f.frontIsK0 ? kk : K - 1 - kk;
            const int kb = f.frontIsK0 ? kk + 1 : K - 2 - kk;
            const bool hasNext = kk + 2 < K;
            const AxisPlacement &PJf = f.pj[kf], &PJb = f.pj[kb];
            const AxisPlacement &PIf = f.pi[kf], &PIb = f.pi[kb];
            const PixelWindow w = f.placements->window(std::min(kf, kb));
            const int va = std::max({vBegin, PJf.first(), PJb.first(), w.v0});
            const int vb = std::min({vEnd - 1, PJf.last(J), PJb.last(J), w.v1});
            const int tf0 = PIf.tap(0), tb0 = PIb.tap(0);  // tap column = u + t0
            const int uBegin = std::max({PIf.first(), PIb.first(), w.u0});
            const int uEnd = std::min({PIf.last(I), PIb.last(I), w.u1});
            for (int v = va; v <= vb; ++v) {
                OpaqueLinks& links = bandLinks[std::size_t(v - vBegin)];
                float* row = planarBand.row(v - vBegin);
                const int j0f = PJf.tap(v), j0b = PJb.tap(v);
                SlabRun run = frameRun;
                const int64_t rowF = S.index(0, j0f, kf), rowB = S.index(0, j0b, kb);
                if (S.codes.empty()) {
                    run.front = S.values.data() + rowF;
                    run.back = S.values.data() + rowB;
                } else {
                    run.codesFront = S.codes.data() + rowF;
                    run.codesBack = S.codes.data() + rowB;
                }
                if (f.shader) {
                    run.gradFront = &S.gradients[std::size_t(S.index(0, j0f, kf)) * 3];
                    run.gradBack = &S.gradients[std::size_t(S.index(0, j0b, kb)) * 3];
                }
                run.offF = tf0;
                run.offB = tb0;
                run.wiF = PIf.w;
                run.wjF = PJf.w;
                run.wiB = PIb.w;
                run.wjB = PJb.w;
                if (f.skipEmpty && !f.runs) {
                    const std::size_t blockF = S.blockIndex(kf, j0f, 0);
                    const std::size_t blockB = S.blockIndex(kb, j0b, 0);
                    run.blockMinF = &S.blockMin[blockF];
                    run.blockMaxF = &S.blockMax[blockF];
                    run.blockMinB = &S.blockMin[blockB];
                    run.blockMaxB = &S.blockMax[blockB];
                    run.zero = f.zero;
                }
                auto composite = [&](int a, int b) {
                    a = std::max(a, uBegin);
                    b = std::min(b, uEnd);
                    if (a > b) return;
                    const int u = terminate ? links.find(a) : a;
                    if (u > b) return;
                    // The next slab's back slice for these pixels (its front slice is this
                    // slab's back one, already read).
                    if (hasNext)
                        prefetchTapRows(run.codesBack, run.back, nextSlice + u + tb0, b - u + 2,
                                        S.rowStride, v == va);
                    samples += compositeSlabRunAvx2(run, links, u, b, row);
                };
                if (f.skipEmpty && f.runs) {
                    // The union of the two row pairs' visible blocks, by their bits; the groups
                    // of eight inside need no test of their own.
                    const std::size_t pf = std::size_t(kf) * std::size_t(J) + std::size_t(j0f);
                    const std::size_t pb = std::size_t(kb) * std::size_t(J) + std::size_t(j0b);
                    if (!f.runs->count(pf) && !f.runs->count(pb)) continue;
                    SlabRowPixels px;
                    px.first = uBegin;
                    px.end = uEnd;
                    px.frontBits = f.runs->blockBits(pf);
                    px.backBits = f.runs->blockBits(pb);
                    px.tapWords = f.runs->words;
                    px.openBlocks = openBlocks.row(v - vBegin);
                    px.prefetch = hasNext;
                    px.prefetchTop = v == va;
                    px.nextSlice = nextSlice;
                    samples += compositeSlabRowAvx2(run, px, links, row);
                } else {
                    composite(uBegin, uEnd);
                }
            }
        }
        planarBand.copyInto(*f.inter, f.interSpans, vBegin, vEnd - vBegin);
    }
    return samples;
}

using RowFn = int64_t (*)(const Frame&, int, int);

template <bool kShade, TableLookup kLookup>
RowFn pickBuffer(bool image) {
    return image ? &compositeRows<kShade, kLookup, true> : &compositeRows<kShade, kLookup, false>;
}

template <bool kShade>
RowFn pickLookup(TableLookup lookup, bool image) {
    return lookup == TableLookup::Nearest ? pickBuffer<kShade, TableLookup::Nearest>(image)
                                          : pickBuffer<kShade, TableLookup::Bilinear>(image);
}

}  // namespace

struct PreintegratedRenderer::Impl {
    Dims dims;
    Vec3d spacing;
    // The volume as normalized floats or, 8-bit, as its codes (StackSource).
    StackSource source;
    std::array<std::unique_ptr<SliceStack>, 3> stacks;  // by principal axis
    Image inter;
    ShearWarp sw;
    std::optional<BrickGrid> brick;            // set: renders a brick's layer (fsw/brick.hpp)
    std::unique_ptr<PreintegratedOpenCL> gpu;  // the OpenCL backend, created on first use

    // The unit-length table of the last transfer function and its corrected copy.
    struct Tables {
        bool valid = false;
        std::vector<TFPoint> points;
        int size = 0;
        PreintegrationMethod method = PreintegrationMethod::Exact;
        PreintegrationTable base;
        std::vector<double> logT;  // log(1 - a) of base, for the corrections
        ZeroRanges zero;           // of base; conservative for the corrected copy
        double length = -1;
        PreintegrationTable corrected;
        uint64_t generation = 0;  // counts rebuilds of base (and zero)
    } tables;
    // Visible block runs of each stack for slabs (slabRuns), for tables.generation runsOf.
    std::array<VisibleBlockRuns, 3> runs;
    std::array<bool, 3> runsValid{};
    std::array<uint64_t, 3> runsOf{};
    const PreintegrationTable* last = nullptr;

    // Runs of the blocks of stack `axis` that are not skippable, where skippable means: the
    // block's scalars together with a reference scalar g lie in a transparent range of the
    // table. Two skippable blocks then lie in one transparent range (checked: the hull of all
    // of them with g is transparent), so a slab between two skippable blocks is transparent
    // and a pixel need only be walked where its front or back block is in a run. Null when no
    // g in {0, 1} is transparent or the check fails: the loop then tests each group itself.
    const VisibleBlockRuns* slabRuns(int axis, const SliceStack& S, int threads) {
        const auto a = std::size_t(axis);
        const ZeroRanges& z = tables.zero;
        if (runsOf[a] != tables.generation) {
            runsOf[a] = tables.generation;
            runsValid[a] = false;
            float g = 0;
            if (z.transparent(0, 0))
                g = 0;
            else if (z.transparent(1, 1))
                g = 1;
            else
                return nullptr;
            auto skippable = [&](float lo, float hi) {
                return z.transparent(std::min(lo, g), std::max(hi, g));
            };
            float hullLo = g, hullHi = g;
            for (std::size_t b = 0; b < S.blockMin.size(); ++b)
                if (skippable(S.blockMin[b], S.blockMax[b])) {
                    hullLo = std::min(hullLo, S.blockMin[b]);
                    hullHi = std::max(hullHi, S.blockMax[b]);
                }
            if (!z.transparent(hullLo, hullHi)) return nullptr;
            runs[a] = VisibleBlockRuns::build(S, skippable, threads);
            runsValid[a] = true;
        }
        return runsValid[a] ? &runs[a] : nullptr;
    }

    PreintegratedOpenCL& openCL(int requestedDevice) {
        const int device = resolveOpenCLDevice(requestedDevice);
        if (!gpu || gpu->device() != device) gpu = std::make_unique<PreintegratedOpenCL>(device);
        return *gpu;
    }

    // The stack of the frame's principal axis (stackForFrame); new blocks make the axis's
    // slab runs stale.
    SliceStack& stack(const ShearWarp& f, const RenderOptions& opt, bool cpuFrame, int threads) {
        StackRequest q = StackRequest::of(f.principalAxis, f.perm, opt, cpuFrame,
                                          "pre-integrated render", threads);
        // A brick takes coded or float taps as the whole volume would (the same image).
        if (brick) q.wholeDims = brick->global;
        bool blocksChanged = false;
        SliceStack& s = stackForFrame(stacks, runs, source, q, blocksChanged);
        if (blocksChanged) runsOf[std::size_t(f.principalAxis)] = ~uint64_t(0);
        return s;
    }

    // The table for this frame: built for unit length when the TF (or size, method)
    // changed; corrected to `length` when `correct` (cached while the length is the same).
    const PreintegrationTable& table(const TransferFunction& tf, const PreintegratedOptions& o,
                                     double length, int threads) {
        Tables& t = tables;
        if (!t.valid || t.size != o.tableSize || t.method != o.integration ||
            t.points != tf.points()) {
            t.valid = false;
            t.base = buildPreintegrationTable(tf, 1.0, o.tableSize, o.integration, threads);
            t.logT = logTransmittance(t.base);
            t.zero = ZeroRanges(t.base);
            t.points = tf.points();
            t.size = o.tableSize;
            t.method = o.integration;
            t.length = -1;
            t.corrected = PreintegrationTable{};
            t.valid = true;
            ++t.generation;
        }
        if (!o.opacityCorrection) {
            last = &t.base;
            return t.base;
        }
        if (t.length != length) {
            correctForLength(t.base, t.logT, length, threads, t.corrected);
            t.length = length;
        }
        last = &t.corrected;
        return t.corrected;
    }
};

PreintegratedRenderer::PreintegratedRenderer(const VolumeView& volume, int threads,
                                             const BrickGrid* brick)
    : impl_(std::make_unique<Impl>()) {
    impl_->dims = volume.dims();
    impl_->spacing = volume.spacing();
    impl_->source = StackSource::of(volume, threads);
    if (brick) impl_->brick = *brick;
}

PreintegratedRenderer::~PreintegratedRenderer() = default;

uint64_t PreintegratedRenderer::memoryBytes() const {
    const Impl& m = *impl_;
    uint64_t b = m.source.bytes() + m.inter.pixels().size() * sizeof(float) +
                 (m.tables.base.rgba.size() + m.tables.corrected.rgba.size()) * sizeof(float) +
                 m.tables.logT.size() * sizeof(double);
    return b + stacksBytes(m.stacks, m.runs);
}

const Image& PreintegratedRenderer::intermediate() const {
    return impl_->inter;
}
const ShearWarp& PreintegratedRenderer::lastFactorization() const {
    return impl_->sw;
}
const PreintegrationTable& PreintegratedRenderer::lastTable() const {
    static const PreintegrationTable empty;
    return impl_->last ? *impl_->last : empty;
}

void PreintegratedRenderer::render(const TransferFunction& tf, const View& view,
                                   const RenderOptions& opt, Image& out, RenderStats* stats) {
    Timer total;
    const int threads = resolveThreads(opt.threads);
    const BrickGrid* brick = impl_->brick ? &*impl_->brick : nullptr;
    const Dims frameDims =
        brick ? Dims{brick->global[0], brick->global[1], brick->global[2]} : impl_->dims;
    const Mat4 M = viewMatrix(view, frameDims, impl_->spacing);
    const ShearWarp sw = factorize(M, frameDims, impl_->spacing);
    impl_->sw = sw;
    PreintegratedOpenCL* gpu =
        opt.backend == Backend::OpenCL ? &impl_->openCL(opt.device) : nullptr;
    Timer pre;
    const SliceStack& S = impl_->stack(sw, opt, !gpu, threads);
    // Slab length in units of the TF's reference length (one voxel of the finest spacing).
    const double dref = std::min({impl_->spacing[0], impl_->spacing[1], impl_->spacing[2]});
    const double length = sw.sampleDistancePhysical() / dref;
    const PreintegrationTable& table = impl_->table(tf, opt.preintegrated, length, threads);
    const double preMs = pre.ms();

    const bool shade = opt.shading.enabled;
    const int W = sw.interWidth, H = sw.interHeight;
    const int I = S.I, J = S.J, K = S.K;
    const SlicePlacements placements =
        brick ? SlicePlacements(sw, K, *brick) : SlicePlacements(sw, K);
    const std::vector<AxisPlacement>&pi = placements.i, &pj = placements.j;
    Image& inter = impl_->inter;
    if (gpu) {
        const std::vector<SlicePlacement> sp = placements.forDevice(I, J);
        out = gpu->render(S, sp, sw, table, view, opt, inter, stats);
        completeDeviceFrame(stats, preMs, total.ms());
        return;
    }

    const HeadlightShader shader(opt.shading, normalMatrix(sw.mPrime));
    Frame f;
    f.S = &S;
    f.pi = pi.data();
    f.pj = pj.data();
    f.placements = &placements;
    f.W = W;
    f.frontIsK0 = sw.frontIsK0;
    f.table = TableView(table);
    f.zero = &impl_->tables.zero;
    f.skipEmpty = opt.skipEmpty;
    f.terminate = opt.ertThreshold < 1.0;
    f.ert = float(opt.ertThreshold);
    f.shader = shade ? &shader : nullptr;
    f.vector = avx2Enabled();
    f.bilinear = opt.preintegrated.lookup == TableLookup::Bilinear;
    Timer runsTimer;
    if (f.vector && opt.skipEmpty) f.runs = impl_->slabRuns(sw.principalAxis, S, threads);
    const double runsMs = runsTimer.ms();
    inter.resize(W, H);  // its memory is kept between frames; the row loops clear their rows
    f.inter = &inter;
    const bool image = opt.preintegrated.buffer == PreintegratedOptions::Buffer::Image;
    const RowFn rows = shade ? pickLookup<true>(opt.preintegrated.lookup, image)
                             : pickLookup<false>(opt.preintegrated.lookup, image);
    std::atomic<int64_t> samples{0};

    Timer comp;
    if (f.vector) {
        // The bands record where their rows are nonzero (the warp then need not scan them).
        f.interSpans = ImageSpanAccess::spans(inter).data();
        parallelFor((H + kBand - 1) / kBand, threads, 1, [&](int64_t b0, int64_t b1) {
            samples += compositeBandsAvx2(f, int(b0), int(b1));
        });
        ImageSpanAccess::declareKnown(inter);
    } else
        parallelFor(H, threads, 2,
                    [&](int64_t v0, int64_t v1) { samples += rows(f, int(v0), int(v1)); });
    const double compMs = comp.ms();

    Timer warp;
    if (brick)
        std::swap(out, inter);  // the layer is the intermediate image, warped by the caller
    else
        warpImageInto(out, inter, sw, view.width, view.height, opt.warp, threads);
    reportSliceFrame(stats, sw, K, preMs + runsMs, compMs, warp.ms(), total.ms(), samples.load());
}

Image PreintegratedRenderer::render(const TransferFunction& tf, const View& view,
                                    const RenderOptions& opt, RenderStats* stats) {
    Image out;
    render(tf, view, opt, out, stats);
    return out;
}

}  // namespace fsw
