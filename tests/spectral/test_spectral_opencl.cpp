// The OpenCL twins of the spectral operations (kernels/spectral.cl, host/spectral/
// spectral_opencl.hpp) against the CPU's float path on random spectra, both layouts, odd and
// even lengths, every axis; and clFFT (host/spectral/clfft_plans.hpp) against FFTW on the same
// data. The kernels repeat the CPU's float arithmetic (no FMA contraction): tolerance 1e-6
// relative max error (in practice 0). clFFT vs FFTW: 2e-5. Skips (with a message) when the
// ICD loader finds no OpenCL device in this process.
#include <gtest/gtest.h>

#include <algorithm>
#include <complex>
#include <cstdio>
#include <string>
#include <vector>

#include "fsw/error.hpp"
#include "research/spectral_problems.hpp"
#include "spectral/clfft_plans.hpp"
#include "spectral/factors.hpp"
#include "spectral/resize.hpp"
#include "spectral/spectral_opencl.hpp"
#include "support/opencl_test.hpp"

using namespace fsw;
using namespace fsw::spectral;

namespace {

constexpr double kKernelTolerance = 1e-6;
constexpr double kFftTolerance = 2e-5;

double diff(const Spectrum<float>& a, const Spectrum<float>& b) {
    if (a.shape != b.shape || a.data.size() != b.data.size()) return 1e30;
    return relativeMaxError(a.ptr(), b.ptr(), int64_t(a.data.size()));
}

// The device's result against the CPU's: the relative max error within kKernelTolerance.
// Raises `worst` to it.
::testing::AssertionResult kernelMatches(const Spectrum<float>& gpu, const Spectrum<float>& cpu,
                                         double& worst) {
    const double d = diff(gpu, cpu);
    worst = std::max(worst, d);
    if (d <= kKernelTolerance) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "relative max error " << d << " > " << kKernelTolerance;
}

const char* layoutName(Layout l) {
    return l == Layout::Half ? "half" : "full";
}

std::string label(const SpectrumShape& s, int axis) {
    return std::string(layoutName(s.layout)) + " {" + std::to_string(s.n[0]) + "," +
           std::to_string(s.n[1]) + "," + std::to_string(s.n[2]) + "} axis " + std::to_string(axis);
}

// Small 3D shapes with odd and even lengths on every axis.
std::vector<SpectrumShape> shapes() {
    std::vector<SpectrumShape> out;
    for (Layout l : {Layout::Full, Layout::Half})
        for (Dims3 n : {Dims3{6, 5, 4}, Dims3{7, 8, 3}}) out.push_back(SpectrumShape{n, l});
    return out;
}

class SpectralOpenCL : public test::OpenCLBackendTest {};

class ClFFT : public SpectralOpenCL {};

TEST_F(SpectralOpenCL, ZeroPadMatchesCpu) {
    double worst = 0;
    uint64_t seed = 1;
    for (const SpectrumShape& s : shapes())
        for (int axis = 0; axis < 3; ++axis) {
            const Spectrum<float> in = randomSpectrum<float>(s, seed++);
            const int64_t n = s.n[axis];
            for (int64_t m : {n, n + 1, n + 2, 2 * n + 1}) {
                const Spectrum<float> cpu = zeroPad(in, axis, m);
                const Spectrum<float> gpu = ocl::zeroPad(0, in, axis, m);
                EXPECT_TRUE(kernelMatches(gpu, cpu, worst)) << label(s, axis) << " -> " << m;
            }
        }
    std::printf("zero_pad: max relative error %.3g\n", worst);
}

TEST_F(SpectralOpenCL, CropMatchesCpu) {
    double worst = 0;
    uint64_t seed = 100;
    for (const SpectrumShape& s0 : shapes())
        for (int axis = 0; axis < 3; ++axis) {
            // Crop from a padded spectrum (and from the raw one) to odd and even lengths.
            const SpectrumShape s = s0.withLength(axis, s0.n[axis] + 3);
            const Spectrum<float> in = randomSpectrum<float>(s, seed++);
            const int64_t n = s.n[axis];
            for (int64_t m : {n, n - 1, n - 2, int64_t(2), int64_t(1)}) {
                const Spectrum<float> cpu = crop(in, axis, m);
                const Spectrum<float> gpu = ocl::crop(0, in, axis, m);
                EXPECT_TRUE(kernelMatches(gpu, cpu, worst)) << label(s, axis) << " -> " << m;
            }
        }
    std::printf("crop: max relative error %.3g\n", worst);
}

TEST_F(SpectralOpenCL, MultiplyAlongAxisMatchesCpu) {
    double worst = 0;
    uint64_t seed = 200;
    for (const SpectrumShape& s : shapes())
        for (int axis = 0; axis < 3; ++axis) {
            const Spectrum<float> in = randomSpectrum<float>(s, seed++);
            Spectrum<float> cpu = in, gpu = in;
            phaseShift(cpu, axis, 0.37);
            ocl::phaseShift(0, gpu, axis, 0.37);
            EXPECT_TRUE(kernelMatches(gpu, cpu, worst)) << "phaseShift " << label(s, axis);

            cpu = in;
            gpu = in;
            derivative(cpu, axis, s.n[axis] - 1);
            ocl::derivative(0, gpu, axis, s.n[axis] - 1);
            EXPECT_TRUE(kernelMatches(gpu, cpu, worst)) << "derivative " << label(s, axis);
        }
    std::printf("multiply_along_axis: max relative error %.3g\n", worst);
}

TEST_F(SpectralOpenCL, MultiplyRealAlongAxisMatchesCpu) {
    double worst = 0;
    uint64_t seed = 300;
    for (const SpectrumShape& s : shapes())
        for (int axis = 0; axis < 3; ++axis)
            for (Window w : {Window::Bartlett, Window::Hann, Window::Hamming}) {
                const Spectrum<float> in = randomSpectrum<float>(s, seed++);
                Spectrum<float> cpu = in, gpu = in;
                applyWindow(cpu, axis, w);
                ocl::applyWindow(0, gpu, axis, w);
                EXPECT_TRUE(kernelMatches(gpu, cpu, worst))
                    << "window " << int(w) << " " << label(s, axis);
            }
    std::printf("multiply_real_along_axis: max relative error %.3g\n", worst);
}

TEST_F(SpectralOpenCL, MultiplySlicesMatchesCpu) {
    double worst = 0;
    uint64_t seed = 400;
    for (const SpectrumShape& s : shapes()) {
        const Spectrum<float> in = randomSpectrum<float>(s, seed++);
        const auto f0 = phaseShiftFactors<float>(s.n[0], 0.25, s.axisLayout(0));
        const auto f1 = derivativeFactors<float>(s.n[1], s.n[1], s.axisLayout(1));
        const auto f2d = outerProduct(f0, f1);
        Spectrum<float> cpu = in, gpu = in;
        multiplySlices(cpu.ptr(), cpu.shape, f2d.data());
        ocl::multiplySlices(0, gpu, f2d);
        EXPECT_TRUE(kernelMatches(gpu, cpu, worst)) << label(s, 0);
    }
    std::printf("multiply_slices: max relative error %.3g\n", worst);
}

TEST_F(SpectralOpenCL, HermitianFixupMatchesCpu) {
    double worst = 0;
    uint64_t seed = 500;
    for (const SpectrumShape& s : shapes()) {
        // Random (not Hermitian) data.
        Spectrum<float> cpu(s);
        const AlignedVector<float> r = randomField<float>({2 * s.storedSize(), 1, 1}, seed++);
        for (std::size_t i = 0; i < cpu.data.size(); ++i) cpu.data[i] = {r[2 * i], r[2 * i + 1]};
        Spectrum<float> gpu = cpu;
        enforceHermitian(cpu);
        ocl::enforceHermitian(0, gpu);
        EXPECT_TRUE(kernelMatches(gpu, cpu, worst)) << label(s, 0);
        EXPECT_LE(hermitianError(gpu), 1e-7) << label(s, 0);
    }
    std::printf("hermitian_fixup: max relative error %.3g\n", worst);
}

TEST_F(SpectralOpenCL, RejectsBadArguments) {
    const Spectrum<float> in = randomSpectrum<float>(SpectrumShape{{6, 5, 4}, Layout::Full}, 7);
    EXPECT_THROW(ocl::zeroPad(0, in, 0, 5), std::invalid_argument);
    EXPECT_THROW(ocl::crop(0, in, 1, 6), std::invalid_argument);
    EXPECT_THROW(ocl::zeroPad(0, in, 3, 8), std::invalid_argument);
    Spectrum<float> x = in;
    EXPECT_THROW(ocl::multiplyAlongAxis(0, x, 0, std::vector<float>(5)), std::invalid_argument);
}

// FFTW (float) of desc on `in`, out of place; C2R works on a copy.
template <typename In, typename Out>
AlignedVector<Out> fftw(const FftDesc& d, const AlignedVector<In>& in) {
    AlignedVector<In> copy = in;
    AlignedVector<Out> out(std::size_t(d.outputElements()));
    getPlan(d)->execute(copy.data(), out.data());
    return out;
}

template <typename In, typename Out>
AlignedVector<Out> clfft(const FftDesc& d, const AlignedVector<In>& in) {
    AlignedVector<Out> out(std::size_t(d.outputElements()));
    ocl::clfftTransform(0, d, in.data(), out.data());
    return out;
}

FftDesc desc(FftKind kind, Dims3 dims, unsigned axes) {
    FftDesc d;
    d.kind = kind;
    d.precision = Precision::Float;
    d.dims = dims;
    d.axes = axes;
    return d;
}

AlignedVector<std::complex<float>> complexField(int64_t count, uint64_t seed) {
    const AlignedVector<float> r = randomField<float>({2 * count, 1, 1}, seed);
    AlignedVector<std::complex<float>> c(static_cast<std::size_t>(count));
    for (int64_t i = 0; i < count; ++i) c[i] = {r[2 * i], r[2 * i + 1]};
    return c;
}

TEST_F(ClFFT, C2RBatched2DMatchesFftw) {
    // 4 slices of 420 x 420: the half spectra of real slices (FFTW R2C), back with C2R. (Only
    // the C2R plan is built on clFFT: a cold PoCL cache compiles every clFFT plan's kernels,
    // seconds each.)
    const Dims3 n{420, 420, 4};
    const AlignedVector<float> x = randomField<float>(n, 11);
    const FftDesc r2c = desc(FftKind::R2C, n, 3), c2r = desc(FftKind::C2R, n, 3);
    const auto X = fftw<float, std::complex<float>>(r2c, x);
    const auto y = fftw<std::complex<float>, float>(c2r, X);
    const auto ycl = clfft<std::complex<float>, float>(c2r, X);
    const double d = relativeMaxError(ycl.data(), y.data(), int64_t(y.size()));
    std::printf("clFFT C2R 420x420 batch 4: %.3g relative max error vs FFTW\n", d);
    EXPECT_LE(d, kFftTolerance);
    // Unnormalized, as FFTW: C2R(R2C(x)) = N x.
    double roundTrip = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
        roundTrip = std::max(roundTrip, double(std::abs(ycl[i] / (420.0f * 420.0f) - x[i])));
    EXPECT_LE(roundTrip, 1e-5);
}

TEST_F(ClFFT, C2C2DAnd1DMatchFftw) {
    const FftDesc fwd2 = desc(FftKind::Forward, {84, 80, 1}, 3);
    const auto a = complexField(84 * 80, 12);
    const auto A = fftw<std::complex<float>, std::complex<float>>(fwd2, a);
    const auto Acl = clfft<std::complex<float>, std::complex<float>>(fwd2, a);
    const double d2 = relativeMaxError(Acl.data(), A.data(), int64_t(A.size()));

    const FftDesc bwd1 = desc(FftKind::Backward, {80, 1, 1}, 1);
    const auto b = complexField(80, 13);
    const auto B = fftw<std::complex<float>, std::complex<float>>(bwd1, b);
    const auto Bcl = clfft<std::complex<float>, std::complex<float>>(bwd1, b);
    const double d1 = relativeMaxError(Bcl.data(), B.data(), int64_t(B.size()));
    std::printf("clFFT C2C 84x80 forward %.3g, 1D 80 backward %.3g vs FFTW\n", d2, d1);
    EXPECT_LE(d2, kFftTolerance);
    EXPECT_LE(d1, kFftTolerance);
}

TEST_F(ClFFT, UnsupportedLengthIsAClearError) {
    EXPECT_FALSE(ocl::clfftSupportsLength(41));
    EXPECT_TRUE(ocl::clfftSupportsLength(420));
    const FftDesc d = desc(FftKind::Forward, {41, 1, 1}, 1);
    const auto a = complexField(41, 14);
    AlignedVector<std::complex<float>> out(41);
    try {
        ocl::clfftTransform(0, d, a.data(), out.data());
        FAIL() << "length 41 was accepted";
    } catch (const Error& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("41"), std::string::npos) << msg;
        EXPECT_NE(msg.find("CLFFT_NOTIMPLEMENTED"), std::string::npos) << msg;
    }
}

}  // namespace
