// Spectra of the Fourier-domain shear-warp pipeline, and the conventions every operation in
// host/spectral/ shares. These functions are the CPU reference (double C2C is the reference of
// references); the OpenCL kernels mirror each one under the same name and meaning.
//
// Layout. A spectrum is a dense 3D complex array, axis 0 fastest (1D: {n, 1, 1}; a stack of
// 2D slices: {n0, n1, slices}). Full layout (C2C): every axis holds all n bins. Half layout
// (R2C): axis 0 holds bins 0..n0/2 (n0/2+1 entries), the rest are implied by Hermitian
// symmetry X[-k] = conj(X[k]); axes 1 and 2 are full. SpectrumShape::n holds the logical
// (real-space) lengths, so odd and even n0 stay distinct in the half layout.
//
// Signed index. Bin q in [0, n) has frequency xi = signedIndex(q, n) in (-n/2, n/2]. For even
// n the Nyquist bin q = n/2 has xi = +n/2 and is its own mirror (self-conjugate).
//
// Normalization (the one convention). Forward and inverse transforms are unnormalized, as in
// FFTW. A spectrum of length L along an axis is always the unnormalized DFT of L samples of
// one band-limited periodic function, so the samples are inverse(X) / L (L: the product of
// the current lengths of the inverse-transformed axes). zeroPad and crop from n to m carry
// the factor m / n; hence inverse(zeroPad(forward(x), m)) / m is the band-limited
// (trigonometric) interpolation of x at m samples t = j n / m, and crop(zeroPad(X, m), n) == X.
// phaseShift(f) is in samples of the array it is applied to (y(t) = x(t - f)); derivative()
// is with respect to samples of the original, unpadded length it is given.
#pragma once
#include <complex>
#include <cstdint>
#include <stdexcept>

#include "spectral/fftw_plans.hpp"

namespace fsw::spectral {

enum class Layout { Full, Half };

// q in [0, n) -> xi in (-n/2, n/2].
constexpr int64_t signedIndex(int64_t q, int64_t n) {
    return 2 * q <= n ? q : q - n;
}
// xi in (-n/2, n/2] (any integer, taken modulo n) -> q in [0, n).
constexpr int64_t binIndex(int64_t xi, int64_t n) {
    return ((xi % n) + n) % n;
}
// Stored bins of a length-n axis in the half layout.
constexpr int64_t halfLength(int64_t n) {
    return n / 2 + 1;
}
// Stored bins of a length-n axis in layout `layout`.
constexpr int64_t storedLength(int64_t n, Layout layout) {
    return layout == Layout::Half ? halfLength(n) : n;
}

struct SpectrumShape {
    Dims3 n{1, 1, 1};  // logical lengths, n[0] fastest
    Layout layout = Layout::Full;

    // The layout of one axis: Half only for axis 0 of a half spectrum.
    Layout axisLayout(int axis) const {
        return layout == Layout::Half && axis == 0 ? Layout::Half : Layout::Full;
    }
    int64_t storedLength(int axis) const {
        return spectral::storedLength(n[axis], axisLayout(axis));
    }
    Dims3 stored() const { return {storedLength(0), n[1], n[2]}; }
    int64_t storedSize() const { return storedLength(0) * n[1] * n[2]; }
    int64_t logicalSize() const { return n[0] * n[1] * n[2]; }
    SpectrumShape withLength(int axis, int64_t m) const {
        SpectrumShape s = *this;
        s.n[axis] = m;
        return s;
    }
    bool operator==(const SpectrumShape& o) const { return n == o.n && layout == o.layout; }
    bool operator!=(const SpectrumShape& o) const { return !(*this == o); }
};

// Throws std::invalid_argument unless 0 <= axis < 3 and every length is >= 1.
void checkShape(const SpectrumShape& shape, int axis);

// A spectrum with its own (SIMD-aligned, zero-initialized) storage.
template <typename T>
struct Spectrum {
    SpectrumShape shape;
    AlignedVector<std::complex<T>> data;

    Spectrum() = default;
    explicit Spectrum(const SpectrumShape& s) : shape(s), data(std::size_t(s.storedSize())) {}
    std::complex<T>* ptr() { return data.data(); }
    const std::complex<T>* ptr() const { return data.data(); }
};

// ---- transforms (cached FFTW plans; unnormalized) ----

// C2C of a real array (imaginary part 0) over all axes: a full-layout spectrum.
template <typename T>
Spectrum<T> forwardFull(const T* x, const Dims3& n, int threads = 1);
// R2C over all axes: a half-layout spectrum.
template <typename T>
Spectrum<T> forwardHalf(const T* x, const Dims3& n, int threads = 1);
// Backward C2C over all axes of a full spectrum (complex result; its imaginary part is ~0
// exactly when the spectrum is Hermitian).
template <typename T>
AlignedVector<std::complex<T>> inverseFull(const Spectrum<T>& X, int threads = 1);
// C2R over all axes of a half spectrum (works on a copy: FFTW's C2R overwrites its input).
template <typename T>
AlignedVector<T> inverseHalf(const Spectrum<T>& X, int threads = 1);
// In-place C2C over the axes in `axes` (bit a = axis a) of the stored array, either layout
// (half layout: not axis 0). The mixed-domain step of the pipeline (inverse along k only).
template <typename T>
void transformAxes(Spectrum<T>& X, unsigned axes, FftKind direction, int threads = 1);

}  // namespace fsw::spectral
