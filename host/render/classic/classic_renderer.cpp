// Classic shear-warp: bilinear slices composited front to back onto the intermediate
// image, then warped. Rows of the intermediate image are independent (each thread owns
// whole bands of rows and walks all slices for them), so the image does not depend on the
// thread count. Transparent voxels are skipped in runs of min-max blocks (cached per stack
// and transfer-function transparency), opaque pixels by skip links.
#include "render/classic/classic_renderer.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <numeric>
#include <optional>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "classify/classification_lut.hpp"
#include "classify/shading.hpp"
#include "render/classic/classic_avx2.hpp"
#include "render/classic/classic_opencl.hpp"
#include "render/common/frame_stats.hpp"
#include "render/common/planar_rows.hpp"
#include "render/common/slice_placement.hpp"
#include "render/common/slice_stack.hpp"
#include "render/warp/warp.hpp"
#include "util/image_spans.hpp"
#include "util/parallel.hpp"
#include "util/prefetch.hpp"
#include "util/simd.hpp"
#include "util/timer.hpp"
#include "volume/view_samples.hpp"

namespace fsw {

namespace {

// True when every bilinear sample of scalars in [lo, hi] is certainly transparent: the table's
// own interval test, or the interval lies outside the open interval of scalars that may be
// visible (the inner loop's pre-test). A constant block samples to exactly its value (with
// coded taps the blocks hold the codes' samples: SliceStack::addCodes); otherwise a relative
// margin covers the rounding of the interpolation. Exact for a ramp from 0, whose visible
// interval starts at 0 and which the table's one-entry margin never calls transparent.
inline bool transparentBlock(const ClassificationLut& lut, float lo, float hi) {
    if (lo == hi) return !lut.mayBeVisible(lo);
    const float margin = 1e-6f * std::max(std::abs(lo), std::abs(hi));
    return hi + margin <= lut.visibleLo() || lo - margin >= lut.visibleHi() ||
           lut.transparent(lo, hi);
}

// ClassificationLut::lookup(s) composited front to back into the premultiplied pixel d, the
// same arithmetic channel by channel (four lanes at once where SSE2 is there); a sample of
// zero opacity leaves d as it is, as the shaded path's test does. Returns d's new opacity
// (from the register: reading d[3] back right after the vector store would stall), or -1
// where nothing was composited: only a composited pixel is tested for termination (also at
// an ERT threshold of 0), as in the shaded and AVX2 loops.
inline float compositeUnshaded(const float* table, float s, float* d) {
    constexpr int n = ClassificationLut::kEntries;
    const float x = std::clamp(s, 0.0f, 1.0f) * float(n - 1);
    const int i = std::min(int(x), n - 2);
    const float w = x - float(i);
    const float* a = table + std::size_t(i) * 4;
#if defined(__SSE2__)
    const __m128 lo = _mm_loadu_ps(a), hi = _mm_loadu_ps(a + 4);
    const __m128 c = _mm_add_ps(lo, _mm_mul_ps(_mm_set1_ps(w), _mm_sub_ps(hi, lo)));
    const __m128 dv = _mm_loadu_ps(d);
    const float alpha = _mm_cvtss_f32(_mm_shuffle_ps(dv, dv, _MM_SHUFFLE(3, 3, 3, 3)));
    if (!(_mm_cvtss_f32(_mm_shuffle_ps(c, c, _MM_SHUFFLE(3, 3, 3, 3))) > 0)) return -1.0f;
    const __m128 r = _mm_add_ps(dv, _mm_mul_ps(_mm_set1_ps(1.0f - alpha), c));
    _mm_storeu_ps(d, r);
    return _mm_cvtss_f32(_mm_shuffle_ps(r, r, _MM_SHUFFLE(3, 3, 3, 3)));
#else
    float c[4];
    for (int ch = 0; ch < 4; ++ch) c[ch] = a[ch] + w * (a[ch + 4] - a[ch]);
    if (!(c[3] > 0)) return -1.0f;
    const float tr = 1.0f - d[3];
    for (int ch = 0; ch < 4; ++ch) d[ch] += tr * c[ch];
    return d[3];
#endif
}

// What transparentBlock depends on: the visible interval and which entries are transparent.
std::vector<uint8_t> transparencyKey(const ClassificationLut& lut) {
    std::vector<uint8_t> key(2 * sizeof(float));
    const float lo = lut.visibleLo(), hi = lut.visibleHi();
    std::memcpy(key.data(), &lo, sizeof lo);
    std::memcpy(key.data() + sizeof lo, &hi, sizeof hi);
    const std::vector<float>& t = lut.table();
    for (std::size_t i = 3; i < t.size(); i += 4) key.push_back(t[i] > 0);
    return key;
}

}  // namespace

struct ClassicRenderer::Impl {
    Dims dims;
    Vec3d spacing;
    // The volume as normalized floats or, 8-bit, as its codes (StackSource).
    StackSource source;
    std::array<std::unique_ptr<SliceStack>, 3> stacks;  // by principal axis
    // Visible block runs of each stack, for the transfer function's transparency `runsKey`.
    std::array<VisibleBlockRuns, 3> runs;
    std::array<std::vector<uint8_t>, 3> runsKey;
    // The transfer function of the last frame, sampled for its tables.
    std::vector<TFPoint> tfPoints;
    ClassificationLut::Samples tfSamples;
    Image inter;
    ShearWarp sw;
    std::optional<BrickGrid> brick;      // set: renders a brick's layer (fsw/brick.hpp)
    std::unique_ptr<ClassicOpenCL> gpu;  // the OpenCL backend, created on first use

    ClassicOpenCL& openCL(int requestedDevice) {
        const int device = resolveOpenCLDevice(requestedDevice);
        if (!gpu || gpu->device() != device) gpu = std::make_unique<ClassicOpenCL>(device);
        return *gpu;
    }

    // The stack of the frame's principal axis (stackForFrame); new blocks make the axis's
    // block runs stale.
    SliceStack& stack(const ShearWarp& f, const RenderOptions& opt, bool cpuFrame, int threads) {
        StackRequest q =
            StackRequest::of(f.principalAxis, f.perm, opt, cpuFrame, "classic render", threads);
        // A brick takes coded or float taps as the whole volume would (the same image).
        if (brick) q.wholeDims = brick->global;
        bool blocksChanged = false;
        SliceStack& s = stackForFrame(stacks, runs, source, q, blocksChanged);
        if (blocksChanged) runsKey[std::size_t(f.principalAxis)].clear();
        return s;
    }

    // The transfer function's table, opacity-corrected for the frame's sample distance (its
    // samples cached while the transfer function stays the same). Opacity is per unit length
    // of the finest spacing.
    ClassificationLut classification(const TransferFunction& tf, const ShearWarp& sw, int threads) {
        const double dref = std::min({spacing[0], spacing[1], spacing[2]});
        if (tfSamples.empty() || tfPoints != tf.points()) {
            tfSamples = ClassificationLut::sample(tf);
            tfPoints = tf.points();
        }
        return ClassificationLut(tfSamples, sw.sampleDistancePhysical() / dref, threads);
    }

    const VisibleBlockRuns& visibleRuns(int axis, const SliceStack& s, const ClassificationLut& lut,
                                        int threads) {
        std::vector<uint8_t> key = transparencyKey(lut);
        if (key != runsKey[std::size_t(axis)]) {
            runs[std::size_t(axis)] = VisibleBlockRuns::build(
                s, [&](float lo, float hi) { return transparentBlock(lut, lo, hi); }, threads);
            runsKey[std::size_t(axis)] = std::move(key);
        }
        return runs[std::size_t(axis)];
    }
};

ClassicRenderer::ClassicRenderer(const VolumeView& volume, int threads, const BrickGrid* brick)
    : impl_(std::make_unique<Impl>()) {
    impl_->dims = volume.dims();
    impl_->spacing = volume.spacing();
    impl_->source = StackSource::of(volume, threads);
    if (brick) impl_->brick = *brick;
}

ClassicRenderer::~ClassicRenderer() = default;

uint64_t ClassicRenderer::memoryBytes() const {
    const Impl& m = *impl_;
    uint64_t b = m.source.bytes() + m.inter.pixels().size() * sizeof(float);
    return b + stacksBytes(m.stacks, m.runs);
}

const Image& ClassicRenderer::intermediate() const {
    return impl_->inter;
}
const ShearWarp& ClassicRenderer::lastFactorization() const {
    return impl_->sw;
}

namespace {

// What every band of a CPU frame reads: the stack, the tables, the placements, the visible
// block runs and the frame-wide settings (read-only while the bands run).
struct ClassicFrame {
    ClassicFrame(const ShearWarp& sw_, const SliceStack& S_, const ClassificationLut& lut_,
                 const HeadlightShader& shader_, const SlicePlacements& placements_,
                 const VisibleBlockRuns* runs_)
        : sw(sw_), S(S_), lut(lut_), shader(shader_), placements(placements_), runs(runs_) {}
    const ShearWarp& sw;
    const SliceStack& S;
    const ClassificationLut& lut;
    const HeadlightShader& shader;
    const SlicePlacements& placements;
    const VisibleBlockRuns* runs;  // null: no skipping, every row pair one run of all blocks
    uint16_t allBlocks[2] = {0, 0};
    std::vector<uint64_t> allTapBits;  // the same as bits, for the AVX2 loop
    int tapWords = 0;
    bool vector = false;  // the AVX2 loop (the same image as the portable one)
    bool shade = false, terminate = false;
    float ert = 1;
    int W = 0, H = 0;
};

// Slice k's row that pixel row v taps (row pair j0, j0 + 1) and its pixel range.
struct SliceRow {
    int k = 0, j0 = 0;
    float wi = 0, wj = 0;
    int first = 0, uEnd = 0;  // pixels first..uEnd are covered
    int i0OfU0 = 0;           // tap index i0 = u + i0OfU0
    std::size_t rowStart = 0, rowPair = 0;
    const float* base = nullptr;
    const uint8_t* codes = nullptr;  // coded taps where the stack has them
    const uint16_t* run = nullptr;   // runs of visible blocks [run[2r], run[2r + 1])
    int nRuns = 0;
};

SliceRow sliceRow(const ClassicFrame& f, int k, int v) {
    const SliceStack& S = f.S;
    const AxisPlacement& PJ = f.placements.j[std::size_t(k)];
    const AxisPlacement& PI = f.placements.i[std::size_t(k)];
    SliceRow r;
    r.k = k;
    r.j0 = PJ.tap(v);
    r.wj = PJ.w;
    r.wi = PI.w;
    const PixelWindow w = f.placements.window(k);
    r.first = std::max(PI.first(S.I), w.u0);
    r.uEnd = std::min(PI.last(S.I), w.u1);
    r.i0OfU0 = PI.tap(0);
    r.rowStart = std::size_t(S.index(0, r.j0, k));
    r.codes = S.codes.empty() ? nullptr : S.codes.data() + r.rowStart;
    r.base = S.values.empty() ? nullptr : S.values.data() + r.rowStart;
    r.rowPair = std::size_t(k) * std::size_t(S.J) + std::size_t(r.j0);
    r.run = f.runs ? f.runs->runs(r.rowPair) : f.allBlocks;
    r.nRuns = f.runs ? f.runs->count(r.rowPair) : 1;
    return r;
}

// The portable twin of compositeClassicRowAvx2 (classic_avx2.cpp): the row's visible runs
// composited into the image row `row` pixel by pixel, skipping opaque pixels by `links`.
// `prefetch`: the next slice's taps are fetched ahead (`top`: the band's first row).
// Returns the samples classified.
int64_t compositeClassicRowPortable(const ClassicFrame& f, const SliceRow& r, bool prefetch,
                                    bool top, OpaqueLinks& links, float* row) {
    const SliceStack& S = f.S;
    const ClassificationLut& lut = f.lut;
    const bool shade = f.shade, terminate = f.terminate;
    const float ert = f.ert;
    const float* const lutTable = lut.table().data();
    const int64_t nextSlice = f.sw.frontIsK0 ? S.sliceStride : -S.sliceStride;
    const float wi = r.wi, wj = r.wj;
    const int uEnd = r.uEnd, i0OfU0 = r.i0OfU0;
    const float* const base = r.base;
    const uint8_t* const codes = r.codes;
    int64_t samples = 0;
    int u = links.find(r.first);
    for (int q = 0; q < r.nRuns && u <= uEnd; ++q) {
        // Pixels ua..runEnd tap the visible blocks [run[0], run[1]).
        const int ua = int(r.run[2 * q]) * SliceStack::kBlock - i0OfU0;
        const int runEnd = std::min(uEnd, int(r.run[2 * q + 1]) * SliceStack::kBlock - 1 - i0OfU0);
        if (runEnd < u) continue;
        if (u < ua) u = terminate ? links.find(ua) : ua;
        // The next slice's taps for these pixels (those left open are a subset): its row
        // pairs are walked after this band's other rows.
        if (prefetch && u <= runEnd) {
            prefetchTapRows(codes, base, nextSlice + u + i0OfU0, runEnd - u + 2, S.rowStride, top);
        }
        while (u <= runEnd) {
            float s;
            if (codes) {
                const uint8_t* p = codes + (u + i0OfU0);
                const uint8_t* p2 = p + S.rowStride;
                const float upper = float(p[0]) + wi * (float(p[1]) - float(p[0]));
                const float lower = float(p2[0]) + wi * (float(p2[1]) - float(p2[0]));
                s = S.codeValue(upper + wj * (lower - upper));
            } else {
                const float* p = base + (u + i0OfU0);
                const float upper = p[0] + wi * (p[1] - p[0]);
                const float* p2 = p + S.rowStride;
                const float lower = p2[0] + wi * (p2[1] - p2[0]);
                s = upper + wj * (lower - upper);
            }
            ++samples;
            if (!lut.mayBeVisible(s)) {
                // certainly transparent: nothing to composite
            } else if (!shade) {
                const float alpha = compositeUnshaded(lutTable, s, row + std::size_t(u) * 4);
                if (terminate && alpha >= ert) links.markOpaque(u);
            } else {
                float c[4];
                lut.lookup(s, c);
                if (c[3] > 0) {
                    const std::size_t g00 = std::size_t(S.index(u + i0OfU0, r.j0, r.k)) * 3;
                    const std::size_t g01 = g00 + std::size_t(S.rowStride) * 3;
                    const float* G = S.gradients.data();
                    float g[3];
                    for (int a = 0; a < 3; ++a) {
                        const float t = G[g00 + a] + wi * (G[g00 + 3 + a] - G[g00 + a]);
                        const float b2 = G[g01 + a] + wi * (G[g01 + 3 + a] - G[g01 + a]);
                        g[a] = t + wj * (b2 - t);
                    }
                    f.shader.shade(g, c);
                    float* d = row + std::size_t(u) * 4;
                    const float tr = 1.0f - d[3];
                    for (int ch = 0; ch < 4; ++ch) d[ch] += tr * c[ch];
                    if (terminate && d[3] >= ert) links.markOpaque(u);
                }
            }
            u = terminate ? links.find(u + 1) : u + 1;
        }
    }
    return samples;
}

// A thread's bands of rows, each walked slice by slice (front to back) so that a slice's rows
// are read in memory order; every pixel still sees the slices in the same order, so the image
// does not depend on the band size or the thread count.
class ClassicBands {
  public:
    static constexpr int kBand = 8;

    explicit ClassicBands(const ClassicFrame& f)
        : f_(f), openBlocks_(f.W, f.vector ? kBand : 0), planar_(f.W, f.vector ? kBand : 0) {
        // The AVX2 loop's frame-wide settings; each slice row sets its taps and weights.
        run_.rowStride = f.S.rowStride;
        run_.table = f.lut.table().data();
        run_.lo = f.lut.visibleLo();
        run_.hi = f.lut.visibleHi();
        run_.terminate = f.terminate;
        run_.ert = f.ert;
        run_.shader = f.shade ? &f.shader : nullptr;
        run_.codeZero = f.S.codeZero;
        run_.codeScale = f.S.codeScale;
    }

    // Composites band `band` into `inter` (the AVX2 loop through planar rows, recording the
    // rows' nonzero spans in interSpans); returns the samples classified.
    int64_t composite(int64_t band, Image& inter, std::array<int, 2>* interSpans) {
        const ClassicFrame& f = f_;
        const int vBegin = int(band) * kBand, vEnd = std::min(f.H, vBegin + kBand);
        const int rows = vEnd - vBegin;
        if (f.vector)
            planar_.clear(rows);
        else
            std::memset(inter.at(0, vBegin), 0, std::size_t(rows) * std::size_t(f.W) * 16);
        for (int v = vBegin; v < vEnd; ++v) links_[std::size_t(v - vBegin)].reset(f.W);
        openBlocks_.reset();
        int64_t samples = 0;
        const int K = f.S.K;
        for (int kk = 0; kk < K; ++kk) {
            const int k = f.sw.frontIsK0 ? kk : K - 1 - kk;
            const bool hasNext = kk + 1 < K;
            const AxisPlacement& PJ = f.placements.j[std::size_t(k)];
            const PixelWindow w = f.placements.window(k);
            int va = std::max({vBegin, PJ.first(f.S.J), w.v0});
            int vb = std::min({vEnd - 1, PJ.last(f.S.J), w.v1});
            if (f.runs) {  // rows v tap row pair j0 = v + tap(0)
                const std::array<int, 2>& has = f.runs->rowsWithRuns[std::size_t(k)];
                va = std::max(va, has[0] - PJ.tap(0));
                vb = std::min(vb, has[1] - PJ.tap(0));
            }
            for (int v = va; v <= vb; ++v) {
                const SliceRow r = sliceRow(f, k, v);
                if (r.nRuns == 0) continue;
                OpaqueLinks& links = links_[std::size_t(v - vBegin)];
                if (f.vector)
                    samples += compositeVector(r, v - vBegin, hasNext, v == va, links);
                else
                    samples +=
                        compositeClassicRowPortable(f, r, hasNext, v == va, links, inter.at(0, v));
            }
        }
        if (f.vector) planar_.copyInto(inter, interSpans, vBegin, rows);
        return samples;
    }

  private:
    int64_t compositeVector(const SliceRow& r, int bandRow, bool prefetch, bool top,
                            OpaqueLinks& links) {
        const ClassicFrame& f = f_;
        run_.row = r.base;
        run_.codes = r.codes;
        run_.off = r.i0OfU0;
        run_.wi = r.wi;
        run_.wj = r.wj;
        if (f.shade) run_.gradients = &f.S.gradients[r.rowStart * 3];
        // The row's visible blocks by their bits, every run at once.
        ClassicRowPixels px;
        px.first = r.first;
        px.end = r.uEnd;
        px.tapBits = f.runs ? f.runs->blockBits(r.rowPair) : f.allTapBits.data();
        px.tapWords = f.tapWords;
        px.openBlocks = openBlocks_.row(bandRow);
        px.prefetch = prefetch;
        px.prefetchTop = top;
        px.nextSlice = f.sw.frontIsK0 ? f.S.sliceStride : -f.S.sliceStride;
        return compositeClassicRowAvx2(run_, px, links, planar_.row(bandRow));
    }

    const ClassicFrame& f_;
    ClassicRun run_;
    std::array<OpaqueLinks, kBand> links_;
    // The AVX2 loop's blocks of eight pixels not yet all opaque, a bit each, per band row.
    OpenBlocks openBlocks_;
    // The AVX2 loop composites into planar rows (planar_rows.hpp), copied into the
    // intermediate image when the band is done; the portable loop into the image itself.
    const planar::Band planar_;
};

}  // namespace

void ClassicRenderer::render(const TransferFunction& tf, const View& view, const RenderOptions& opt,
                             Image& out, RenderStats* stats) {
    Timer total;
    const int threads = resolveThreads(opt.threads);
    const BrickGrid* brick = impl_->brick ? &*impl_->brick : nullptr;
    const Dims frameDims =
        brick ? Dims{brick->global[0], brick->global[1], brick->global[2]} : impl_->dims;
    const Mat4 M = viewMatrix(view, frameDims, impl_->spacing);
    const ShearWarp sw = factorize(M, frameDims, impl_->spacing);
    impl_->sw = sw;
    ClassicOpenCL* gpu = opt.backend == Backend::OpenCL ? &impl_->openCL(opt.device) : nullptr;
    Timer pre;
    const SliceStack& S = impl_->stack(sw, opt, !gpu, threads);
    const double preMs = pre.ms();
    const ClassificationLut lut = impl_->classification(tf, sw, threads);
    const SlicePlacements placements =
        brick ? SlicePlacements(sw, S.K, *brick) : SlicePlacements(sw, S.K);
    Image& inter = impl_->inter;
    if (gpu) {
        out = gpu->render(S, placements.forDevice(S.I, S.J), sw, lut, view, opt, inter, stats);
        completeDeviceFrame(stats, preMs, total.ms());
        return;
    }

    const HeadlightShader shader(opt.shading, normalMatrix(sw.mPrime));
    Timer runsTimer;
    const VisibleBlockRuns* runs =
        opt.skipEmpty ? &impl_->visibleRuns(sw.principalAxis, S, lut, threads) : nullptr;
    const double runsMs = runsTimer.ms();
    ClassicFrame f(sw, S, lut, shader, placements, runs);
    f.allBlocks[1] = uint16_t(S.blocksPerRow);
    f.tapWords = runs ? runs->words : (S.blocksPerRow + 63) / 64;
    f.allTapBits.assign(runs ? 0 : std::size_t(f.tapWords), 0);
    for (int b = 0; b < (runs ? 0 : S.blocksPerRow); ++b)
        f.allTapBits[std::size_t(b / 64)] |= uint64_t(1) << (b % 64);
    f.vector = avx2Enabled();  // CPU frames take the AVX2 loop where there is one
    f.shade = opt.shading.enabled;
    f.terminate = opt.ertThreshold < 1.0;
    f.ert = float(opt.ertThreshold);
    f.W = sw.interWidth;
    f.H = sw.interHeight;

    Timer comp;
    // The intermediate image's memory is kept between frames (its size changes with the view);
    // each band clears its own rows. The AVX2 bands record where their rows are nonzero (the
    // warp then need not scan them).
    inter.resize(f.W, f.H);
    std::array<int, 2>* const interSpans =
        f.vector ? ImageSpanAccess::spans(inter).data() : nullptr;
    std::atomic<int64_t> samples{0};
    const int bands = (f.H + ClassicBands::kBand - 1) / ClassicBands::kBand;
    parallelFor(bands, threads, 1, [&](int64_t b0, int64_t b1) {
        ClassicBands worker(f);
        int64_t local = 0;
        for (int64_t band = b0; band < b1; ++band)
            local += worker.composite(band, inter, interSpans);
        samples += local;
    });
    if (f.vector) ImageSpanAccess::declareKnown(inter);
    const double compMs = comp.ms();

    Timer warp;
    if (brick)
        std::swap(out, inter);  // the layer is the intermediate image, warped by the caller
    else
        warpImageInto(out, inter, sw, view.width, view.height, opt.warp, threads);
    reportSliceFrame(stats, sw, S.K, preMs + runsMs, compMs, warp.ms(), total.ms(), samples.load());
}

Image ClassicRenderer::render(const TransferFunction& tf, const View& view,
                              const RenderOptions& opt, RenderStats* stats) {
    Image out;
    render(tf, view, opt, out, stats);
    return out;
}

}  // namespace fsw
