// Problem traits: one struct per spectral operation, the one definition of what is run, shared
// by the tests and `fsw-bench spectral` (which times the operation runCpu performs, without
// runCpu's copies, and the OpenCL kernel of the same name on the same input). Every problem has
//   kName                         the operation (and the kernel's name)
//   makeInput(seed)               a deterministic input: the spectrum of a random real field
//   runCpu(input)                 the CPU reference result
//   bytes()                       memory traffic of one run (input read + output written)
//   flops()                       (FFT problems only) nominal flops of one run: 5 N log2 N per
//                                 complex transform of N points, 2.5 N log2 N per real one
//   tolerance()                   allowed relativeMaxError(other backend, runCpu)
#pragma once
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <limits>
#include <random>
#include <type_traits>
#include <vector>

#include "spectral/factors.hpp"
#include "spectral/hermitian.hpp"
#include "spectral/resize.hpp"
#include "spectral/spectrum.hpp"

namespace fsw::spectral {

// Uniform in [-1, 1], deterministic for a seed.
template <typename T>
AlignedVector<T> randomField(const Dims3& n, uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    AlignedVector<T> x(std::size_t(n[0] * n[1] * n[2]));
    for (T& v : x) v = T(u(rng));
    return x;
}

// The spectrum (full or half layout) of randomField(shape.n, seed).
template <typename T>
Spectrum<T> randomSpectrum(const SpectrumShape& shape, uint64_t seed) {
    const AlignedVector<T> x = randomField<T>(shape.n, seed);
    return shape.layout == Layout::Full ? forwardFull(x.data(), shape.n)
                                        : forwardHalf(x.data(), shape.n);
}

// max |a - b| / max |b| over `count` elements (0 when b is all zero and a == b).
template <typename V>
double relativeMaxError(const V* a, const V* b, int64_t count) {
    double err = 0, peak = 0;
    for (int64_t i = 0; i < count; ++i) {
        err = std::max(err, double(std::abs(a[i] - b[i])));
        peak = std::max(peak, double(std::abs(b[i])));
    }
    return peak > 0 ? err / peak : (err > 0 ? std::numeric_limits<double>::infinity() : 0.0);
}

// Pointwise operations: a few roundings of T; FFTs: T's FFT accuracy.
template <typename T>
constexpr double pointwiseTolerance() {
    return std::is_same_v<T, float> ? 2e-6 : 1e-14;
}
template <typename T>
constexpr double fftTolerance() {
    return std::is_same_v<T, float> ? 1e-5 : 1e-12;
}

// 5 N log2 N: the nominal flop count of one complex FFT of N points (half that for a real one).
inline double complexFftFlops(int64_t points) {
    return points > 1 ? 5.0 * double(points) * std::log2(double(points)) : 0.0;
}

template <typename T>
double spectrumBytes(const SpectrumShape& in, const SpectrumShape& out) {
    return double(sizeof(std::complex<T>)) * double(in.storedSize() + out.storedSize());
}

// zeroPad along one axis, n -> m.
template <typename T>
struct ZeroPadProblem {
    static constexpr const char* kName = "zero_pad";
    SpectrumShape shape;
    int axis = 0;
    int64_t m = 1;

    SpectrumShape outputShape() const { return shape.withLength(axis, m); }
    Spectrum<T> makeInput(uint64_t seed = 1) const { return randomSpectrum<T>(shape, seed); }
    Spectrum<T> runCpu(const Spectrum<T>& in) const { return zeroPad(in, axis, m); }
    double bytes() const { return spectrumBytes<T>(shape, outputShape()); }
    static constexpr double tolerance() { return pointwiseTolerance<T>(); }
};

// crop along one axis, n -> m.
template <typename T>
struct CropProblem {
    static constexpr const char* kName = "crop";
    SpectrumShape shape;
    int axis = 0;
    int64_t m = 1;

    SpectrumShape outputShape() const { return shape.withLength(axis, m); }
    Spectrum<T> makeInput(uint64_t seed = 1) const { return randomSpectrum<T>(shape, seed); }
    Spectrum<T> runCpu(const Spectrum<T>& in) const { return crop(in, axis, m); }
    double bytes() const { return spectrumBytes<T>(shape, outputShape()); }
    static constexpr double tolerance() { return pointwiseTolerance<T>(); }
};

// Sub-sample shear of a slice stack: the 2D factor (outer product of the axis-0 and axis-1
// phase-shift arrays) applied to every slice.
template <typename T>
struct PhaseShiftProblem {
    static constexpr const char* kName = "phase_shift";
    SpectrumShape shape;
    double f0 = 0, f1 = 0;  // shifts along axes 0 and 1, in samples

    std::vector<std::complex<T>> factors() const {
        return outerProduct(phaseShiftFactors<T>(shape.n[0], f0, shape.axisLayout(0)),
                            phaseShiftFactors<T>(shape.n[1], f1, Layout::Full));
    }
    Spectrum<T> makeInput(uint64_t seed = 1) const { return randomSpectrum<T>(shape, seed); }
    Spectrum<T> runCpu(const Spectrum<T>& in) const {
        Spectrum<T> out = in;
        multiplySlices(out.ptr(), out.shape, factors().data());
        return out;
    }
    double bytes() const { return spectrumBytes<T>(shape, shape); }
    static constexpr double tolerance() { return pointwiseTolerance<T>(); }
};

// Derivative along one axis, with respect to samples of length nOriginal.
template <typename T>
struct DerivativeProblem {
    static constexpr const char* kName = "derivative";
    SpectrumShape shape;
    int axis = 0;
    int64_t nOriginal = 1;

    // The 1D factor array runCpu multiplies along `axis` (shape.storedLength(axis) entries).
    std::vector<std::complex<T>> factors() const {
        return derivativeFactors<T>(shape.n[axis], nOriginal, shape.axisLayout(axis));
    }
    Spectrum<T> makeInput(uint64_t seed = 1) const { return randomSpectrum<T>(shape, seed); }
    Spectrum<T> runCpu(const Spectrum<T>& in) const {
        Spectrum<T> out = in;
        derivative(out, axis, nOriginal);
        return out;
    }
    double bytes() const { return spectrumBytes<T>(shape, shape); }
    static constexpr double tolerance() { return pointwiseTolerance<T>(); }
};

// A separable window on every axis.
template <typename T>
struct WindowProblem {
    static constexpr const char* kName = "window";
    SpectrumShape shape;
    Window window = Window::Hann;

    // The real factor array runCpu multiplies along `axis` (shape.storedLength(axis) entries).
    std::vector<T> factors(int axis) const {
        return windowFactors<T>(window, shape.n[axis], shape.axisLayout(axis));
    }
    Spectrum<T> makeInput(uint64_t seed = 1) const { return randomSpectrum<T>(shape, seed); }
    Spectrum<T> runCpu(const Spectrum<T>& in) const {
        Spectrum<T> out = in;
        for (int a = 0; a < 3; ++a) applyWindow(out, a, window);
        return out;
    }
    double bytes() const { return spectrumBytes<T>(shape, shape); }
    static constexpr double tolerance() { return pointwiseTolerance<T>(); }
};

// enforceHermitian on a spectrum with non-Hermitian noise added.
template <typename T>
struct HermitianFixupProblem {
    static constexpr const char* kName = "hermitian_fixup";
    SpectrumShape shape;
    double noise = 1e-3;  // relative to the largest input magnitude

    Spectrum<T> makeInput(uint64_t seed = 1) const {
        Spectrum<T> X = randomSpectrum<T>(shape, seed);
        double peak = 0;
        for (const auto& v : X.data) peak = std::max(peak, double(std::abs(v)));
        std::mt19937_64 rng(seed + 1);
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        for (auto& v : X.data)
            v += std::complex<T>(T(noise * peak * u(rng)), T(noise * peak * u(rng)));
        return X;
    }
    Spectrum<T> runCpu(const Spectrum<T>& in) const {
        Spectrum<T> out = in;
        enforceHermitian(out);
        return out;
    }
    double bytes() const { return spectrumBytes<T>(shape, shape); }
    static constexpr double tolerance() { return pointwiseTolerance<T>(); }
};

// The per-slice inverse of the pipeline: batched 2D C2R of every slice of a half-layout stack
// {n0, n1, slices} (unnormalized).
template <typename T>
struct SliceInverseFftProblem {
    static constexpr const char* kName = "slice_inverse_fft";
    Dims3 n{1, 1, 1};  // n0 x n1 slices, n[2] of them

    SpectrumShape inputShape() const { return {n, Layout::Half}; }
    Spectrum<T> makeInput(uint64_t seed = 1) const {
        // Spectrum of each slice (2D R2C per slice, not a 3D transform).
        const AlignedVector<T> x = randomField<T>(n, seed);
        Spectrum<T> X(inputShape());
        AlignedVector<T> in(x);
        FftDesc d;
        d.kind = FftKind::R2C;
        d.precision = precisionOf<T>();
        d.dims = n;
        d.axes = 3;
        getPlan(d)->execute(in.data(), X.ptr());
        return X;
    }
    AlignedVector<T> runCpu(const Spectrum<T>& in) const {
        AlignedVector<std::complex<T>> copy(in.data);
        AlignedVector<T> out(std::size_t(n[0] * n[1] * n[2]));
        FftDesc d;
        d.kind = FftKind::C2R;
        d.precision = precisionOf<T>();
        d.dims = n;
        d.axes = 3;
        getPlan(d)->execute(copy.data(), out.data());
        return out;
    }
    double bytes() const {
        return double(sizeof(std::complex<T>)) * double(inputShape().storedSize()) +
               double(sizeof(T)) * double(n[0] * n[1] * n[2]);
    }
    // 2.5 N log2 N per real 2D transform of N = n0 n1 points, n[2] of them.
    double flops() const { return 0.5 * complexFftFlops(n[0] * n[1]) * double(n[2]); }
    static constexpr double tolerance() { return fftTolerance<T>(); }
};

// A C2C transform (unnormalized, out of place) over the axes in `axes` (bit a = axis a) of a
// dense complex array of dims n, repeated over the other axes: batched 2D slices (axes 3; the
// complex form of the per-slice inverse), or the lines along k of the mixed-domain volume
// (axes 4; pipeline step 4: {n0/2+1, n1, K'} with k spatial after the transform).
template <typename T>
struct ComplexFftProblem {
    static constexpr const char* kName = "c2c_fft";
    Dims3 n{1, 1, 1};
    unsigned axes = 3;
    FftKind direction = FftKind::Backward;

    FftDesc desc(int threads = 1) const {
        FftDesc d;
        d.kind = direction;
        d.precision = precisionOf<T>();
        d.dims = n;
        d.axes = axes;
        d.threads = threads;
        return d;
    }
    // Points of one transform (the product of the transformed lengths).
    int64_t points() const {
        int64_t p = 1;
        for (int a = 0; a < 3; ++a)
            if (axes & (1u << a)) p *= n[a];
        return p;
    }
    int64_t count() const { return n[0] * n[1] * n[2]; }
    // Uniform random real and imaginary parts in [-1, 1] (a C2C input need not be Hermitian).
    AlignedVector<std::complex<T>> makeInput(uint64_t seed = 1) const {
        const AlignedVector<T> r = randomField<T>({2 * count(), 1, 1}, seed);
        AlignedVector<std::complex<T>> x(static_cast<std::size_t>(count()));
        for (std::size_t i = 0; i < x.size(); ++i) x[i] = {r[2 * i], r[2 * i + 1]};
        return x;
    }
    AlignedVector<std::complex<T>> runCpu(const AlignedVector<std::complex<T>>& in) const {
        AlignedVector<std::complex<T>> copy(in), out(in.size());
        getPlan(desc())->execute(copy.data(), out.data());
        return out;
    }
    double bytes() const { return 2.0 * double(sizeof(std::complex<T>)) * double(count()); }
    double flops() const { return complexFftFlops(points()) * double(count() / points()); }
    static constexpr double tolerance() { return fftTolerance<T>(); }
};

}  // namespace fsw::spectral
