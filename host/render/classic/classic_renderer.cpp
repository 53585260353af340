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
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "classify/classification_lut.hpp"
#include "classify/shading.hpp"
#include "render/classic/classic_avx2.hpp"
#include "render/classic/classic_opencl.hpp"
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
// coded taps the blocks hold the codes' samples: SliceStack::buildCodes); otherwise a relative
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
    std::vector<float> normalized;
    // An 8-bit volume's voxels and their normalization (value = (code - zero) * scale), kept
    // where a stack may be large enough to take coded taps (SliceStack::codedTapsMinBytes).
    std::vector<uint8_t> codes;
    float codeZero = 0, codeScale = 0;
    std::array<std::unique_ptr<SliceStack>, 3> stacks;  // by principal axis
    // Visible block runs of each stack, for the transfer function's transparency `runsKey`.
    std::array<VisibleBlockRuns, 3> runs;
    std::array<std::vector<uint8_t>, 3> runsKey;
    // The transfer function of the last frame, sampled for its tables.
    std::vector<TFPoint> tfPoints;
    ClassificationLut::Samples tfSamples;
    Image inter;
    ShearWarp sw;
    std::unique_ptr<ClassicOpenCL> gpu;  // the OpenCL backend, created on first use

    ClassicOpenCL& openCL(int requestedDevice) {
        const int device = resolveOpenCLDevice(requestedDevice);
        if (!gpu || gpu->device() != device) gpu = std::make_unique<ClassicOpenCL>(device);
        return *gpu;
    }

    // `coded`: a CPU frame, which samples coded taps where the stack qualifies.
    SliceStack& stack(const ShearWarp& f, bool gradients, bool coded, int threads) {
        auto& s = stacks[std::size_t(f.principalAxis)];
        if (!s)
            s = std::make_unique<SliceStack>(SliceStack::build(normalized, dims, f.perm, threads));
        if (coded && !codes.empty() && s->codes.empty() &&
            s->values.size() * sizeof(float) >= SliceStack::codedTapsMinBytes()) {
            s->buildCodes(codes.data(), dims, f.perm, codeZero, codeScale, threads);
            runsKey[std::size_t(f.principalAxis)].clear();  // its blocks changed
        }
        if (gradients) s->buildGradients(threads);
        return *s;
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

ClassicRenderer::ClassicRenderer(const VolumeView& volume) : impl_(std::make_unique<Impl>()) {
    impl_->dims = volume.dims();
    impl_->spacing = volume.spacing();
    impl_->normalized = normalizedSamples(volume);
    // No stack is larger than (X + 1) (Y + 1) (Z + 1) floats.
    const Dims& d = impl_->dims;
    const double most = 4.0 * double(d[0] + 1) * double(d[1] + 1) * double(d[2] + 1);
    const double lo = volume.range().lo, hi = volume.range().hi;
    if (volume.type() == ScalarType::UInt8 && hi > lo &&
        most >= double(SliceStack::codedTapsMinBytes())) {
        impl_->codes = denseCodes(volume);
        impl_->codeZero = float(lo);
        impl_->codeScale = float(1.0 / (hi - lo));
    }
}

ClassicRenderer::~ClassicRenderer() = default;

const Image& ClassicRenderer::intermediate() const {
    return impl_->inter;
}
const ShearWarp& ClassicRenderer::lastFactorization() const {
    return impl_->sw;
}

void ClassicRenderer::render(const TransferFunction& tf, const View& view, const RenderOptions& opt,
                             Image& out, RenderStats* stats) {
    Timer total;
    const int threads = resolveThreads(opt.threads);
    const Mat4 M = viewMatrix(view, impl_->dims, impl_->spacing);
    const ShearWarp sw = factorize(M, impl_->dims, impl_->spacing);
    impl_->sw = sw;
    ClassicOpenCL* gpu = opt.backend == Backend::OpenCL ? &impl_->openCL(opt.device) : nullptr;
    // CPU frames take the AVX2 loop where there is one (the same image).
    const bool vector = !gpu && avx2Enabled();
    Timer pre;
    const SliceStack& S = impl_->stack(sw, opt.shading.enabled, !gpu, threads);
    const double preMs = pre.ms();

    // Opacity is per unit length of the finest spacing.
    const double dref = std::min({impl_->spacing[0], impl_->spacing[1], impl_->spacing[2]});
    if (impl_->tfSamples.empty() || impl_->tfPoints != tf.points()) {
        impl_->tfSamples = ClassificationLut::sample(tf);
        impl_->tfPoints = tf.points();
    }
    const ClassificationLut lut(impl_->tfSamples, sw.sampleDistancePhysical() / dref, threads);
    const int W = sw.interWidth, H = sw.interHeight;
    const int I = S.I, J = S.J, K = S.K;
    const SlicePlacements placements(sw, K);
    const std::vector<AxisPlacement>&pi = placements.i, &pj = placements.j;
    Image& inter = impl_->inter;
    if (gpu) {
        const std::vector<SlicePlacement> sp = placements.forDevice(I, J);
        out = gpu->render(S, sp, sw, lut, view, opt, inter, stats);
        if (stats) {
            stats->preprocessMs += preMs;
            stats->totalMs = total.ms();
        }
        return;
    }

    const HeadlightShader shader(opt.shading, normalMatrix(sw.mPrime));
    // The intermediate image's memory is kept between frames (its size changes with the view);
    // each band clears its own rows.
    inter.resize(W, H);
    std::atomic<int64_t> samples{0};
    // Without skipping every row pair is one run over all its blocks.
    Timer runsTimer;
    const VisibleBlockRuns* runs =
        opt.skipEmpty ? &impl_->visibleRuns(sw.principalAxis, S, lut, threads) : nullptr;
    const double runsMs = runsTimer.ms();
    const uint16_t allBlocks[2] = {0, uint16_t(S.blocksPerRow)};
    // The same as bits, for the AVX2 loop.
    const int tapWords = runs ? runs->words : (S.blocksPerRow + 63) / 64;
    std::vector<uint64_t> allTapBits(runs ? 0 : std::size_t(tapWords), 0);
    for (int b = 0; b < (runs ? 0 : S.blocksPerRow); ++b)
        allTapBits[std::size_t(b / 64)] |= uint64_t(1) << (b % 64);

    Timer comp;
    // Bands of rows, each walked slice by slice (front to back) so that a slice's rows are
    // read in memory order; every pixel still sees the slices in the same order, so the image
    // does not depend on the band size or the thread count.
    constexpr int kBand = 8;
    const int bands = (H + kBand - 1) / kBand;
    // The AVX2 bands record where their rows are nonzero (the warp then need not scan them).
    std::array<int, 2>* const interSpans = vector ? ImageSpanAccess::spans(inter).data() : nullptr;
    parallelFor(bands, threads, 1, [&](int64_t b0, int64_t b1) {
        // Locals, not captured references, so the inner loop keeps them in registers.
        const bool shade = opt.shading.enabled, terminate = opt.ertThreshold < 1.0;
        const float ert = float(opt.ertThreshold);
        const float* const lutTable = lut.table().data();
        const int64_t nextSlice = sw.frontIsK0 ? S.sliceStride : -S.sliceStride;
        // The AVX2 loop's frame-wide settings; each slice row sets its taps and weights.
        ClassicRun vrun;
        vrun.rowStride = S.rowStride;
        vrun.table = lutTable;
        vrun.lo = lut.visibleLo();
        vrun.hi = lut.visibleHi();
        vrun.terminate = terminate;
        vrun.ert = ert;
        vrun.shader = shade ? &shader : nullptr;
        vrun.codeZero = S.codeZero;
        vrun.codeScale = S.codeScale;
        std::array<OpaqueLinks, kBand> bandLinks;
        // The AVX2 loop's blocks of eight pixels not yet all opaque, a bit each, per band row.
        OpenBlocks openBlocks(W, vector ? kBand : 0);
        // The AVX2 loop composites into planar rows (planar_rows.hpp), copied into the
        // intermediate image when the band is done; the portable loop into the image itself.
        const planar::Band planarBand(W, vector ? kBand : 0);
        int64_t localSamples = 0;
        for (int64_t band = b0; band < b1; ++band) {
            const int vBegin = int(band) * kBand, vEnd = std::min(H, vBegin + kBand);
            const int rows = vEnd - vBegin;
            if (vector)
                planarBand.clear(rows);
            else
                std::memset(inter.at(0, vBegin), 0, std::size_t(rows) * std::size_t(W) * 16);
            for (int v = vBegin; v < vEnd; ++v) bandLinks[std::size_t(v - vBegin)].reset(W);
            openBlocks.reset();
            for (int kk = 0; kk < K; ++kk) {
                const int k = sw.frontIsK0 ? kk : K - 1 - kk;
                const bool hasNext = kk + 1 < K;
                const AxisPlacement& PJ = pj[std::size_t(k)];
                int va = std::max(vBegin, PJ.first(J)), vb = std::min(vEnd - 1, PJ.last(J));
                if (runs) {  // rows v tap row pair j0 = v + tap(0)
                    const std::array<int, 2>& has = runs->rowsWithRuns[std::size_t(k)];
                    va = std::max(va, has[0] - PJ.tap(0));
                    vb = std::min(vb, has[1] - PJ.tap(0));
                }
                for (int v = va; v <= vb; ++v) {
                    OpaqueLinks& links = bandLinks[std::size_t(v - vBegin)];
                    float* row = vector ? planarBand.row(v - vBegin) : inter.at(0, v);
                    const int j0 = PJ.tap(v);
                    const float wj = PJ.w;
                    const AxisPlacement& PI = pi[std::size_t(k)];
                    const float wi = PI.w;
                    const int uEnd = PI.last(I);
                    const int i0OfU0 = PI.tap(0);  // tap index i0 = u + i0OfU0
                    const std::size_t rowStart = std::size_t(S.index(0, j0, k));
                    const float* base = &S.values[rowStart];
                    // Coded taps where the stack has them (the same rows, a byte per voxel).
                    const uint8_t* codes = S.codes.empty() ? nullptr : &S.codes[rowStart];
                    const std::size_t rowPair = std::size_t(k) * std::size_t(J) + std::size_t(j0);
                    const uint16_t* run = runs ? runs->runs(rowPair) : allBlocks;
                    const int nRuns = runs ? runs->count(rowPair) : 1;
                    if (nRuns == 0) continue;
                    if (vector) {
                        vrun.row = base;
                        vrun.codes = codes;
                        vrun.off = i0OfU0;
                        vrun.wi = wi;
                        vrun.wj = wj;
                        if (shade) vrun.gradients = &S.gradients[rowStart * 3];
                        // The row's visible blocks by their bits, every run at once.
                        ClassicRowPixels px;
                        px.first = PI.first(I);
                        px.end = uEnd;
                        px.tapBits = runs ? runs->blockBits(rowPair) : allTapBits.data();
                        px.tapWords = tapWords;
                        px.openBlocks = openBlocks.row(v - vBegin);
                        px.prefetch = hasNext;
                        px.prefetchTop = v == va;
                        px.nextSlice = nextSlice;
                        localSamples += compositeClassicRowAvx2(vrun, px, links, row);
                        continue;
                    }
                    int u = links.find(PI.first(I));
                    for (int r = 0; r < nRuns && u <= uEnd; ++r) {
                        // Pixels ua..runEnd tap the visible blocks [run[0], run[1]).
                        const int ua = int(run[2 * r]) * SliceStack::kBlock - i0OfU0;
                        const int runEnd =
                            std::min(uEnd, int(run[2 * r + 1]) * SliceStack::kBlock - 1 - i0OfU0);
                        if (runEnd < u) continue;
                        if (u < ua) u = terminate ? links.find(ua) : ua;
                        // The next slice's taps for these pixels (those left open are a
                        // subset): its row pairs are walked after this band's other rows.
                        if (hasNext && u <= runEnd) {
                            if (codes)
                                prefetchTapRows(codes, nextSlice + u + i0OfU0, runEnd - u + 2,
                                                S.rowStride, v == va);
                            else
                                prefetchTapRows(base, nextSlice + u + i0OfU0, runEnd - u + 2,
                                                S.rowStride, v == va);
                        }
                        while (u <= runEnd) {
                            float s;
                            if (codes) {
                                const uint8_t* p = codes + (u + i0OfU0);
                                const uint8_t* q = p + S.rowStride;
                                const float top = float(p[0]) + wi * (float(p[1]) - float(p[0]));
                                const float bot = float(q[0]) + wi * (float(q[1]) - float(q[0]));
                                s = S.codeValue(top + wj * (bot - top));
                            } else {
                                const float* p = base + (u + i0OfU0);
                                const float top = p[0] + wi * (p[1] - p[0]);
                                const float* q = p + S.rowStride;
                                const float bot = q[0] + wi * (q[1] - q[0]);
                                s = top + wj * (bot - top);
                            }
                            ++localSamples;
                            if (!lut.mayBeVisible(s)) {
                                // certainly transparent: nothing to composite
                            } else if (!shade) {
                                const float alpha =
                                    compositeUnshaded(lutTable, s, row + std::size_t(u) * 4);
                                if (terminate && alpha >= ert) links.markOpaque(u);
                            } else {
                                float c[4];
                                lut.lookup(s, c);
                                if (c[3] > 0) {
                                    const std::size_t g00 =
                                        std::size_t(S.index(u + i0OfU0, j0, k)) * 3;
                                    const std::size_t g01 = g00 + std::size_t(S.rowStride) * 3;
                                    const float* G = S.gradients.data();
                                    float g[3];
                                    for (int a = 0; a < 3; ++a) {
                                        const float t =
                                            G[g00 + a] + wi * (G[g00 + 3 + a] - G[g00 + a]);
                                        const float b2 =
                                            G[g01 + a] + wi * (G[g01 + 3 + a] - G[g01 + a]);
                                        g[a] = t + wj * (b2 - t);
                                    }
                                    shader.shade(g, c);
                                    float* d = row + std::size_t(u) * 4;
                                    const float tr = 1.0f - d[3];
                                    for (int ch = 0; ch < 4; ++ch) d[ch] += tr * c[ch];
                                    if (terminate && d[3] >= ert) links.markOpaque(u);
                                }
                            }
                            u = terminate ? links.find(u + 1) : u + 1;
                        }
                    }
                }
            }
            if (vector) planarBand.copyInto(inter, interSpans, vBegin, rows);
        }
        samples += localSamples;
    });
    if (vector) ImageSpanAccess::declareKnown(inter);
    const double compMs = comp.ms();

    Timer warp;
    warpImageInto(out, inter, sw, view.width, view.height, opt.warp, threads);
    if (stats) {
        stats->preprocessMs = preMs + runsMs;
        stats->compositeMs = compMs;
        stats->warpMs = warp.ms();
        stats->totalMs = total.ms();
        stats->samples = samples.load();
        stats->slices = K;
        stats->interWidth = W;
        stats->interHeight = H;
    }
}

Image ClassicRenderer::render(const TransferFunction& tf, const View& view,
                              const RenderOptions& opt, RenderStats* stats) {
    Image out;
    render(tf, view, opt, out, stats);
    return out;
}

}  // namespace fsw
