// The Fourier-domain shear-warp on OpenCL: uploads, K resampling (spectral_opencl + clFFT),
// batched slice synthesis, clFFT C2R and compositing (kernels/fourier.cl), the warp
// (kernels/warp.cl with the zoom compensation), read-back.
//
// Batches: every batch runs one clFFT 2D C2R of kTransforms transforms of Iz x Jz (one per
// slice without shading, four per slice with it), so one plan serves shading on and off and
// the last, partial batch (its unused slots are zero spectra). Stage times are wall times
// with the queue finished at each stage boundary (a handful of waits per batch).
#include "render/fourier/fourier_opencl.hpp"

#include <algorithm>
#include <array>
#include <complex>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "classify/shading.hpp"
#include "fsw/error.hpp"
#include "opencl/kernels.hpp"
#include "opencl/runtime.hpp"
#include "render/common/render_control.hpp"
#include "render/common/render_opencl.hpp"
#include "render/fourier/fourier_slices.hpp"
#include "spectral/clfft_plans.hpp"
#include "spectral/factors.hpp"
#include "spectral/spectral_opencl.hpp"
#include "util/timer.hpp"

namespace fsw {

namespace {

// Transforms per batched C2R: 32 slices without shading, 8 with (4 channels each).
constexpr int kTransforms = 32;

// The slice record of kernels/fourier.cl (FourierSliceInfo).
struct SliceInfo {
    cl_int index, ni, nj, ti0, ti1, tj0, tj1, pad;
};
static_assert(sizeof(SliceInfo) == 32, "SliceInfo must match FourierSliceInfo in fourier.cl");

cl_int toInt(int64_t v, const char* what) {
    if (v < 0 || v > std::numeric_limits<cl_int>::max())
        throw Error(std::string("fourier OpenCL renderer: ") + what + " " + std::to_string(v) +
                    " does not fit the kernels' int");
    return cl_int(v);
}

// A device buffer that grows on demand (contents not kept when it grows).
struct DeviceBuffer {
    cl::Buffer buf;
    std::size_t capacity = 0;

    const cl::Buffer& ensure(opencl::DeviceContext& ctx, std::size_t bytes) {
        if (capacity == 0 || bytes > capacity) {
            buf = cl::Buffer();  // release the old one first
            capacity = 0;
            buf = ctx.buffer(std::max<std::size_t>(bytes, 16));
            capacity = std::max<std::size_t>(bytes, 16);
        }
        return buf;
    }
    template <typename V>
    const cl::Buffer& upload(opencl::DeviceContext& ctx, const std::vector<V>& v) {
        ensure(ctx, v.size() * sizeof(V));
        ctx.write(buf, v.size() * sizeof(V), v.data());
        return buf;
    }
};

}  // namespace

struct FourierOpenCL::State {
    opencl::DeviceContext& ctx;
    bool fp64;
    cl::Kernel synthesize, composite, warp;
    std::size_t lx = 16, ly = 8;  // fixed local size (PoCL compiles one per size)

    // The oriented spectrum on the device and its FourierVolume::orientedId (0: none).
    DeviceBuffer spectrum;
    uint64_t specId = 0;
    spectral::SpectrumShape specShape;
    uint64_t generation = 0;  // counts uploads

    // K resampling: the padded spectrum and the mixed-domain volumes, kept while the
    // spectrum and Kr stay the same.
    DeviceBuffer padded, mixed, mixedDk, kRamp;
    uint64_t mixedGeneration = 0;
    int64_t mixedKr = 0;
    bool haveMixed = false, haveDk = false;

    // Per frame tables, per batch buffers, the image.
    DeviceBuffer sliceInfo, phI, phJ, rowSrc, rowW, rampJ, colW, rampI;
    DeviceBuffer spectra, reals, inter, out;
    cl::Buffer lut, shade;
    std::vector<float> lutHost;

    explicit State(int device) : ctx(opencl::deviceContext(device)), fp64(useFp64(ctx.info())) {
        const opencl::BuildOptions o = rendererBuildOptions(fp64);
        const cl::Program prog = ctx.program("fourier.cl", opencl::programSource("fourier"), o);
        synthesize = ctx.kernel(prog, "synthesize");
        composite = ctx.kernel(prog, "composite");
        const cl::Program warpProgram = ctx.program("warp.cl", opencl::programSource("warp"), o);
        warp = ctx.kernel(warpProgram, "warp");
        fitLocalSize(ctx, {&synthesize, &composite, &warp}, lx, ly);
        lut = ctx.buffer(sizeof(float) * 4 * ClassificationLut::kEntries, CL_MEM_READ_ONLY);
        shade =
            ctx.buffer((fp64 ? sizeof(double) : sizeof(float)) * kShadeParams, CL_MEM_READ_ONLY);
    }

    uint64_t bytes() const {
        uint64_t b = 0;
        for (const DeviceBuffer* d :
             {&spectrum, &padded, &mixed, &mixedDk, &kRamp, &sliceInfo, &phI, &phJ, &rowSrc, &rowW,
              &rampJ, &colW, &rampI, &spectra, &reals, &inter, &out})
            b += d->capacity;
        return b + sizeof(float) * 4 * ClassificationLut::kEntries +
               (fp64 ? sizeof(double) : sizeof(float)) * kShadeParams;
    }

    // Uploads the oriented spectrum unless the device copy is this one (the same id).
    void ensureSpectrum(const spectral::Spectrum<float>& S, uint64_t id) {
        if (id != 0 && id == specId) return;
        specId = 0;
        const std::size_t b = S.data.size() * sizeof(std::complex<float>);
        spectrum.ensure(ctx, b);
        ctx.write(spectrum.buf, b, S.ptr());
        specShape = S.shape;
        specId = id;
        ++generation;
        haveMixed = haveDk = false;
    }

    // One mixed-domain volume (fourier_volume.cpp's kResample): zero padding or cropping
    // along k from Pk to Kr, the k-derivative ramp, the inverse C2C along k.
    void kResample(const FourierFrame& fr, bool derivative, const cl::Buffer& dst,
                   FourierStageTimes& st) {
        const spectral::SpectrumShape outShape = specShape.withLength(2, fr.Kr);
        const int64_t Pk = specShape.n[2];
        const std::size_t bytes = std::size_t(outShape.storedSize()) * sizeof(cl_float2);
        Timer t;
        const cl::Buffer& pad = padded.ensure(ctx, bytes);
        if (fr.Kr >= Pk)
            spectral::ocl::zeroPad(ctx, spectrum.buf, specShape, 2, fr.Kr, pad);
        else
            spectral::ocl::crop(ctx, spectrum.buf, specShape, 2, fr.Kr, pad);
        ctx.finish();
        st.kPadMs += t.ms();
        if (derivative) {
            t.reset();
            std::vector<std::complex<float>> ramp = spectral::derivativeFactors<float>(fr.Kr, Pk);
            if (Pk % 2 == 0 && fr.Kr > Pk) {  // the split halves of the original Nyquist bin
                ramp[std::size_t(Pk / 2)] = 0;
                ramp[std::size_t(fr.Kr - Pk / 2)] = 0;
            }
            kRamp.upload(ctx, ramp);
            spectral::ocl::multiplyAlongAxis(ctx, pad, outShape, 2, kRamp.buf);
            ctx.finish();
            st.kDeriveMs += t.ms();
        }
        t.reset();
        spectral::FftDesc d;
        d.kind = spectral::FftKind::Backward;
        d.precision = spectral::Precision::Float;
        d.dims = outShape.stored();
        d.axes = 4;
        spectral::ocl::clfftExecute(ctx, d, pad, dst);
        ctx.finish();
        st.kInverseMs += t.ms();
    }

    void ensureMixed(const FourierFrame& fr, bool shade, FourierStageTimes& st) {
        if (!haveMixed || mixedGeneration != generation || mixedKr != fr.Kr) {
            haveMixed = haveDk = false;
            const std::size_t bytes =
                std::size_t(specShape.withLength(2, fr.Kr).storedSize()) * sizeof(cl_float2);
            kResample(fr, false, mixed.ensure(ctx, bytes), st);
            mixedGeneration = generation;
            mixedKr = fr.Kr;
            haveMixed = true;
        }
        if (shade && !haveDk) {
            const std::size_t bytes =
                std::size_t(specShape.withLength(2, fr.Kr).storedSize()) * sizeof(cl_float2);
            kResample(fr, true, mixedDk.ensure(ctx, bytes), st);
            haveDk = true;
        }
    }

    // The frame-constant bin maps (ZoomMap, per zoomed row and column) and the per-slice
    // placement and phase factors, as the CPU's SliceSynthesizer computes them.
    void uploadTables(const FourierFrame& fr) {
        const ZoomMap map = ZoomMap::make(fr);
        const double scale = 1.0 / (double(fr.Kr) * double(fr.Pi) * double(fr.Pj));
        const std::size_t Jz = std::size_t(fr.Jz), cols = std::size_t(map.cols);
        std::vector<cl_int> src(Jz, -1);
        std::vector<float> w(Jz, 0.0f), rj(Jz, 0.0f), cw(cols), ri(cols);
        for (std::size_t t = 0; t < map.rows.size(); ++t) {
            const ZoomMap::Target& r = map.rows[t];
            src[std::size_t(r.dst)] = cl_int(r.src);
            w[std::size_t(r.dst)] = float(r.weight * scale);
            rj[std::size_t(r.dst)] = float(map.rampJ[t]);
        }
        for (std::size_t c = 0; c < cols; ++c) {
            cw[c] = float(map.colWeight[c]);
            ri[c] = float(map.rampI[c]);
        }
        rowSrc.upload(ctx, src);
        rowW.upload(ctx, w);
        rampJ.upload(ctx, rj);
        colW.upload(ctx, cw);
        rampI.upload(ctx, ri);

        const std::size_t n = fr.slices.size();
        std::vector<SliceInfo> info(std::max<std::size_t>(n, 1));
        std::vector<std::complex<float>> pi(std::max<std::size_t>(n * cols, 1)),
            pj(std::max<std::size_t>(n * Jz, 1));
        for (std::size_t s = 0; s < n; ++s) {
            const FourierSlice& sl = fr.slices[s];
            info[s] = {sl.index, sl.i.n, sl.j.n, sl.i.t0, sl.i.t1, sl.j.t0, sl.j.t1, 0};
            for (std::size_t c = 0; c < cols; ++c)
                pi[s * cols + c] =
                    std::complex<float>(spectral::phaseShiftFactor(int64_t(c), fr.Iz, sl.i.f));
            for (std::size_t r = 0; r < Jz; ++r)
                if (src[r] >= 0)
                    pj[s * Jz + r] =
                        std::complex<float>(spectral::phaseShiftFactor(int64_t(r), fr.Jz, sl.j.f));
        }
        sliceInfo.upload(ctx, info);
        phI.upload(ctx, pi);
        phJ.upload(ctx, pj);
    }

    template <typename Real>
    void uploadShading(const Shading& s, const Mat4& nm) {
        writeShading<Real>(ctx, shade, s, nm);
    }

    template <typename Real>
    void setWarpArgs(int W, int H, int width, int height, const std::array<double, 6>& A,
                     int catmull) {
        fsw::setWarpArgs<Real>(ctx, warp, inter.buf, W, H, out.buf, width, height, A, catmull);
    }
};

FourierOpenCL::FourierOpenCL(int device) : s_(std::make_unique<State>(device)), device_(device) {}
FourierOpenCL::~FourierOpenCL() = default;

int FourierOpenCL::device() const {
    return device_;
}

Image FourierOpenCL::render(const FourierDeviceFrame& df, Image& interImage,
                            FourierStageTimes& stages) {
    if (!df.oriented || !df.frame || !df.lut)
        throw Error("fourier OpenCL renderer: incomplete frame (spectrum, geometry or LUT)");
    State& st = *s_;
    opencl::DeviceContext& ctx = st.ctx;
    const FourierFrame& fr = *df.frame;
    const spectral::Spectrum<float>& S = *df.oriented;
    spectral::SpectrumShape want;
    want.n = {fr.Pi, fr.Pj, fr.Pk};
    want.layout = spectral::Layout::Half;
    if (S.shape != want || S.data.size() != std::size_t(want.storedSize()))
        throw Error("fourier OpenCL renderer: the oriented spectrum is not the frame's " +
                    std::to_string(fr.Pi) + "x" + std::to_string(fr.Pj) + "x" +
                    std::to_string(fr.Pk) + " half spectrum");
    const bool shade = df.shading.enabled;
    const int channels = shade ? 4 : 1;
    const int slots = kTransforms / channels;
    const int W = fr.W, H = fr.H;
    const cl_int cols = toInt(fr.Pi / 2 + 1, "columns"), halfIz = toInt(fr.Iz / 2 + 1, "Iz/2+1");
    const cl_int Iz = toInt(fr.Iz, "Iz"), Jz = toInt(fr.Jz, "Jz"), Pj = toInt(fr.Pj, "Pj");
    toInt(int64_t(kTransforms) * fr.Jz, "batch rows");
    {
        // The buffers this frame needs (the largest ones), against the device's memory.
        const uint64_t c = sizeof(cl_float2);
        const uint64_t mixedBins = uint64_t(cols) * uint64_t(fr.Pj) * uint64_t(fr.Kr);
        const uint64_t need =
            uint64_t(S.data.size()) * c + mixedBins * c * (shade ? 3 : 2) +
            uint64_t(kTransforms) * uint64_t(fr.Jz) * (uint64_t(halfIz) * c + uint64_t(Iz) * 4) +
            (uint64_t(W) * uint64_t(H) + uint64_t(df.width) * uint64_t(df.height)) * 16;
        const uint64_t have = ctx.info().globalMemBytes;
        if (have > 0 && need > have)
            throw InputError("fourier render on OpenCL device '" + ctx.name() + "': needs " +
                             std::to_string(need >> 20) + " MiB of device memory, the device has " +
                             std::to_string(have >> 20) + " MiB (" + std::to_string(fr.Kr) +
                             " slices of " + std::to_string(fr.Iz) + "x" + std::to_string(fr.Jz) +
                             "; try a larger fourier step or a smaller zoom)");
    }

    // Spectrum, K resampling, tables, LUT, shading.
    st.ensureSpectrum(S, df.orientedId);
    st.ensureMixed(fr, shade, stages);
    st.uploadTables(fr);
    if (df.lut->table() != st.lutHost) {
        ctx.write(st.lut, df.lut->table().size() * sizeof(float), df.lut->table().data());
        st.lutHost = df.lut->table();
    }
    if (shade)
        st.fp64 ? st.uploadShading<cl_double>(df.shading, df.normalMatrix)
                : st.uploadShading<cl_float>(df.shading, df.normalMatrix);
    const std::size_t interBytes = std::size_t(W) * std::size_t(H) * 4 * sizeof(float);
    st.inter.ensure(ctx, interBytes);
    ctx.fill(st.inter.buf, interBytes);
    const std::size_t plane = std::size_t(fr.Jz);
    const cl::Buffer& spectra =
        st.spectra.ensure(ctx, plane * std::size_t(halfIz) * kTransforms * sizeof(cl_float2));
    const cl::Buffer& reals =
        st.reals.ensure(ctx, plane * std::size_t(Iz) * kTransforms * sizeof(float));
    const cl::Buffer& dkVolume = shade ? st.mixedDk.buf : st.mixed.buf;

    spectral::FftDesc c2r;
    c2r.kind = spectral::FftKind::C2R;
    c2r.precision = spectral::Precision::Float;
    c2r.dims = {fr.Iz, fr.Jz, kTransforms};
    c2r.axes = 3;
    const bool terminate = df.ertThreshold < 1.0;
    const int n = int(fr.slices.size());
    double synthMs = 0, fftMs = 0, compMs = 0;
    for (int b0 = 0; b0 < n; b0 += slots) {
        checkCancel(df.control);
        const int nb = std::min(slots, n - b0);
        Timer t;
        ctx.setArgs(st.synthesize, "synthesize", st.mixed.buf, dkVolume, st.sliceInfo.buf,
                    st.phI.buf, st.phJ.buf, st.rowSrc.buf, st.rowW.buf, st.rampJ.buf, st.colW.buf,
                    st.rampI.buf, spectra, cols, halfIz, Jz, Pj, cl_int(b0), cl_int(nb),
                    cl_int(slots), cl_int(channels));
        ctx.run2d(st.synthesize, "synthesize", std::size_t(halfIz), plane * std::size_t(slots),
                  st.lx, st.ly);
        ctx.finish();
        synthMs += t.ms();
        t.reset();
        spectral::ocl::clfftExecute(ctx, c2r, spectra, reals);
        ctx.finish();
        fftMs += t.ms();
        t.reset();
        ctx.setArgs(st.composite, "composite", reals, st.sliceInfo.buf, st.lut, st.shade,
                    st.inter.buf, cl_int(W), cl_int(H), Iz, Jz, cl_int(b0), cl_int(nb),
                    cl_int(channels), cl_int(terminate ? 1 : 0), cl_float(df.ertThreshold));
        ctx.run2d(st.composite, "composite", std::size_t(W), std::size_t(H), st.lx, st.ly);
        ctx.finish();
        compMs += t.ms();
        reportProgress(df.control, 0.98 * double(b0 + nb) / double(n));
    }
    checkCancel(df.control);
    Timer tr;
    interImage = Image(W, H);
    ctx.read(st.inter.buf, interBytes, interImage.pixels().data());
    compMs += tr.ms();

    Timer tw;
    const std::array<double, 6> A0 = fr.sw.inverseWarpAffine();
    // warpImage's zoom compensation: (u', v') = (zi u, zj v).
    const std::array<double, 6> A = {A0[0] * fr.zi, A0[1] * fr.zi, A0[2] * fr.zj,
                                     A0[3] * fr.zj, A0[4] * fr.zi, A0[5] * fr.zj};
    const std::size_t outBytes = std::size_t(df.width) * std::size_t(df.height) * 4 * sizeof(float);
    st.out.ensure(ctx, outBytes);
    const int catmull = df.warp == WarpFilter::CatmullRom ? 1 : 0;
    st.fp64 ? st.setWarpArgs<cl_double>(W, H, df.width, df.height, A, catmull)
            : st.setWarpArgs<cl_float>(W, H, df.width, df.height, A, catmull);
    ctx.run2d(st.warp, "warp", std::size_t(df.width), std::size_t(df.height), st.lx, st.ly);
    Image result(df.width, df.height);
    ctx.read(st.out.buf, outBytes, result.pixels().data());

    stages.slicePadMs = synthMs;  // zero padding, phase shift and derivatives in one kernel
    stages.phaseShiftMs = 0;
    stages.deriveMs = 0;
    stages.inverseFftMs = fftMs;
    stages.slicesWallMs = synthMs + fftMs;
    stages.compositeMs = compMs;
    stages.warpMs = tw.ms();
    stages.slices = n;
    stages.sliceCount = fr.Kr;
    stages.Iz = fr.Iz;
    stages.Jz = fr.Jz;
    stages.columnPasses = 0;  // full 2D transforms, not the CPU's pruned passes
    stages.columnsPerPass = 0;
    stages.rowTransforms = 0;
    stages.bytes = st.bytes();
    return result;
}

}  // namespace fsw
