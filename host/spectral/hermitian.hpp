// Hermitian symmetry X[-k] = conj(X[k]) (k = (k0, k1, k2), each modulo its length): the
// spectrum of a real array has it, and every operation in host/spectral/ keeps it.
// Self-conjugate bins (k == -k: 0 and, for an even length, n/2 on every axis) must be real.
// In the half layout only the bins whose mirror is also stored are checked or fixed (the
// planes k0 = 0 and, for an even n0, k0 = n0/2); the rest is implied.
#pragma once
#include <complex>
#include <cstdint>

#include "spectral/spectrum.hpp"

namespace fsw::spectral {

// Stored index of the mirror bin -k of stored bin (k0, k1, k2), or -1 when the half layout
// does not store it.
int64_t mirrorIndex(const SpectrumShape& shape, int64_t k0, int64_t k1, int64_t k2);

// max_k |X[k] - conj(X[-k])| / max_k |X[k]| (0 for an all-zero spectrum).
template <typename T>
double hermitianError(const std::complex<T>* data, const SpectrumShape& shape);
// X[k] = X[-k]* = (X[k] + conj(X[-k])) / 2 (self-conjugate bins: their real part), in place.
template <typename T>
void enforceHermitian(std::complex<T>* data, const SpectrumShape& shape);

template <typename T>
double hermitianError(const Spectrum<T>& X) {
    return hermitianError(X.ptr(), X.shape);
}
template <typename T>
void enforceHermitian(Spectrum<T>& X) {
    enforceHermitian(X.ptr(), X.shape);
}

}  // namespace fsw::spectral
