// Resampling in the frequency domain along one axis: zero padding (packing theorem, zoom and
// K resampling) and its left inverse, cropping. Both carry the factor m / n (spectrum.hpp).
//
// Hermitian rules (thesis 5.2, Table 5.1):
// - zeroPad of an even n splits the Nyquist bin X[n/2] into halves at +n/2 and -n/2 of the
//   padded array. On the halved axis of a half spectrum the output keeps bins 0..n/2 with
//   the Nyquist bin halved (its other half, at -n/2, is implied by symmetry).
// - crop to an even m folds the pair +-m/2 into one bin (their sum). On the halved axis the
//   -m/2 partner is the conjugate mirror X[m/2, -k1, -k2]* of the stored bin.
//
// padSource() and cropSource() are the per-output-bin rules: one work item per output
// element computes exactly this.
#pragma once
#include <complex>
#include <cstdint>

#include "spectral/spectrum.hpp"

namespace fsw::spectral {

// Output bin q of zeroPad n -> m (m > n; Full: q in [0, m), Half: q in [0, m/2]) is
// weight * (m / n) * in[bin], or 0 when bin < 0.
struct PadSource {
    int64_t bin;
    double weight;  // 1, or 1/2 for the halves of an even n's Nyquist bin
};

inline PadSource padSource(int64_t q, int64_t n, int64_t m, Layout layout) {
    const int64_t xi = layout == Layout::Half ? q : signedIndex(q, m);
    const int64_t twice = 2 * (xi < 0 ? -xi : xi);
    if (twice < n) return {binIndex(xi, n), 1.0};
    if (twice == n) return {n / 2, 0.5};
    return {-1, 0.0};
}

// Output bin q of crop n -> m (m < n; Full: q in [0, m), Half: q in [0, m/2]) is
// (m / n) * (in[bin] + partner), where partner is 0 when foldBin < 0, in[foldBin] in the
// full layout, and conj(in[foldBin] at the mirrored coordinates of the other axes) in the
// half layout (foldMirrored).
struct CropSource {
    int64_t bin;
    int64_t foldBin;
    bool foldMirrored;
};

inline CropSource cropSource(int64_t q, int64_t n, int64_t m, Layout layout) {
    const int64_t xi = layout == Layout::Half ? q : signedIndex(q, m);
    if (2 * xi == m) {  // even m, Nyquist bin of the output
        if (layout == Layout::Half) return {m / 2, m / 2, true};
        return {m / 2, n - m / 2, false};
    }
    return {binIndex(xi, n), -1, false};
}

// Raw forms: `in` has shape `shape`; `out` (not aliasing `in`) has shape
// shape.withLength(axis, m). zeroPad needs m >= n, crop m <= n (m == n copies).
template <typename T>
void zeroPad(const std::complex<T>* in, const SpectrumShape& shape, int axis, int64_t m,
             std::complex<T>* out);
template <typename T>
void crop(const std::complex<T>* in, const SpectrumShape& shape, int axis, int64_t m,
          std::complex<T>* out);

template <typename T>
Spectrum<T> zeroPad(const Spectrum<T>& in, int axis, int64_t m);
template <typename T>
Spectrum<T> crop(const Spectrum<T>& in, int axis, int64_t m);
// zeroPad or crop every axis to the lengths `m` (logical lengths; equal lengths are kept).
template <typename T>
Spectrum<T> resize(const Spectrum<T>& in, const Dims3& m);

}  // namespace fsw::spectral
