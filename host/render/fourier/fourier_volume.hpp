// The Fourier pipeline's per-volume preprocessing and its per-frame K resampling.
//
// Preprocessing (once per volume, border and window): a zero border of b voxels on every
// side, the 3D R2C FFT (the Hermitian half, halved along x) and an optional separable
// window. Per principal axis the spectrum is re-indexed to (i, j, k), halved along i, using
// X[-q] = conj(X[q]) for the bins the x-halved layout does not store: no new 3D FFT.
//
// K resampling (per frame): zero padding (or cropping) along k from Pk to Kr bins and an
// inverse C2C along k, giving the mixed-domain volume: k spatial, (i, j) frequency; each
// slice is the unnormalized 2D DFT of the resampled slice times Kr. With `derivative` the
// k-derivative ramp i 2 pi zeta / Pk is applied first (its Nyquist bin 0).
#pragma once
#include <array>
#include <vector>

#include "fsw/render.hpp"
#include "fsw/volume.hpp"
#include "render/common/slice_stack.hpp"
#include "spectral/factors.hpp"
#include "spectral/spectrum.hpp"

namespace fsw {

struct KResampleTimes {
    double padMs = 0, deriveMs = 0, inverseMs = 0;
};

template <typename T>
class FourierVolume {
  public:
    // From the renderer's copy of the volume (normalized floats or 8-bit codes).
    FourierVolume(const StackSource& source, int border, SpectralWindow window, int threads);

    int border() const { return border_; }
    SpectralWindow window() const { return window_; }
    // Padded object lengths (x, y, z).
    const spectral::Dims3& padded() const { return spectrum_.shape.n; }
    double preprocessMs() const { return preprocessMs_; }
    // Bytes of the spectra held (the x-halved one and the cached re-indexed one).
    uint64_t bytes() const { return spectrumBytes() + orientedBytes(); }
    uint64_t spectrumBytes() const { return spectrum_.data.size() * sizeof(std::complex<T>); }
    uint64_t orientedBytes() const { return oriented_.data.size() * sizeof(std::complex<T>); }

    // The spectrum over (i, j, k) = object axes (perm[0], perm[1], perm[2]), halved along
    // i. Cached for the last permutation.
    const spectral::Spectrum<T>& oriented(const std::array<int, 3>& perm, int threads);
    // An id, unique in the process, of the spectrum oriented(perm) returned last for `perm`
    // (0 before): a new volume, window, border or re-indexing gets a new one. The device
    // frame cache keys its copy by it.
    uint64_t orientedId(const std::array<int, 3>& perm) const {
        return perm == std::array<int, 3>{0, 1, 2} ? spectrumId_
               : perm == orientedPerm_             ? orientedId_
                                                   : 0;
    }

  private:
    int border_;
    SpectralWindow window_;
    double preprocessMs_ = 0;
    spectral::Spectrum<T> spectrum_;  // x-halved
    std::array<int, 3> orientedPerm_{0, 1, 2};
    spectral::Spectrum<T> oriented_;            // empty when perm is the identity
    uint64_t spectrumId_ = 0, orientedId_ = 0;  // orientedId
};

// The window's factors (spectral/factors.hpp) for the renderer's option.
spectral::Window toSpectralWindow(SpectralWindow w);

// Bytes of a K-resampled (mixed-domain) volume for these lengths.
template <typename T>
uint64_t mixedVolumeBytes(const spectral::SpectrumShape& oriented, int64_t Kr) {
    return uint64_t(spectral::halfLength(oriented.n[0])) * uint64_t(oriented.n[1]) * uint64_t(Kr) *
           sizeof(std::complex<T>);
}

// The k-derivative ramp of K resampling: i 2 pi zeta / Pk over Kr bins, the split halves of an
// even Pk's Nyquist bin 0.
template <typename T>
std::vector<std::complex<T>> kDerivativeRamp(int64_t Kr, int64_t Pk);

// K resampling of an oriented spectrum to Kr slices (see the file comment). `out` is
// resized; its shape is {Pi, Pj, Kr} with the half layout.
template <typename T>
void kResample(const spectral::Spectrum<T>& oriented, int64_t Kr, bool derivative,
               spectral::Spectrum<T>& out, int threads, KResampleTimes* times = nullptr);

}  // namespace fsw
