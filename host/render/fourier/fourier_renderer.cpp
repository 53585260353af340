// The Fourier-domain shear-warp renderer on the CPU: preprocessing (cached), K resampling,
// then slices in batches: the per-slice spectral stages run one slice per thread, and
// compositing runs over intermediate-image rows (each thread owns whole rows, so the image
// does not depend on the thread count). Rows that early ray termination has made opaque
// and rows the transfer function makes transparent skip the inverse transforms of the
// gradient channels or the whole row.
#include "render/fourier/fourier_renderer.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <sstream>
#include <type_traits>

#include "classify/classification_lut.hpp"
#include "classify/shading.hpp"
#include "fsw/error.hpp"
#include "fsw/preintegration.hpp"
#include "render/fourier/fourier_frame.hpp"
#include "render/fourier/fourier_opencl.hpp"
#include "render/fourier/fourier_slices.hpp"
#include "render/fourier/fourier_volume.hpp"
#include "render/common/options_check.hpp"
#include "render/common/render_control.hpp"
#include "render/fourier/spatial_slices.hpp"
#include "render/warp/warp.hpp"
#include "util/memory.hpp"
#include "util/parallel.hpp"
#include "util/timer.hpp"
#include "volume/view_samples.hpp"

namespace fsw {

namespace {

template <typename T>
struct State {
    std::unique_ptr<FourierVolume<T>> volume;
    spectral::Spectrum<T> density, dk;  // mixed-domain volumes of the last frame
    spectral::AlignedVector<T> store;   // batch of real slices, kept between frames
    std::vector<int32_t> links;
    std::vector<float> previous;  // pre-integrated classification: last sample per pixel
    // The pruned slice inverse (FFTW_MEASURE plans), rebuilt only when the slice size changes.
    std::unique_ptr<spectral::PrunedSliceInverse<T>> inverse;
    // The spatial method: the volume re-indexed to the principal axis `orientedPerm`.
    std::vector<T> oriented;
    std::array<int, 3> orientedPerm{-1, -1, -1};
};

int64_t roundUp16(int64_t n) {
    return (n + 15) / 16 * 16;
}

int batchSize(int threads) {
    return std::max(4, 2 * threads);
}

// Early-ray-termination skip links of one intermediate row (W + 1 entries): next[u] == u
// while pixel u is open; an opaque pixel links to u + 1. findOpen(u): the first open pixel
// >= u, compressing the path (only the thread that owns the row calls it); peekOpen: the
// same without writing (the slice threads read the links concurrently).
inline int findOpen(int32_t* next, int u) {
    int r = u;
    while (next[r] != r) r = next[r];
    while (next[u] != r) {
        const int n = next[u];
        next[u] = r;
        u = n;
    }
    return r;
}
inline int peekOpen(const int32_t* next, int u) {
    while (next[u] != u) u = next[u];
    return u;
}

}  // namespace

struct FourierRenderer::Impl {
    Dims dims;
    Vec3d spacing;
    std::vector<float> normalized;
    State<float> f32;
    State<double> f64;
    Image inter;
    ShearWarp sw;
    FourierStageTimes stages;
    std::unique_ptr<FourierOpenCL> gpu;  // the OpenCL backend, created on first use
    double hitThreshold = 0;             // surface hits recorded when > 0
    std::vector<SurfaceHit> hits;
    FourierFrame frame;  // the last frame's geometry
    // The pre-integration table of the last frame (--classify preintegrated), and its key.
    PreintegrationTable table;
    std::vector<float> tableKey;

    template <typename T>
    State<T>& state();

    FourierOpenCL& openCL(int requestedDevice) {
        const int device = resolveOpenCLDevice(requestedDevice);
        if (!gpu || gpu->device() != device) gpu = std::make_unique<FourierOpenCL>(device);
        return *gpu;
    }

    uint64_t estimate(const FourierFrame& fr, const RenderOptions& opt, bool haveVolume) const;

    template <typename T>
    void render(const TransferFunction& tf, const View& view, const RenderOptions& opt,
                Image& image, RenderStats* stats, const RenderControl* control);
};

template <>
State<float>& FourierRenderer::Impl::state<float>() {
    return f32;
}
template <>
State<double>& FourierRenderer::Impl::state<double>() {
    return f64;
}

uint64_t FourierRenderer::Impl::estimate(const FourierFrame& fr, const RenderOptions& opt,
                                         bool haveVolume) const {
    const uint64_t c = opt.fourier.doublePrecision ? 16 : 8;
    const bool shade = opt.shading.enabled;
    const uint64_t batch = uint64_t(batchSize(resolveThreads(opt.threads)));
    const uint64_t slots =
        batch * (shade ? 4 : 1) * uint64_t(fr.Jz) * uint64_t(roundUp16(fr.Iz)) * (c / 2);
    const uint64_t image = uint64_t(fr.W) * uint64_t(fr.H) * (16 + 4);
    if (opt.method == Method::Spatial) {  // oriented volume, per-thread planes and rows
        const uint64_t volume = uint64_t(fr.I) * uint64_t(fr.J) * uint64_t(fr.K) * (c / 2);
        const uint64_t perSource =
            (uint64_t(fr.I + 8) * uint64_t(fr.J) * 2 + uint64_t(fr.J) * uint64_t(fr.Iz) * 3) *
            (c / 2);
        return volume + slots + batch * perSource + image;
    }
    const uint64_t b = uint64_t(opt.fourier.border);
    const uint64_t Px = uint64_t(dims[0]) + 2 * b, Py = uint64_t(dims[1]) + 2 * b,
                   Pz = uint64_t(dims[2]) + 2 * b;
    const uint64_t spectrum = (Px / 2 + 1) * Py * Pz * c;
    uint64_t bytes = 0;
    if (!haveVolume)
        bytes += spectrum + Px * Py * Pz * (c / 2);  // + the padded real volume
    else
        bytes += spectrum;
    if (fr.sw.perm != std::array<int, 3>{0, 1, 2}) bytes += spectrum;  // re-indexed copy
    const uint64_t mixed = uint64_t(fr.Pi / 2 + 1) * uint64_t(fr.Pj) * uint64_t(fr.Kr) * c;
    bytes += mixed * (shade ? 2 : 1);
    bytes += slots;
    bytes += batch * 4 * uint64_t(fr.Pi / 2 + 1) * uint64_t(fr.Jz) * c;
    bytes += image;
    return bytes;
}

template <typename T>
void FourierRenderer::Impl::render(const TransferFunction& tf, const View& view,
                                   const RenderOptions& opt, Image& image, RenderStats* stats,
                                   const RenderControl* control) {
    Timer total;
    const int threads = resolveThreads(opt.threads);
    const FourierOptions& fo = opt.fourier;
    const Mat4 M = viewMatrix(view, dims, spacing);
    sw = factorize(M, dims, spacing);
    frame = planFourierFrame(sw, fo.border, fo.step, fo.zoom);
    const FourierFrame& fr = frame;
    hits.clear();
    State<T>& st = state<T>();
    const bool spatial = opt.method == Method::Spatial;
    const bool rebuild = !spatial && (!st.volume || st.volume->border() != fo.border ||
                                      st.volume->window() != fo.window);
    {
        const uint64_t need = estimate(fr, opt, !rebuild);
        std::ostringstream what;
        what << (spatial ? "spatial" : "fourier") << " render (" << dims[0] << "x" << dims[1] << "x"
             << dims[2] << ", step " << fo.step << ", zoom " << fr.zi << ", " << fr.Kr
             << " slices of " << fr.Iz << "x" << fr.Jz << ")";
        checkMemory(need, what.str());
    }
    checkCancel(control);
    stages = FourierStageTimes();
    if (rebuild) {
        st = State<T>();
        st.volume =
            std::make_unique<FourierVolume<T>>(normalized, dims, fo.border, fo.window, threads);
        stages.preprocessMs = st.volume->preprocessMs();
    }
    Timer tr;
    // The spectrum re-indexed to the principal axis (the spatial method has none).
    const spectral::Spectrum<T>* S = spatial ? nullptr : &st.volume->oriented(sw.perm, threads);
    if (spatial && st.orientedPerm != sw.perm) {
        st.oriented = orientVolume<T>(normalized, dims, sw.perm, threads);
        st.orientedPerm = sw.perm;
    }
    stages.reindexMs = tr.ms();
    checkCancel(control);

    const bool shade = opt.shading.enabled;
    const double dref = std::min({spacing[0], spacing[1], spacing[2]});
    const ClassificationLut lut(tf, fr.sampleDistancePhysical / dref);
    if constexpr (std::is_same_v<T, float>) {
        if (opt.backend == Backend::OpenCL) {
            FourierDeviceFrame df;
            df.oriented = S;  // OpenCL is refused for the spatial method before this
            df.frame = &fr;
            df.lut = &lut;
            df.shading = opt.shading;
            df.normalMatrix = normalMatrix(sw.mPrime);
            df.ertThreshold = opt.ertThreshold;
            df.warp = opt.warp;
            df.width = view.width;
            df.height = view.height;
            df.control = control;
            const double pre = stages.preprocessMs, reindex = stages.reindexMs;
            image = openCL(opt.device).render(df, inter, stages);
            stages.preprocessMs = pre;
            stages.reindexMs = reindex;
            stages.frameMs = total.ms();
            if (stats) {
                *stats = RenderStats();
                stats->totalMs = stages.frameMs;
                stats->compositeMs = stages.compositeMs;
                stats->warpMs = stages.warpMs;
                stats->preprocessMs = stages.preprocessMs;
                stats->slices = int(fr.slices.size());
                stats->interWidth = fr.W;
                stats->interHeight = fr.H;
                stats->sampleDistance = fr.sampleDistanceVoxels;
                stats->zoom[0] = fr.zi;
                stats->zoom[1] = fr.zj;
            }
            return;
        }
    }
    const int B = batchSize(threads);
    // One slice source per batch slot: spectral (K-resampled mixed volumes, pruned inverse)
    // or spatial (separable filtering of the oriented volume).
    std::vector<std::unique_ptr<SliceSource<T>>> synth;
    ZoomMap map;
    if (spatial) {
        st.density = spectral::Spectrum<T>();
        st.dk = spectral::Spectrum<T>();
        for (int s = 0; s < B; ++s)
            synth.push_back(std::make_unique<SpatialSliceSynthesizer<T>>(
                fr, fo.filter, st.oriented.data(), shade));
    } else {
        KResampleTimes kt;
        kResample(*S, fr.Kr, false, st.density, threads, &kt);
        if (shade)
            kResample(*S, fr.Kr, true, st.dk, threads, &kt);
        else
            st.dk = spectral::Spectrum<T>();
        stages.kPadMs = kt.padMs;
        stages.kDeriveMs = kt.deriveMs;
        stages.kInverseMs = kt.inverseMs;
        checkCancel(control);
        map = ZoomMap::make(fr);
        if (!st.inverse || st.inverse->Iz() != fr.Iz || st.inverse->Jz() != fr.Jz ||
            st.inverse->cols() != map.cols)
            st.inverse = std::make_unique<spectral::PrunedSliceInverse<T>>(fr.Iz, fr.Jz, map.cols);
        const double scale = 1.0 / (double(fr.Kr) * double(fr.Pi) * double(fr.Pj));
        for (int s = 0; s < B; ++s)
            synth.push_back(std::make_unique<SliceSynthesizer<T>>(
                fr, map, *st.inverse, scale, st.density.ptr(), shade ? st.dk.ptr() : nullptr));
    }
    const HeadlightShader shader(opt.shading, normalMatrix(sw.mPrime));
    const bool terminate = opt.ertThreshold < 1.0;
    const float ert = float(opt.ertThreshold);

    const int W = fr.W, H = fr.H;
    if (inter.width() != W || inter.height() != H)
        inter = Image(W, H);
    else
        std::fill(inter.pixels().begin(), inter.pixels().end(), 0.0f);
    const bool recordHits = hitThreshold > 0 && shade;
    // Pre-integrated classification: slab (previous sample, this sample) of every ray; the
    // previous slice's value waits in an intermediate-image-sized buffer (NaN: none yet).
    const bool slabs = fo.classify == FourierOptions::Classify::Preintegrated;
    if (slabs) {
        const PreintegratedOptions& po = opt.preintegrated;
        std::vector<float> key = lut.table();  // the TF at the slab length (and its size)
        key.push_back(float(po.tableSize));
        key.push_back(float(int(po.integration)));
        key.push_back(float(fr.sampleDistancePhysical / dref));
        if (key != tableKey || table.size != po.tableSize) {
            table = buildPreintegrationTable(tf, fr.sampleDistancePhysical / dref, po.tableSize,
                                             po.integration, threads);
            tableKey = std::move(key);
        }
    }
    const TableLookup tableLookup = opt.preintegrated.lookup;
    std::vector<float>& previous = st.previous;
    if (slabs) previous.assign(std::size_t(W) * std::size_t(H), std::nanf(""));
    const float hitAlpha = float(hitThreshold);
    hits.assign(recordHits ? std::size_t(W) * std::size_t(H) : 0, SurfaceHit());
    const int channels = shade ? 4 : 1;
    const int64_t stride = roundUp16(fr.Iz);
    const int64_t channelSize = fr.Jz * stride;
    spectral::AlignedVector<T>& store = st.store;
    store.resize(std::size_t(B * channels * channelSize));  // rows are written before use
    // Per slot and zoomed row t: the runs of samples the transfer function may show, as
    // [first, last] pairs in runs[slot], entries rowRuns[2 (slot Jz + t)] up to (excluding)
    // rowRuns[2 (slot Jz + t) + 1]; opaque pixels are skipped while compositing.
    std::vector<std::vector<int32_t>> runs(static_cast<std::size_t>(B));
    std::vector<int32_t> rowRuns(std::size_t(B * fr.Jz) * 2);
    std::vector<std::vector<uint8_t>> masks(static_cast<std::size_t>(B),
                                            std::vector<uint8_t>(std::size_t(fr.Iz) + 8));
    std::vector<int32_t>& links = st.links;
    links.resize(terminate ? std::size_t(H) * std::size_t(W + 1) : 0);
    parallelFor(terminate ? H : 0, threads, 64, [&](int64_t v0, int64_t v1) {
        for (int64_t v = v0; v < v1; ++v)
            std::iota(links.begin() + v * (W + 1), links.begin() + (v + 1) * (W + 1), 0);
    });
    auto out = [&](int slot, int c) { return store.data() + (slot * channels + c) * channelSize; };

    auto synthesize = [&](int slot, const FourierSlice& sl) {
        SliceSource<T>& sy = *synth[std::size_t(slot)];
        std::vector<int32_t>& rr = runs[std::size_t(slot)];
        int32_t* rowRun = &rowRuns[std::size_t(slot * fr.Jz) * 2];
        rr.clear();
        std::fill(rowRun, rowRun + 2 * fr.Jz, 0);
        const int a = sl.i.t0 + sl.i.n, b = sl.i.t1 + sl.i.n;
        std::vector<int> rows;
        for (int t = sl.j.t0; t <= sl.j.t1 && a <= b; ++t) {
            const int v = t + sl.j.n;
            if (terminate && peekOpen(&links[std::size_t(v) * std::size_t(W + 1)], a) > b) continue;
            rows.push_back(t);
        }
        if (rows.empty()) return;
        sy.begin(sl);
        T* d0 = out(slot, 0);
        sy.density(rows, d0, stride);
        // Runs of samples the transfer function may show; rows without one need neither
        // gradients nor compositing.
        std::vector<int> visible;
        uint8_t* mask = masks[std::size_t(slot)].data();
        const T lo = T(lut.visibleLo()), hi = T(lut.visibleHi());
        for (int t : rows) {
            const T* r = d0 + t * stride;
            const int i0 = sl.i.t0, i1 = sl.i.t1;
            if (slabs)  // a slab may show where neither of its ends does: keep every sample
                std::fill(mask + i0, mask + i1 + 1, uint8_t(1));
            else
                for (int i = i0; i <= i1; ++i) mask[i] = uint8_t((r[i] > lo) & (r[i] < hi));
            const std::size_t before = rr.size();
            int i = i0;
            while (i <= i1) {
                uint64_t word;
                while (i + 8 <= i1 + 1 && (std::memcpy(&word, mask + i, 8), word == 0)) i += 8;
                while (i <= i1 && !mask[i]) ++i;
                if (i > i1) break;
                const int first = i;
                while (i <= i1 && mask[i]) ++i;
                rr.push_back(first);
                rr.push_back(i - 1);
            }
            if (rr.size() > before) visible.push_back(t);
            rowRun[2 * t] = int32_t(before);
            rowRun[2 * t + 1] = int32_t(rr.size());
        }
        if (!shade || visible.empty()) return;
        sy.gradients(visible, out(slot, 1), out(slot, 2), out(slot, 3), stride);
    };

    std::atomic<int64_t> samples{0};
    double compositeMs = 0, slicesMs = 0;
    const int n = int(fr.slices.size());
    for (int b0 = 0; b0 < n; b0 += B) {
        checkCancel(control);
        const int nb = std::min(B, n - b0);
        Timer ts;
        parallelFor(nb, threads, 1, [&](int64_t s0, int64_t s1) {
            for (int64_t s = s0; s < s1; ++s) synthesize(int(s), fr.slices[std::size_t(b0 + s)]);
        });
        slicesMs += ts.ms();
        Timer tc;
        parallelFor(H, threads, 4, [&](int64_t v0, int64_t v1) {
            int64_t local = 0;
            for (int64_t vv = v0; vv < v1; ++vv) {
                const int v = int(vv);
                float* row = inter.at(0, v);
                int32_t* next = terminate ? &links[std::size_t(v) * std::size_t(W + 1)] : nullptr;
                for (int s = 0; s < nb; ++s) {
                    const FourierSlice& sl = fr.slices[std::size_t(b0 + s)];
                    const int t = v - sl.j.n;
                    if (t < sl.j.t0 || t > sl.j.t1) continue;
                    const int32_t* rowRun = &rowRuns[std::size_t(s * fr.Jz + t) * 2];
                    if (rowRun[0] == rowRun[1]) continue;
                    const T* d0 = out(s, 0) + t * stride;
                    const T* g0 = shade ? out(s, 1) + t * stride : nullptr;
                    const T* g1 = shade ? out(s, 2) + t * stride : nullptr;
                    const T* g2 = shade ? out(s, 3) + t * stride : nullptr;
                    const int n = sl.i.n;
                    const std::vector<int32_t>& rr = runs[std::size_t(s)];
                    for (int32_t q = rowRun[0]; q < rowRun[1]; q += 2) {
                        const int uEnd = rr[std::size_t(q) + 1] + n;
                        for (int u = terminate ? findOpen(next, rr[std::size_t(q)] + n)
                                               : rr[std::size_t(q)] + n;
                             u <= uEnd; u = terminate ? findOpen(next, u + 1) : u + 1) {
                            const int ti = u - n;
                            const float sv = float(d0[ti]);
                            ++local;
                            float* px = row + std::size_t(u) * 4;
                            float c[4];
                            if (slabs) {
                                float& before =
                                    previous[std::size_t(v) * std::size_t(W) + std::size_t(u)];
                                const float sf = before;
                                before = sv;
                                if (std::isnan(sf)) continue;  // the ray's first sample
                                table.lookup(sf, sv, tableLookup, c);
                            } else {
                                lut.lookup(sv, c);
                            }
                            if (c[3] <= 0) continue;
                            if (shade) {
                                const float g[3] = {float(g0[ti]), float(g1[ti]), float(g2[ti])};
                                if constexpr (std::is_same_v<T, float>)
                                    shader.shadeFloat(g, c);
                                else
                                    shader.shade(g, c);
                            }
                            const float tr = 1.0f - px[3];
                            const bool below = px[3] < hitAlpha;
                            for (int ch = 0; ch < 4; ++ch) px[ch] += tr * c[ch];
                            if (recordHits && below && px[3] >= hitAlpha) {
                                SurfaceHit& h =
                                    hits[std::size_t(v) * std::size_t(W) + std::size_t(u)];
                                h.k = float(sl.k);
                                h.gradient[0] = float(g0[ti]);
                                h.gradient[1] = float(g1[ti]);
                                h.gradient[2] = float(g2[ti]);
                            }
                            if (terminate && px[3] >= ert) next[u] = u + 1;
                        }
                    }
                }
            }
            samples += local;
        });
        compositeMs += tc.ms();
        reportProgress(control, 0.98 * double(b0 + nb) / double(n));
    }
    checkCancel(control);

    SliceStageTimes sum;
    for (const auto& sy : synth) sum.add(sy->times);
    stages.slicePadMs = sum.padMs;
    stages.phaseShiftMs = sum.phaseMs;
    stages.deriveMs = sum.deriveMs;
    stages.inverseFftMs = sum.inverseMs;
    stages.columnPasses = sum.columnPasses;
    stages.columnsPerPass = map.cols;
    stages.rowTransforms = sum.rows;
    stages.slicesWallMs = slicesMs;
    stages.compositeMs = compositeMs;
    stages.slices = n;
    stages.sliceCount = fr.Kr;
    stages.Iz = fr.Iz;
    stages.Jz = fr.Jz;
    stages.bytes = (st.volume ? st.volume->bytes() : st.oriented.size() * sizeof(T)) +
                   (st.density.data.size() + st.dk.data.size()) * sizeof(std::complex<T>) +
                   store.size() * sizeof(T);

    Timer tw;
    warpImageInto(image, inter, sw, view.width, view.height, opt.warp, threads, {fr.zi, fr.zj});
    stages.warpMs = tw.ms();
    stages.frameMs = total.ms();
    if (stats) {
        *stats = RenderStats();
        stats->totalMs = stages.frameMs;
        stats->compositeMs = compositeMs;
        stats->warpMs = stages.warpMs;
        stats->preprocessMs = stages.preprocessMs;
        stats->samples = samples.load();
        stats->slices = n;
        stats->interWidth = W;
        stats->interHeight = H;
        stats->sampleDistance = fr.sampleDistanceVoxels;
        stats->zoom[0] = fr.zi;
        stats->zoom[1] = fr.zj;
    }
}

FourierRenderer::FourierRenderer(const VolumeView& volume) : impl_(std::make_unique<Impl>()) {
    impl_->dims = volume.dims();
    impl_->spacing = volume.spacing();
    impl_->normalized = normalizedSamples(volume);
}

FourierRenderer::~FourierRenderer() = default;

void FourierRenderer::render(const TransferFunction& tf, const View& view,
                             const RenderOptions& options, Image& out, RenderStats* stats,
                             const RenderControl* control) {
    checkFourierBackend(options);
    if (options.fourier.doublePrecision)
        impl_->render<double>(tf, view, options, out, stats, control);
    else
        impl_->render<float>(tf, view, options, out, stats, control);
}

Image FourierRenderer::render(const TransferFunction& tf, const View& view,
                              const RenderOptions& options, RenderStats* stats) {
    Image out;
    render(tf, view, options, out, stats);
    return out;
}

uint64_t FourierRenderer::estimateBytes(const View& view, const RenderOptions& options) const {
    const Mat4 M = viewMatrix(view, impl_->dims, impl_->spacing);
    const ShearWarp sw = factorize(M, impl_->dims, impl_->spacing);
    const FourierFrame fr =
        planFourierFrame(sw, options.fourier.border, options.fourier.step, options.fourier.zoom);
    return impl_->estimate(fr, options, false);
}

const Image& FourierRenderer::intermediate() const {
    return impl_->inter;
}
const ShearWarp& FourierRenderer::lastFactorization() const {
    return impl_->sw;
}
const FourierStageTimes& FourierRenderer::lastStages() const {
    return impl_->stages;
}

void FourierRenderer::recordSurfaceHits(double alphaThreshold) {
    if (!(alphaThreshold >= 0 && alphaThreshold < 1))
        throw InputError("surface hits: the opacity threshold must lie in [0, 1)");
    impl_->hitThreshold = alphaThreshold;
}

const std::vector<SurfaceHit>& FourierRenderer::surfaceHits() const {
    return impl_->hits;
}

std::vector<float> FourierRenderer::surfaceAngles(const Field& field) const {
    const FourierFrame& fr = impl_->frame;
    const ShearWarp& sw = fr.sw;
    const auto& hits = impl_->hits;
    std::vector<float> angles(hits.size(), std::nanf(""));
    for (std::size_t q = 0; q < hits.size(); ++q) {
        const SurfaceHit& h = hits[q];
        if (h.k < 0) continue;
        const double U = double(q % std::size_t(fr.W)), V = double(q / std::size_t(fr.W));
        const Vec3 ijk{U / fr.zi - sw.offsetI(h.k), V / fr.zj - sw.offsetJ(h.k), double(h.k)};
        const Vec3d g = field.gradient(sw.toXYZ(ijk));
        const Vec3 a = sw.toIJK(g);
        const double na = std::sqrt(dot(a, a));
        const Vec3 b{h.gradient[0], h.gradient[1], h.gradient[2]};
        const double nb = std::sqrt(dot(b, b));
        if (na < 1e-12 || nb < 1e-12) continue;
        const double c = std::clamp(dot(a, b) / (na * nb), -1.0, 1.0);
        angles[q] = float(std::acos(c) * 57.29577951308232);
    }
    return angles;
}

AngularError FourierRenderer::gradientError(const Field& field) const {
    std::vector<float> angles = surfaceAngles(field);
    angles.erase(
        std::remove_if(angles.begin(), angles.end(), [](float x) { return std::isnan(x); }),
        angles.end());
    AngularError e;
    e.count = int64_t(angles.size());
    if (angles.empty()) return e;
    double sum = 0;
    for (float x : angles) sum += x;
    e.mean = sum / double(angles.size());
    std::sort(angles.begin(), angles.end());
    e.max = angles.back();
    e.p95 = angles[std::min(angles.size() - 1, std::size_t(0.95 * double(angles.size())))];
    return e;
}

}  // namespace fsw
