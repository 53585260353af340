// The inverse 2D transform of a zero-padded (zoomed) slice spectrum, pruned: a C2R of an
// Iz x Jz slice whose half spectrum is non-zero only in its first `cols` bins along i.
//
// A 2D C2R is a backward C2C along j for every stored i bin, then a C2R along i for every
// row. Here the first pass runs only over the `cols` non-zero bins (the rest would give
// zeros), and the second pass runs only for the rows the caller asks for (rows outside the
// valid range, or hidden by early ray termination, are never computed). The result equals
// the full C2R of the padded spectrum on those rows (tested).
//
// Layout of the compact input: cols x Jz complex, i fastest (row stride `cols`). The first
// pass transforms it in place. Unnormalized, as every transform in host/spectral/.
#pragma once
#include <complex>
#include <cstdint>

#include "spectral/fftw_plans.hpp"

namespace fsw::spectral {

template <typename T>
class PrunedSliceInverse {
  public:
    // Single-threaded plans (callers run one slice per thread).
    PrunedSliceInverse(int64_t Iz, int64_t Jz, int64_t cols);
    ~PrunedSliceInverse();
    PrunedSliceInverse(const PrunedSliceInverse&) = delete;
    PrunedSliceInverse& operator=(const PrunedSliceInverse&) = delete;

    int64_t Iz() const { return Iz_; }
    int64_t Jz() const { return Jz_; }
    int64_t cols() const { return cols_; }

    // First pass, in place on the compact cols x Jz array (SIMD-aligned).
    void columns(std::complex<T>* compact) const;
    // Second pass for row j: out[0..Iz) = C2R of the row's half spectrum (compact row j,
    // zeros beyond `cols`). `scratch` holds Iz/2+1 complex values, SIMD-aligned; whatever it
    // holds is overwritten (the row is copied in and the bins beyond `cols` zeroed, and the
    // transform, planned without FFTW_PRESERVE_INPUT, may clobber it: that spares FFTW a copy
    // of its input, 9-16% of a frame measured on 2026-12-21). `out` must be SIMD-aligned.
    void row(const std::complex<T>* compact, int64_t j, std::complex<T>* scratch, T* out) const;

  private:
    int64_t Iz_, Jz_, cols_;
    void* colPlan_ = nullptr;
    void* rowPlan_ = nullptr;
};

}  // namespace fsw::spectral
