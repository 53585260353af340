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
#include "render/common/frame_stats.hpp"
#include "render/common/options_check.hpp"
#include "render/common/render_control.hpp"
#include "render/fourier/fourier_frame.hpp"
#include "render/fourier/fourier_opencl.hpp"
#include "render/fourier/fourier_slices.hpp"
#include "render/fourier/fourier_volume.hpp"
#include "render/fourier/spatial_slices.hpp"
#include "render/fourier/view_order.hpp"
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
    HalfMixedVolume dkHalf;             // a view-order frame's half k-derivative (dk empty then)
    // A view-order frame's spectrum, and what it was made for.
    spectral::Spectrum<T> viewSpectrum;
    std::array<int, 3> viewPerm{-1, -1, -1};
    int viewBorder = -1;
    SpectralWindow viewWindow = SpectralWindow::Rectangular;
    spectral::AlignedVector<T> store;  // batch of real slices, kept between frames
    std::vector<int32_t> links;
    std::vector<float> previous;  // pre-integrated classification: last sample per pixel
    // The pruned slice inverse (FFTW_MEASURE plans), rebuilt only when the slice size changes.
    std::unique_ptr<spectral::PrunedSliceInverse<T>> inverse;
    // The spatial method: the volume re-indexed to the principal axis `orientedPerm`.
    std::vector<T> oriented;
    std::array<int, 3> orientedPerm{-1, -1, -1};
};

// The bytes of a state's volumes: spectra, mixed volumes, the spatial method's volume.
template <typename T>
uint64_t volumeBytes(const State<T>& st) {
    return (st.volume ? st.volume->bytes() : 0) +
           (st.density.data.size() + st.dk.data.size() + st.viewSpectrum.data.size()) *
               sizeof(std::complex<T>) +
           st.dkHalf.bytes() + st.oriented.size() * sizeof(T);
}

// A frame in one precision frees the other's state first (planFrame): its bytes count as freed.
template <typename T>
uint64_t otherPrecisionBytes(const State<T>& st) {
    return volumeBytes(st) + st.store.size() * sizeof(T);
}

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
    // The volume as normalized floats or, 8-bit, as its codes (a quarter of the bytes).
    StackSource source;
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

    // The factorization and frame geometry of `view` under `opt` (FourierFrame::sw).
    FourierFrame frameOf(const View& view, const RenderOptions& opt) const {
        const ShearWarp sw = factorize(viewMatrix(view, dims, spacing), dims, spacing);
        return planFourierFrame(sw, opt.fourier.border, opt.fourier.step, opt.fourier.zoom);
    }
    uint64_t estimate(const FourierFrame& fr, const RenderOptions& opt, bool haveVolume) const;
    // The view-order frame (view_order.hpp): CPU, float, the Fourier method. The others
    // (OpenCL, double precision, the spatial method) are the frame of fourier_volume.hpp.
    static bool viewOrder(const RenderOptions& opt) {
        return opt.backend == Backend::Cpu && !opt.fourier.doublePrecision &&
               opt.method == Method::Fourier;
    }
    // A view-order frame composited in `groups` groups of slices, its k-derivative (when
    // shaded) in half precision or not.
    uint64_t estimateViewOrder(const FourierFrame& fr, const RenderOptions& opt, int groups,
                               bool halfDerivative) const;
    // The frame's own buffers besides its volumes: slice slots, the intermediate image and,
    // for the spectral sources, their slice spectra.
    uint64_t frameBuffers(const FourierFrame& fr, const RenderOptions& opt,
                          bool sliceSpectra) const;
    // Whether a frame under `opt` builds the spectrum anew (none yet, another border or window;
    // never for the spatial method, which has none).
    template <typename T>
    bool rebuilds(const RenderOptions& opt) const;
    // The bytes held now that a frame of principal-axis permutation `perm` under `opt` either
    // frees before it allocates or reuses while its estimate counts them (estimate with
    // haveVolume = !rebuild): on a rebuild the whole state (State<T>() goes first); else the
    // spectrum, its re-indexed copy where the frame has one (perm not the identity: reused,
    // or freed before the new one), the spatial method's oriented volume of this perm, and on
    // a CPU frame the last frame's mixed volumes (makeSources frees them first).
    template <typename T>
    uint64_t heldForFrame(const RenderOptions& opt, const std::array<int, 3>& perm,
                          bool rebuild) const;
    // The other precision's state (a frame frees it first: planFrame).
    template <typename T>
    uint64_t otherPrecisionHeld() const {
        return std::is_same_v<T, float> ? otherPrecisionBytes(f64) : otherPrecisionBytes(f32);
    }
    // Every byte of the state's volumes (what a view-order frame frees before it allocates).
    template <typename T>
    uint64_t heldVolumes() const;
    // The frame checkFits chooses: whether it fits, its groups (0: the frame of
    // fourier_volume.hpp), whether its k-derivative is in half precision, and its bytes.
    struct Plan {
        bool fits = false;
        int groups = 0;
        bool halfDerivative = false;
        uint64_t bytes = 0;
    };
    // How the frame `fr` of `sw`, with `extra` bytes besides, runs within the memory budget or
    // what is available: a view-order frame (viewOrder) in the fewest of 1, 2, 4, ... groups
    // that fit, at each count its k-derivative in float if that fits, else in half precision;
    // else the frame of fourier_volume.hpp. Throws InputError naming the step or zoom that would
    // fit when it does not. `freed`: bytes held now that the frame of fourier_volume.hpp frees
    // before it allocates (heldForFrame); `freedViewOrder`: those the view-order frame frees
    // (heldVolumes).
    Plan checkFits(const View& view, const ShearWarp& sw, const FourierFrame& fr,
                   const RenderOptions& opt, bool haveVolume, uint64_t extra, uint64_t freed = 0,
                   uint64_t freedViewOrder = 0) const;
    // min(budget, available + freed).
    static uint64_t limitFor(const RenderOptions& opt, uint64_t freed);
    // The same without throwing (bytes: the leanest frame's when none fits).
    Plan plan(const FourierFrame& fr, const RenderOptions& opt, bool haveVolume, uint64_t extra,
              uint64_t freed, uint64_t freedViewOrder) const;
    // "; step S fits (N MiB)" or "; zoom Z fits (N MiB)": the nearest larger step (doubling,
    // up to 64 voxels) or smaller zoom whose frame plan() fits, or "" when none does.
    std::string fittingSettings(const ShearWarp& sw, const FourierFrame& fr,
                                const RenderOptions& opt, bool haveVolume, uint64_t extra,
                                uint64_t freed, uint64_t freedViewOrder) const;
};

template <typename T>
bool FourierRenderer::Impl::rebuilds(const RenderOptions& opt) const {
    const State<T>& st = const_cast<Impl*>(this)->state<T>();
    return opt.method != Method::Spatial &&
           (!st.volume || st.volume->border() != opt.fourier.border ||
            st.volume->window() != opt.fourier.window);
}

template <typename T>
uint64_t FourierRenderer::Impl::heldForFrame(const RenderOptions& opt,
                                             const std::array<int, 3>& perm, bool rebuild) const {
    const State<T>& st = const_cast<Impl*>(this)->state<T>();
    const uint64_t mixed =
        (st.density.data.size() + st.dk.data.size()) * sizeof(std::complex<T>) + st.dkHalf.bytes();
    const uint64_t other = otherPrecisionHeld<T>();
    if (opt.method == Method::Spatial)
        return other + (st.orientedPerm == perm ? st.oriented.size() * sizeof(T) : 0);
    if (rebuild)
        return other + (st.volume ? st.volume->bytes() : 0) + mixed +
               st.viewSpectrum.data.size() * sizeof(std::complex<T>);
    const bool reindexed = perm != std::array<int, 3>{0, 1, 2};
    return other + st.volume->spectrumBytes() + (reindexed ? st.volume->orientedBytes() : 0) +
           (opt.backend == Backend::Cpu ? mixed : 0);
}

template <typename T>
uint64_t FourierRenderer::Impl::heldVolumes() const {
    const State<T>& st = const_cast<Impl*>(this)->state<T>();
    const uint64_t other = otherPrecisionHeld<T>();
    return other + volumeBytes(st);
}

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
    if (opt.method == Method::Spatial) {  // oriented volume, per-thread planes and rows
        const uint64_t batch = uint64_t(batchSize(resolveThreads(opt.threads)));
        const uint64_t volume = uint64_t(fr.I) * uint64_t(fr.J) * uint64_t(fr.K) * (c / 2);
        const uint64_t perSource =
            (uint64_t(fr.I + 8) * uint64_t(fr.J) * 2 + uint64_t(fr.J) * uint64_t(fr.Iz) * 3) *
            (c / 2);
        return volume + batch * perSource + frameBuffers(fr, opt, false);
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
    bytes += mixed * (opt.shading.enabled ? 2 : 1);
    return bytes + frameBuffers(fr, opt, true);
}

uint64_t FourierRenderer::Impl::frameBuffers(const FourierFrame& fr, const RenderOptions& opt,
                                             bool sliceSpectra) const {
    const uint64_t c = opt.fourier.doublePrecision ? 16 : 8;
    const uint64_t batch = uint64_t(batchSize(resolveThreads(opt.threads)));
    const uint64_t slots = batch * (opt.shading.enabled ? 4 : 1) * uint64_t(fr.Jz) *
                           uint64_t(roundUp16(fr.Iz)) * (c / 2);
    const uint64_t image = uint64_t(fr.W) * uint64_t(fr.H) * (16 + 4);
    const uint64_t spectra =
        sliceSpectra ? batch * 4 * uint64_t(fr.Pi / 2 + 1) * uint64_t(fr.Jz) * c : 0;
    return slots + spectra + image;
}

uint64_t FourierRenderer::Impl::estimateViewOrder(const FourierFrame& fr, const RenderOptions& opt,
                                                  int groups, bool halfDerivative) const {
    const uint64_t c = opt.fourier.doublePrecision ? 16 : 8;
    const int threads = resolveThreads(opt.threads);
    const Derivative d = !opt.shading.enabled ? Derivative::None
                         : halfDerivative     ? Derivative::Half
                                              : Derivative::Full;
    return viewOrderFrameBytes(fr, sliceGroups(fr, batchSize(threads), groups), d, threads, c) +
           frameBuffers(fr, opt, true);
}

uint64_t FourierRenderer::Impl::limitFor(const RenderOptions& opt, uint64_t freed) {
    const uint64_t free = availableMemoryBytes();
    const uint64_t avail = free > UINT64_MAX - freed ? UINT64_MAX : free + freed;
    return opt.memoryBudget ? std::min(opt.memoryBudget, avail) : avail;
}

FourierRenderer::Impl::Plan FourierRenderer::Impl::plan(const FourierFrame& fr,
                                                        const RenderOptions& opt, bool haveVolume,
                                                        uint64_t extra, uint64_t freed,
                                                        uint64_t freedViewOrder) const {
    Plan p;
    if (!viewOrder(opt)) {
        p.bytes = estimate(fr, opt, haveVolume) + extra;
        p.fits = p.bytes <= limitFor(opt, freed);
        return p;
    }
    // Without a budget a frame that does not fit whole (one group, the derivative in float)
    // leaves a quarter of what is available free: more groups cost little (one K resampling
    // each; at 1024^3 shaded, one group with a half derivative measured 135 s a frame, two in
    // float 146 s) against the page cache and other processes.
    const uint64_t limit = limitFor(opt, freedViewOrder);
    const int batch = batchSize(resolveThreads(opt.threads));
    const int batches = (int(fr.slices.size()) + batch - 1) / batch;
    for (int g = 1;; g = std::min(2 * g, batches)) {
        for (bool half : {false, true}) {
            if (half && !opt.shading.enabled) break;
            const bool whole = g == 1 && !half;
            const uint64_t room = whole || opt.memoryBudget ? limit : limit / 4 * 3;
            p.bytes = estimateViewOrder(fr, opt, g, half) + extra;
            if (p.bytes <= room) {
                p.fits = true;
                p.groups = g;
                p.halfDerivative = half;
                return p;
            }
        }
        if (g >= batches) return p;
    }
}

FourierRenderer::Impl::Plan FourierRenderer::Impl::checkFits(
    const View& view, const ShearWarp& sw, const FourierFrame& fr, const RenderOptions& opt,
    bool haveVolume, uint64_t extra, uint64_t freed, uint64_t freedViewOrder) const {
    const Plan p = plan(fr, opt, haveVolume, extra, freed, freedViewOrder);
    if (p.fits) return p;
    const uint64_t need = p.bytes, limit = limitFor(opt, viewOrder(opt) ? freedViewOrder : freed);
    constexpr uint64_t kMiB = 1024 * 1024;
    const std::string grouping =
        viewOrder(opt) ? " (its mixed volumes a batch of slices at a time)" : "";
    const bool budget = opt.memoryBudget != 0 && limit == opt.memoryBudget;
    std::ostringstream what;
    what << (opt.method == Method::Spatial ? "spatial" : "fourier") << " render (" << dims[0] << "x"
         << dims[1] << "x" << dims[2] << " to a " << view.width << "x" << view.height
         << " image, step " << opt.fourier.step << ", zoom " << fr.zi << ", " << fr.Kr
         << " slices of " << fr.Iz << "x" << fr.Jz << ") would need " << need / kMiB << " MiB"
         << grouping << " but "
         << (budget ? "the memory budget (RenderOptions::memoryBudget, --max-memory) is " : "only ")
         << limit / kMiB << " MiB" << (budget ? "" : " are available")
         << fittingSettings(sw, fr, opt, haveVolume, extra, freed, freedViewOrder);
    throw InputError(what.str());
}

std::string FourierRenderer::Impl::fittingSettings(const ShearWarp& sw, const FourierFrame& fr,
                                                   const RenderOptions& opt, bool haveVolume,
                                                   uint64_t extra, uint64_t freed,
                                                   uint64_t freedViewOrder) const {
    const FourierOptions& fo = opt.fourier;
    // The plan of a frame with this step and zoom (not fitting where they are invalid).
    auto plan = [&](double step, double zoom) {
        try {
            return this->plan(planFourierFrame(sw, fo.border, step, zoom), opt, haveVolume, extra,
                              freed, freedViewOrder);
        } catch (const InputError&) {
            return Plan();
        }
    };
    std::ostringstream s;
    for (double step = fo.step * 2; step <= 64; step *= 2)
        if (const Plan p = plan(step, fo.zoom); p.fits) {
            s << "; step " << step << " fits (" << p.bytes / (1024 * 1024) << " MiB)";
            return s.str();
        }
    for (double zoom = std::min(64.0, std::floor(fr.zi) - 1); zoom >= 1; zoom -= 1)
        if (const Plan p = plan(fo.step, zoom); p.fits) {
            s << "; zoom " << zoom << " fits (" << p.bytes / (1024 * 1024) << " MiB)";
            return s.str();
        }
    return "";
}

// One CPU frame of the Fourier (or spatial) pipeline, stage by stage: the volume's spectrum
// (or oriented volume) for the principal axis, the slice sources, then batches of slices
// synthesized one per thread and composited over intermediate-image rows, then the warp.
template <typename T>
class FourierFramePass {
  public:
    FourierFramePass(FourierRenderer::Impl& impl, const TransferFunction& tf, const View& view,
                     const RenderOptions& opt, const RenderControl* control)
        : r_(impl),
          tf_(tf),
          view_(view),
          opt_(opt),
          control_(control),
          threads_(resolveThreads(opt.threads)),
          st_(impl.state<T>()),
          spatial_(opt.method == Method::Spatial),
          shade_(opt.shading.enabled) {}

    void run(Image& image, RenderStats* stats) {
        Timer total;
        planFrame();
        checkCancel(control_);
        r_.stages = FourierStageTimes();
        prepareVolume();
        checkCancel(control_);
        // The sample distance in units of the TF's reference length (the finest spacing).
        const double dref = std::min({r_.spacing[0], r_.spacing[1], r_.spacing[2]});
        const double length = frame().sampleDistancePhysical / dref;
        const ClassificationLut lut(tf_, length);
        if constexpr (std::is_same_v<T, float>) {
            if (opt_.backend == Backend::OpenCL) {
                renderOnDevice(lut, image);
                r_.stages.frameMs = total.ms();
                reportFrame(stats, figures(0));
                return;
            }
        }
        makeSources();
        checkCancel(control_);
        prepareSlabTable(lut, length);
        const HeadlightShader shader(opt_.shading, normalMatrix(r_.sw.mPrime));
        Batches batches(*this, lut, shader);
        batches.run();
        recordStages(batches);
        Timer tw;
        const FourierFrame& fr = frame();
        warpImageInto(image, r_.inter, r_.sw, view_.width, view_.height, opt_.warp, threads_,
                      {fr.zi, fr.zj});
        r_.stages.warpMs = tw.ms();
        r_.stages.frameMs = total.ms();
        reportFrame(stats, figures(batches.samples()));
    }

  private:
    const FourierFrame& frame() const { return r_.frame; }

    // The factorization and the frame's geometry; refuses a frame that cannot fit in memory.
    void planFrame() {
        const FourierOptions& fo = opt_.fourier;
        r_.sw = factorize(viewMatrix(view_, r_.dims, r_.spacing), r_.dims, r_.spacing);
        r_.frame = planFourierFrame(r_.sw, fo.border, fo.step, fo.zoom);
        r_.hits.clear();
        using Other = std::conditional_t<std::is_same_v<T, float>, double, float>;
        r_.state<Other>() = State<Other>();  // counted as freed by checkFits
        rebuild_ = r_.rebuilds<T>(opt_);
        // The output image is made at the warp, while the frame's volumes are still held.
        const uint64_t output = uint64_t(view_.width) * uint64_t(view_.height) * 4 * sizeof(float);
        const auto plan =
            r_.checkFits(view_, r_.sw, frame(), opt_, !rebuild_, output,
                         r_.heldForFrame<T>(opt_, r_.sw.perm, rebuild_), r_.heldVolumes<T>());
        groupCount_ = plan.groups;
        halfDerivative_ = plan.halfDerivative;
    }

    // The bordered volume's spectrum (cached for border and window), re-indexed to the
    // principal axis; the spatial method's volume oriented to it instead.
    void prepareVolume() {
        const FourierOptions& fo = opt_.fourier;
        if (groupCount_ > 0) {
            prepareViewSpectrum();
            return;
        }
        if (rebuild_) {
            st_ = State<T>();
            st_.volume =
                std::make_unique<FourierVolume<T>>(r_.source, fo.border, fo.window, threads_);
            r_.stages.preprocessMs = st_.volume->preprocessMs();
        }
        Timer tr;
        oriented_ = spatial_ ? nullptr : &st_.volume->oriented(r_.sw.perm, threads_);
        if (spatial_ && st_.orientedPerm != r_.sw.perm) {
            st_.oriented = orientVolume<T>(r_.source, r_.sw.perm, threads_);
            st_.orientedPerm = r_.sw.perm;
        }
        r_.stages.reindexMs = tr.ms();
    }

    // The view-order frame's spectrum (kept for the principal axis, border and
    // window); the re-indexed frame's volumes and every mixed volume freed first.
    void prepareViewSpectrum() {
        const FourierOptions& fo = opt_.fourier;
        st_.volume.reset();
        st_.oriented = std::vector<T>();
        st_.orientedPerm = {-1, -1, -1};
        if (!st_.viewSpectrum.data.empty() && st_.viewPerm == r_.sw.perm &&
            st_.viewBorder == fo.border && st_.viewWindow == fo.window)
            return;  // the mixed volumes stay for makeSources to reuse
        st_.density = spectral::Spectrum<T>();
        st_.dk = spectral::Spectrum<T>();
        st_.dkHalf = HalfMixedVolume();
        ViewOrderTimes lt;
        orientedSpectrum(r_.source, fo.border, fo.window, r_.sw.perm, st_.viewSpectrum, threads_,
                         &lt);
        st_.viewPerm = r_.sw.perm;
        st_.viewBorder = fo.border;
        st_.viewWindow = fo.window;
        r_.stages.preprocessMs = lt.readMs + lt.fftMs + lt.windowMs;
    }

    // `X` with storage for exactly `shape`: the last frame's kept when it is that size (the
    // mixed volumes of a view-order frame are rewritten group by group), else freed first.
    static void keepOrRemake(spectral::Spectrum<T>& X, const spectral::SpectrumShape& shape) {
        if (X.data.size() != std::size_t(shape.storedSize())) {
            X = spectral::Spectrum<T>();
            X = spectral::Spectrum<T>(shape);
        }
        X.shape = shape;
    }

    // Before the batch of slices from position `first`: the view-order frame's mixed slices of the
    // group that starts there.
    void enterGroup(int first) {
        if (groupCount_ == 0) return;
        const auto g = std::find_if(groups_.begin(), groups_.end(),
                                    [&](const SliceGroup& lg) { return lg.first == first; });
        if (g == groups_.end()) return;
        KResampleTimes kt;
        mixedSlices(st_.viewSpectrum, frame().Kr, g->k0, g->k1, st_.density,
                    shade_ && !halfDerivative_ ? &st_.dk : nullptr,
                    shade_ && halfDerivative_ ? &st_.dkHalf : nullptr, threads_, &kt);
        r_.stages.kInverseMs += kt.inverseMs;
        for (SliceSynthesizer<T>* s : synthesizers_) s->setFirstSlice(g->k0);
    }

    // The OpenCL twin of the slice batches and the warp (float only).
    void renderOnDevice(const ClassificationLut& lut, Image& image) {
        FourierDeviceFrame df;
        df.oriented = oriented_;  // OpenCL is refused for the spatial method before this
        df.orientedId = st_.volume->orientedId(r_.sw.perm);
        df.frame = &frame();
        df.lut = &lut;
        df.shading = opt_.shading;
        df.normalMatrix = normalMatrix(r_.sw.mPrime);
        df.ertThreshold = opt_.ertThreshold;
        df.warp = opt_.warp;
        df.width = view_.width;
        df.height = view_.height;
        df.control = control_;
        const double pre = r_.stages.preprocessMs, reindex = r_.stages.reindexMs;
        if constexpr (std::is_same_v<T, float>)
            image = r_.openCL(opt_.device).render(df, r_.inter, r_.stages);
        r_.stages.preprocessMs = pre;
        r_.stages.reindexMs = reindex;
    }

    // One slice source per batch slot: spectral (K-resampled mixed volumes, pruned inverse)
    // or spatial (separable filtering of the oriented volume).
    void makeSources() {
        const FourierFrame& fr = frame();
        const int B = batchSize(threads_);
        if (spatial_) {
            st_.density = spectral::Spectrum<T>();
            st_.dk = spectral::Spectrum<T>();
            for (int s = 0; s < B; ++s)
                sources_.push_back(std::make_unique<SpatialSliceSynthesizer<T>>(
                    fr, opt_.fourier.filter, st_.oriented.data(), shade_));
            return;
        }
        KResampleTimes kt;
        if (groupCount_ > 0) {  // storage for the largest group; enterGroup fills it
            groups_ = sliceGroups(fr, B, groupCount_);
            spectral::SpectrumShape shape = st_.viewSpectrum.shape;
            shape.n[2] = mostGroupSlices(groups_);
            const bool half = shade_ && halfDerivative_;
            keepOrRemake(st_.density, shape);
            if (shade_ && !half)
                keepOrRemake(st_.dk, shape);
            else
                st_.dk = spectral::Spectrum<T>();
            if (half)
                st_.dkHalf.resize(shape.storedLength(0), shape.n[1], shape.n[2]);
            else
                st_.dkHalf = HalfMixedVolume();
        } else {
            // The last frame's mixed volumes go before the new ones are made, unless they
            // have the new shape (then kResample writes over them): never both at once.
            const spectral::Dims3 mixed{fr.Pi, fr.Pj, fr.Kr};
            if (st_.density.shape.n != mixed) st_.density = spectral::Spectrum<T>();
            if (!shade_ || st_.dk.shape.n != mixed) st_.dk = spectral::Spectrum<T>();
            kResample(*oriented_, fr.Kr, false, st_.density, threads_, &kt);
            if (shade_)
                kResample(*oriented_, fr.Kr, true, st_.dk, threads_, &kt);
            else
                st_.dk = spectral::Spectrum<T>();
        }
        r_.stages.kPadMs = kt.padMs;
        r_.stages.kDeriveMs = kt.deriveMs;
        r_.stages.kInverseMs = kt.inverseMs;
        map_ = ZoomMap::make(fr);
        if (!st_.inverse || st_.inverse->Iz() != fr.Iz || st_.inverse->Jz() != fr.Jz ||
            st_.inverse->cols() != map_.cols)
            st_.inverse =
                std::make_unique<spectral::PrunedSliceInverse<T>>(fr.Iz, fr.Jz, map_.cols);
        const double scale = 1.0 / (double(fr.Kr) * double(fr.Pi) * double(fr.Pj));
        const bool half = shade_ && halfDerivative_;
        for (int s = 0; s < B; ++s) {
            auto synthesizer = std::make_unique<SliceSynthesizer<T>>(
                fr, map_, *st_.inverse, scale, st_.density.ptr(),
                shade_ && !half ? st_.dk.ptr() : nullptr, half ? &st_.dkHalf : nullptr);
            synthesizers_.push_back(synthesizer.get());
            sources_.push_back(std::move(synthesizer));
        }
    }

    // Pre-integrated classification: the table of the slab `length` (rebuilt when the transfer
    // function, as sampled in the frame's `lut`, its size or the integration changes).
    void prepareSlabTable(const ClassificationLut& lut, double length) {
        if (opt_.fourier.classify != FourierOptions::Classify::Preintegrated) return;
        const PreintegratedOptions& po = opt_.preintegrated;
        std::vector<float> key = lut.table();
        key.push_back(float(po.tableSize));
        key.push_back(float(int(po.integration)));
        key.push_back(float(length));
        if (key != r_.tableKey || r_.table.size != po.tableSize) {
            r_.table =
                buildPreintegrationTable(tf_, length, po.tableSize, po.integration, threads_);
            r_.tableKey = std::move(key);
        }
    }

    class Batches;
    void recordStages(const Batches& b);

    FrameFigures figures(int64_t samples) const {
        const FourierFrame& fr = frame();
        FrameFigures f;
        f.totalMs = r_.stages.frameMs;
        f.compositeMs = r_.stages.compositeMs;
        f.warpMs = r_.stages.warpMs;
        f.preprocessMs = r_.stages.preprocessMs;
        f.samples = samples;
        f.slices = int(fr.slices.size());
        f.interWidth = fr.W;
        f.interHeight = fr.H;
        f.sampleDistance = fr.sampleDistanceVoxels;
        f.zoom[0] = fr.zi;
        f.zoom[1] = fr.zj;
        return f;
    }

    FourierRenderer::Impl& r_;
    const TransferFunction& tf_;
    const View& view_;
    const RenderOptions& opt_;
    const RenderControl* control_;
    const int threads_;
    State<T>& st_;
    const bool spatial_, shade_;
    bool rebuild_ = false;
    int groupCount_ = 0;  // 0: the frame of fourier_volume.hpp
    bool halfDerivative_ = false;
    std::vector<SliceGroup> groups_;
    const spectral::Spectrum<T>* oriented_ = nullptr;
    std::vector<std::unique_ptr<SliceSource<T>>> sources_;
    std::vector<SliceSynthesizer<T>*> synthesizers_;  // the spectral sources among them
    ZoomMap map_;
};

// The slice batches of a CPU frame: per batch, every slot's slice synthesized (one slice per
// thread: density, the runs the transfer function may show, gradients where shaded), then
// the batch composited over intermediate-image rows (each thread owns whole rows, so the
// image does not depend on the thread count). Rows that early ray termination made opaque
// and rows the transfer function makes transparent skip the gradients or the whole row.
template <typename T>
class FourierFramePass<T>::Batches {
  public:
    Batches(FourierFramePass& pass, const ClassificationLut& lut, const HeadlightShader& shader)
        : p_(pass),
          fr_(pass.frame()),
          lut_(lut),
          shader_(shader),
          B_(batchSize(pass.threads_)),
          channels_(pass.shade_ ? 4 : 1),
          stride_(roundUp16(fr_.Iz)),
          channelSize_(fr_.Jz * stride_),
          terminate_(pass.opt_.ertThreshold < 1.0),
          slabs_(pass.opt_.fourier.classify == FourierOptions::Classify::Preintegrated),
          recordHits_(pass.r_.hitThreshold > 0 && pass.shade_),
          runs_(std::size_t(B_)),
          rowRuns_(std::size_t(B_ * fr_.Jz) * 2),
          masks_(std::size_t(B_), std::vector<uint8_t>(std::size_t(fr_.Iz) + 8)) {
        const int W = fr_.W, H = fr_.H;
        Image& inter = p_.r_.inter;
        if (inter.width() != W || inter.height() != H)
            inter = Image(W, H);
        else
            std::fill(inter.pixels().begin(), inter.pixels().end(), 0.0f);
        // Pre-integrated classification: slab (previous sample, this sample) of every ray; the
        // previous slice's value waits in an intermediate-image-sized buffer (NaN: none yet).
        if (slabs_) p_.st_.previous.assign(std::size_t(W) * std::size_t(H), std::nanf(""));
        p_.r_.hits.assign(recordHits_ ? std::size_t(W) * std::size_t(H) : 0, SurfaceHit());
        // Rows are written before use.
        p_.st_.store.resize(std::size_t(B_ * channels_ * channelSize_));
        std::vector<int32_t>& links = p_.st_.links;
        links.resize(terminate_ ? std::size_t(H) * std::size_t(W + 1) : 0);
        parallelFor(terminate_ ? H : 0, p_.threads_, 64, [&](int64_t v0, int64_t v1) {
            for (int64_t v = v0; v < v1; ++v)
                std::iota(links.begin() + v * (W + 1), links.begin() + (v + 1) * (W + 1), 0);
        });
    }

    void run() {
        const int n = int(fr_.slices.size());
        for (int b0 = 0; b0 < n; b0 += B_) {
            checkCancel(p_.control_);
            const int nb = std::min(B_, n - b0);
            p_.enterGroup(b0);
            Timer ts;
            // A cancel also stops the batch between its slices (a slice's inverse FFT at zoom 4
            // of a 256^3 volume takes tens of milliseconds; a whole batch several of them).
            parallelFor(nb, p_.threads_, 1, [&](int64_t s0, int64_t s1) {
                for (int64_t s = s0; s < s1 && !cancelRequested(p_.control_); ++s)
                    synthesize(int(s), fr_.slices[std::size_t(b0 + s)]);
            });
            slicesMs_ += ts.ms();
            checkCancel(p_.control_);
            Timer tc;
            parallelFor(fr_.H, p_.threads_, 4, [&](int64_t v0, int64_t v1) {
                int64_t local = 0;
                for (int64_t v = v0; v < v1; ++v) local += compositeRow(int(v), b0, nb);
                samples_ += local;
            });
            compositeMs_ += tc.ms();
            reportProgress(p_.control_, 0.98 * double(b0 + nb) / double(n));
        }
        checkCancel(p_.control_);
    }

    int64_t samples() const { return samples_.load(); }
    double slicesMs() const { return slicesMs_; }
    double compositeMs() const { return compositeMs_; }
    std::size_t storeSize() const { return p_.st_.store.size(); }

  private:
    T* out(int slot, int c) const {
        return p_.st_.store.data() + (slot * channels_ + c) * channelSize_;
    }

    // Slot `slot`'s slice: the density of the rows that can still show something, their runs
    // of samples the transfer function may show (runs_[slot], per row rowRuns_), gradients of
    // the rows with a run.
    void synthesize(int slot, const FourierSlice& sl) {
        SliceSource<T>& sy = *p_.sources_[std::size_t(slot)];
        std::vector<int32_t>& rr = runs_[std::size_t(slot)];
        int32_t* rowRun = &rowRuns_[std::size_t(slot * fr_.Jz) * 2];
        rr.clear();
        std::fill(rowRun, rowRun + 2 * fr_.Jz, 0);
        const int W = fr_.W;
        const int a = sl.i.t0 + sl.i.n, b = sl.i.t1 + sl.i.n;
        const std::vector<int32_t>& links = p_.st_.links;
        std::vector<int> rows;
        for (int t = sl.j.t0; t <= sl.j.t1 && a <= b; ++t) {
            const int v = t + sl.j.n;
            if (terminate_ && peekOpen(&links[std::size_t(v) * std::size_t(W + 1)], a) > b)
                continue;
            rows.push_back(t);
        }
        if (rows.empty()) return;
        sy.begin(sl);
        T* d0 = out(slot, 0);
        sy.density(rows, d0, stride_);
        // Runs of samples the transfer function may show; rows without one need neither
        // gradients nor compositing.
        std::vector<int> visible;
        uint8_t* mask = masks_[std::size_t(slot)].data();
        const T lo = T(lut_.visibleLo()), hi = T(lut_.visibleHi());
        for (int t : rows) {
            const T* r = d0 + t * stride_;
            const int i0 = sl.i.t0, i1 = sl.i.t1;
            if (slabs_)  // a slab may show where neither of its ends does: keep every sample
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
        if (!p_.shade_ || visible.empty()) return;
        sy.gradients(visible, out(slot, 1), out(slot, 2), out(slot, 3), stride_);
    }

    // Intermediate row v over the batch's slices b0 .. b0 + nb - 1, front to back; returns
    // the samples classified.
    int64_t compositeRow(int v, int b0, int nb) {
        const int W = fr_.W;
        const bool shade = p_.shade_, terminate = terminate_, slabs = slabs_;
        const bool recordHits = recordHits_;
        const float ert = float(p_.opt_.ertThreshold);
        const float hitAlpha = float(p_.r_.hitThreshold);
        const TableLookup tableLookup = p_.opt_.preintegrated.lookup;
        const PreintegrationTable& table = p_.r_.table;
        std::vector<float>& previous = p_.st_.previous;
        std::vector<SurfaceHit>& hits = p_.r_.hits;
        int64_t local = 0;
        float* row = p_.r_.inter.at(0, v);
        int32_t* next = terminate ? &p_.st_.links[std::size_t(v) * std::size_t(W + 1)] : nullptr;
        for (int s = 0; s < nb; ++s) {
            const FourierSlice& sl = fr_.slices[std::size_t(b0 + s)];
            const int t = v - sl.j.n;
            if (t < sl.j.t0 || t > sl.j.t1) continue;
            const int32_t* rowRun = &rowRuns_[std::size_t(s * fr_.Jz + t) * 2];
            if (rowRun[0] == rowRun[1]) continue;
            const T* d0 = out(s, 0) + t * stride_;
            const T* g0 = shade ? out(s, 1) + t * stride_ : nullptr;
            const T* g1 = shade ? out(s, 2) + t * stride_ : nullptr;
            const T* g2 = shade ? out(s, 3) + t * stride_ : nullptr;
            const int n = sl.i.n;
            const std::vector<int32_t>& rr = runs_[std::size_t(s)];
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
                        float& before = previous[std::size_t(v) * std::size_t(W) + std::size_t(u)];
                        const float sf = before;
                        before = sv;
                        if (std::isnan(sf)) continue;  // the ray's first sample
                        table.lookup(sf, sv, tableLookup, c);
                    } else {
                        lut_.lookup(sv, c);
                    }
                    if (c[3] <= 0) continue;
                    if (shade) {
                        const float g[3] = {float(g0[ti]), float(g1[ti]), float(g2[ti])};
                        if constexpr (std::is_same_v<T, float>)
                            shader_.shadeFloat(g, c);
                        else
                            shader_.shade(g, c);
                    }
                    const float tr = 1.0f - px[3];
                    const bool below = px[3] < hitAlpha;
                    for (int ch = 0; ch < 4; ++ch) px[ch] += tr * c[ch];
                    if (recordHits && below && px[3] >= hitAlpha) {
                        SurfaceHit& h = hits[std::size_t(v) * std::size_t(W) + std::size_t(u)];
                        h.k = float(sl.k);
                        h.gradient[0] = float(g0[ti]);
                        h.gradient[1] = float(g1[ti]);
                        h.gradient[2] = float(g2[ti]);
                    }
                    if (terminate && px[3] >= ert) next[u] = u + 1;
                }
            }
        }
        return local;
    }

    FourierFramePass& p_;
    const FourierFrame& fr_;
    const ClassificationLut& lut_;
    const HeadlightShader& shader_;
    const int B_, channels_;
    const int64_t stride_, channelSize_;
    const bool terminate_, slabs_, recordHits_;
    // Per slot and zoomed row t: the runs of samples the transfer function may show, as
    // [first, last] pairs in runs_[slot], entries rowRuns_[2 (slot Jz + t)] up to (excluding)
    // rowRuns_[2 (slot Jz + t) + 1]; opaque pixels are skipped while compositing.
    std::vector<std::vector<int32_t>> runs_;
    std::vector<int32_t> rowRuns_;
    std::vector<std::vector<uint8_t>> masks_;
    std::atomic<int64_t> samples_{0};
    double slicesMs_ = 0, compositeMs_ = 0;
};

template <typename T>
void FourierFramePass<T>::recordStages(const Batches& b) {
    FourierStageTimes& stages = r_.stages;
    const FourierFrame& fr = frame();
    SliceStageTimes sum;
    for (const auto& sy : sources_) sum.add(sy->times);
    stages.slicePadMs = sum.padMs;
    stages.phaseShiftMs = sum.phaseMs;
    stages.deriveMs = sum.deriveMs;
    stages.inverseFftMs = sum.inverseMs;
    stages.columnPasses = sum.columnPasses;
    stages.columnsPerPass = map_.cols;
    stages.rowTransforms = sum.rows;
    stages.slicesWallMs = b.slicesMs();
    stages.compositeMs = b.compositeMs();
    stages.slices = int64_t(fr.slices.size());
    stages.sliceCount = fr.Kr;
    stages.Iz = fr.Iz;
    stages.Jz = fr.Jz;
    stages.bytes = volumeBytes(st_) + b.storeSize() * sizeof(T);
    stages.sliceGroups = groupCount_;
    stages.halfDerivative = halfDerivative_ && shade_;
}

FourierRenderer::FourierRenderer(const VolumeView& volume, int threads)
    : impl_(std::make_unique<Impl>()) {
    impl_->dims = volume.dims();
    impl_->spacing = volume.spacing();
    impl_->source = StackSource::of(volume, threads);
}

FourierRenderer::~FourierRenderer() = default;

uint64_t FourierRenderer::memoryBytes() const {
    const Impl& m = *impl_;
    return m.source.bytes() + m.stages.bytes + m.inter.pixels().size() * sizeof(float);
}

void FourierRenderer::render(const TransferFunction& tf, const View& view,
                             const RenderOptions& options, Image& out, RenderStats* stats,
                             const RenderControl* control) {
    checkFourierBackend(options);
    if (options.fourier.doublePrecision)
        FourierFramePass<double>(*impl_, tf, view, options, control).run(out, stats);
    else
        FourierFramePass<float>(*impl_, tf, view, options, control).run(out, stats);
}

Image FourierRenderer::render(const TransferFunction& tf, const View& view,
                              const RenderOptions& options, RenderStats* stats) {
    Image out;
    render(tf, view, options, out, stats);
    return out;
}

uint64_t FourierRenderer::estimateBytes(const View& view, const RenderOptions& options) const {
    const FourierFrame fr = impl_->frameOf(view, options);
    return Impl::viewOrder(options) ? impl_->estimateViewOrder(fr, options, 1, false)
                                    : impl_->estimate(fr, options, false);
}

uint64_t FourierRenderer::estimateViewOrderBytes(const View& view, const RenderOptions& options,
                                                 int groups, bool halfDerivative) const {
    return impl_->estimateViewOrder(impl_->frameOf(view, options), options, groups, halfDerivative);
}

uint64_t FourierRenderer::frameBytes(const View& view, const RenderOptions& options) const {
    const FourierFrame fr = impl_->frameOf(view, options);
    const ShearWarp& sw = fr.sw;
    auto bytes = [&](auto tag) {
        using T = decltype(tag);
        const bool rebuild = impl_->rebuilds<T>(options);
        const uint64_t freed = impl_->heldForFrame<T>(options, sw.perm, rebuild),
                       freedViewOrder = impl_->heldVolumes<T>();
        const Impl::Plan p = impl_->plan(fr, options, !rebuild, 0, freed, freedViewOrder);
        const uint64_t credit = p.groups > 0 ? freedViewOrder : freed;  // held now and reused
        return p.bytes > credit ? p.bytes - credit : 0;
    };
    return options.fourier.doublePrecision ? bytes(double()) : bytes(float());
}

void FourierRenderer::checkFits(const View& view, const RenderOptions& options,
                                uint64_t extraBytes) const {
    const FourierFrame fr = impl_->frameOf(view, options);
    const ShearWarp& sw = fr.sw;
    auto check = [&](auto tag) {
        using T = decltype(tag);
        const bool rebuild = impl_->rebuilds<T>(options);
        impl_->checkFits(view, sw, fr, options, !rebuild, extraBytes,
                         impl_->heldForFrame<T>(options, sw.perm, rebuild),
                         impl_->heldVolumes<T>());
    };
    if (options.fourier.doublePrecision)
        check(double());
    else
        check(float());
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
