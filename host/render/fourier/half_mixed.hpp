// A K-resampled (mixed-domain) volume kept in half precision: the Fourier pipeline's
// k-derivative when the memory budget leaves no room for it in float (the view-order frame,
// view_order.hpp). Each bin is two IEEE binary16 numbers (Imath's half), scaled per (i, j)
// column so that the column's largest component is 2^15: each component is then rounded to
// 2^-11 of its own magnitude down to 2^-29 of the column's largest (below that, subnormals:
// to 2^-40 of it), and no column can overflow the half's range (65504).
//
// Layout as the float mixed volumes: bin (i, j) of slice k at (k Pj + j) cols + i, cols =
// Pi / 2 + 1 (half along i); the scales at j cols + i.
#pragma once
#include <complex>
#include <cstdint>
#include <vector>

namespace fsw {

struct HalfMixedVolume {
    int64_t cols = 0, rows = 0, slices = 0;  // Pi / 2 + 1, Pj, Kr
    std::vector<uint16_t> bins;              // 2 per bin: real, imaginary
    std::vector<float> scale;                // per column: the factor decoding multiplies by

    // Keeps the storage when it has room (the bins are then stale until stored).
    void resize(int64_t cols, int64_t rows, int64_t slices);
    bool empty() const { return bins.empty(); }
    uint64_t bytes() const {
        return bins.capacity() * sizeof(uint16_t) + scale.capacity() * sizeof(float);
    }
    static uint64_t bytesFor(int64_t cols, int64_t rows, int64_t slices) {
        return uint64_t(cols) * uint64_t(rows) * (uint64_t(slices) * 4 + 4);
    }

    // Stores column (i, j): `values[k * stride]` for k < slices.
    template <typename T>
    void storeColumn(int64_t i, int64_t j, const std::complex<T>* values, int64_t stride);
    // Bin (i, j) of slice k, decoded (times the column's scale).
    std::complex<float> at(int64_t i, int64_t j, int64_t k) const;
    // Row j of slice k, `n` bins from i = 0, each times `factor[i]` (and its column's scale).
    template <typename T>
    void decodeRow(int64_t j, int64_t k, int64_t n, const double* factor, double common,
                   std::complex<T>* out) const;
};

}  // namespace fsw
