// Separable per-bin factors and the multiplies that apply them: sub-sample phase shift
// (shift theorem), derivative (derivative theorem) and windows, as 1D factor arrays along one
// axis, or as a 2D factor (outer product of two 1D arrays) applied to every slice of a stack
// (thesis 5.5, Table 5.2). All factors are on the signed index xi = signedIndex(q, n) of the
// array they are applied to; a half-layout factor array is the first n/2+1 entries of the
// full one, so the two layouts give the same values on the stored bins.
//
// Hermitian rules (thesis 5.2, Table 5.1), for an even length n:
// - phase shift: the Nyquist bin (self-conjugate when unpadded) gets cos(pi f), the real part
//   of its phase, not exp(-i pi f). After zeroPad that bin is 0, so the rule is harmless.
// - derivative: the Nyquist bin's factor is 0.
// Every factor array F satisfies F[-xi] = conj(F[xi]): it keeps a Hermitian spectrum
// Hermitian, and so does an outer product of such arrays.
//
// Factors are computed in double and rounded to T.
#pragma once
#include <complex>
#include <cstdint>
#include <vector>

#include "spectral/spectrum.hpp"

namespace fsw::spectral {

enum class Window { Rectangular, Bartlett, Hann, Hamming };

// Rectangular 1; Bartlett 1 - 2|xi|/n; Hann 0.5 + 0.5 cos(2 pi xi / n);
// Hamming 0.54 + 0.46 cos(2 pi xi / n).
double windowValue(Window window, int64_t xi, int64_t n);
// exp(-2 pi i xi f / n); cos(pi f) at the Nyquist bin xi = n/2 of an even n.
std::complex<double> phaseShiftFactor(int64_t q, int64_t n, double f);
// i 2 pi xi / nOriginal; 0 at the Nyquist bin xi = n/2 of an even n.
std::complex<double> derivativeFactor(int64_t q, int64_t n, int64_t nOriginal);

// 1D factor arrays for a length-n axis of layout `layout` (n or n/2+1 entries).
// phaseShift: y(t) = x(t - f), f in samples of this array.
template <typename T>
std::vector<std::complex<T>> phaseShiftFactors(int64_t n, double f, Layout layout = Layout::Full);
// derivative with respect to samples of the original (unpadded) length nOriginal; the array
// itself has length n (n != nOriginal after zeroPad or crop).
template <typename T>
std::vector<std::complex<T>> derivativeFactors(int64_t n, int64_t nOriginal,
                                               Layout layout = Layout::Full);
template <typename T>
std::vector<T> windowFactors(Window window, int64_t n, Layout layout = Layout::Full);

// F[i0 + f0.size() i1] = f0[i0] f1[i1]: a 2D factor for axes (0, 1).
template <typename T>
std::vector<std::complex<T>> outerProduct(const std::vector<std::complex<T>>& f0,
                                          const std::vector<std::complex<T>>& f1);

// data[.., q, ..] *= factors[q] along `axis` (factors: shape.storedLength(axis) entries).
template <typename T>
void multiplyAlongAxis(std::complex<T>* data, const SpectrumShape& shape, int axis,
                       const std::complex<T>* factors);
template <typename T>
void multiplyAlongAxis(std::complex<T>* data, const SpectrumShape& shape, int axis,
                       const T* factors);
// data[i0, i1, k] *= factors2d[i0 + stored0 i1] for every slice k (axes 0 and 1).
template <typename T>
void multiplySlices(std::complex<T>* data, const SpectrumShape& shape,
                    const std::complex<T>* factors2d);

// The operations, built from the above.
template <typename T>
void phaseShift(std::complex<T>* data, const SpectrumShape& shape, int axis, double f);
template <typename T>
void derivative(std::complex<T>* data, const SpectrumShape& shape, int axis, int64_t nOriginal);
template <typename T>
void applyWindow(std::complex<T>* data, const SpectrumShape& shape, int axis, Window window);

template <typename T>
void phaseShift(Spectrum<T>& X, int axis, double f) {
    phaseShift(X.ptr(), X.shape, axis, f);
}
template <typename T>
void derivative(Spectrum<T>& X, int axis, int64_t nOriginal) {
    derivative(X.ptr(), X.shape, axis, nOriginal);
}
template <typename T>
void applyWindow(Spectrum<T>& X, int axis, Window window) {
    applyWindow(X.ptr(), X.shape, axis, window);
}

}  // namespace fsw::spectral
