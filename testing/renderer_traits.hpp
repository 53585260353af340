// The CPU-against-OpenCL comparison of a renderer, written once for the test suite
// (tests/support/backend_compare.hpp holds the checks against these figures) and for fsw-bench
// backends (which times it): per renderer its traits (name, method, how closely its two
// backends must agree, what else they must agree on, what it records of a frame), and the
// routine that renders one frame on both backends and measures the difference of the
// intermediate and the final images; the image and table measures the tests check. No
// GoogleTest here: the benchmark includes it too.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "fsw/backend.hpp"
#include "fsw/image.hpp"
#include "fsw/preintegration.hpp"
#include "fsw/render.hpp"
#include "fsw/transfer_function.hpp"
#include "fsw/view.hpp"
#include "render/classic/classic_renderer.hpp"
#include "render/fourier/fourier_renderer.hpp"
#include "render/preintegrated/preintegrated_renderer.hpp"
#include "util/timer.hpp"

namespace fsw::test {

// How closely the two backends' images must agree (premultiplied RGBA in [0, 1]).
struct BackendTolerance {
    double maxError;  // the largest |CPU - OpenCL| of any channel of any pixel
    double rmse;      // over all channels; 0: no bound
};

// The classic and pre-integrated kernels repeat the CPU's arithmetic operation for operation
// (no FMA contraction): the images agree to float rounding.
constexpr BackendTolerance kSliceBackendTolerance{1e-4, 0};

// Nothing recorded of a frame beyond its images and RenderStats.
struct NoFrameRecord {};

template <typename Renderer>
struct RendererTraits;

template <>
struct RendererTraits<ClassicRenderer> {
    static constexpr const char* name = "classic";
    static constexpr Method method = Method::Classic;
    static constexpr BackendTolerance tolerance = kSliceBackendTolerance;
    // The slice renderers report their intermediate image's size in RenderStats, and without
    // empty-space skipping the CPU classifies exactly the samples the device does.
    static constexpr bool sliceStats = true;
    using FrameRecord = NoFrameRecord;
    static FrameRecord record(const ClassicRenderer&) { return {}; }
};

template <>
struct RendererTraits<PreintegratedRenderer> {
    static constexpr const char* name = "preintegrated";
    static constexpr Method method = Method::Preintegrated;
    static constexpr BackendTolerance tolerance = kSliceBackendTolerance;
    static constexpr bool sliceStats = true;
    using FrameRecord = NoFrameRecord;
    static FrameRecord record(const PreintegratedRenderer&) { return {}; }
};

template <>
struct RendererTraits<FourierRenderer> {
    static constexpr const char* name = "fourier";
    static constexpr Method method = Method::Fourier;
    // The kernels repeat the CPU's per-bin arithmetic (float), so the images differ by clFFT
    // vs FFTW rounding only (K resampling and the slice C2R transforms). Measured on PoCL 3.1
    // (CPU device) over a dozen runs (the CPU's FFTW_MEASURE plans vary their rounding from run
    // to run): Gaussian blobs max 1.8e-7, rmse 1e-8; Marschner-Lobb iso-surfaces (steep
    // transfer functions amplify the FFT rounding) max 3.6e-5, rmse 1.8e-6. Bounds about 4x the
    // worst measured.
    static constexpr BackendTolerance tolerance{1.5e-4, 6e-6};
    static constexpr bool sliceStats = false;
    // The frame's stages: slice size, slice count, times, bytes held.
    using FrameRecord = FourierStageTimes;
    static FrameRecord record(const FourierRenderer& r) { return r.lastStages(); }
};

// The difference of two images.
struct ImageDifference {
    bool sameSize = true;
    std::array<double, 4> channelMax{0, 0, 0, 0};  // the largest |a - b| per channel
    double maxError = 0;                           // the largest of those
    double rmse = 0;                               // over all channels
};

// 1e30 for every figure when the sizes differ.
inline ImageDifference imageDifference(const Image& a, const Image& b) {
    ImageDifference d;
    if (a.width() != b.width() || a.height() != b.height()) {
        d.sameSize = false;
        d.channelMax = {1e30, 1e30, 1e30, 1e30};
        d.maxError = d.rmse = 1e30;
        return d;
    }
    const std::vector<float>& pa = a.pixels();
    const std::vector<float>& pb = b.pixels();
    double sum = 0;
    for (std::size_t i = 0; i < pa.size(); ++i) {
        const double e = double(pa[i]) - double(pb[i]);
        sum += e * e;
        d.channelMax[i % 4] = std::max(d.channelMax[i % 4], std::abs(e));
    }
    d.maxError = *std::max_element(d.channelMax.begin(), d.channelMax.end());
    d.rmse = pa.empty() ? 0.0 : std::sqrt(sum / double(pa.size()));
    return d;
}

// The largest |a - b| of any channel of any pixel (1e30 for images of different sizes).
inline double maxAbsDiff(const Image& a, const Image& b) {
    return imageDifference(a, b).maxError;
}

inline double imageSum(const Image& img) {
    double s = 0;
    for (float v : img.pixels()) s += v;
    return s;
}

// The largest |a - b| over two pre-integration tables' entries (1e30 for different sizes).
inline double tableDifference(const PreintegrationTable& a, const PreintegrationTable& b) {
    if (a.rgba.size() != b.rgba.size()) return 1e30;
    double m = 0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i)
        m = std::max(m, double(std::fabs(a.rgba[i] - b.rgba[i])));
    return m;
}

// One backend's frame.
template <typename Renderer>
struct BackendFrame {
    Image image, intermediate;
    RenderStats stats;
    typename RendererTraits<Renderer>::FrameRecord record{};
    double ms = 0;  // the render call's wall time
};

template <typename Renderer>
struct BackendComparison {
    BackendFrame<Renderer> cpu, opencl;
    int principalAxis = -1;               // the OpenCL frame's
    ImageDifference intermediate, image;  // CPU against OpenCL
    double maxError() const { return std::max(intermediate.maxError, image.maxError); }
};

// Renders `view` with `options` on the CPU with `cpu`, then on OpenCL (options.device) with
// `opencl`, and measures the differences. `cpu` and `opencl` may be one renderer (the tests:
// shared stacks, tables and spectra) or two (the benchmark: each backend its own caches).
template <typename Renderer>
BackendComparison<Renderer> renderOnBothBackends(Renderer& cpu, Renderer& opencl,
                                                 const TransferFunction& tf, const View& view,
                                                 const RenderOptions& options) {
    BackendComparison<Renderer> c;
    auto frame = [&](Renderer& r, Backend backend, BackendFrame<Renderer>& f) {
        RenderOptions o = options;
        o.backend = backend;
        Timer t;
        f.image = r.render(tf, view, o, &f.stats);
        f.ms = t.ms();
        f.intermediate = r.intermediate();
        f.record = RendererTraits<Renderer>::record(r);
    };
    frame(cpu, Backend::Cpu, c.cpu);
    frame(opencl, Backend::OpenCL, c.opencl);
    c.principalAxis = opencl.lastFactorization().principalAxis;
    c.intermediate = imageDifference(c.cpu.intermediate, c.opencl.intermediate);
    c.image = imageDifference(c.cpu.image, c.opencl.image);
    return c;
}

}  // namespace fsw::test
