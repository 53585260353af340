// Separable resampling of 1D and 2D arrays with the Möller filters (zoom, sub-sample shift,
// derivatives): the thesis's slice experiments (research code, not installed).
#pragma once
#include <cstdint>
#include <vector>

#include "fsw/filters.hpp"

namespace fsw {

// ---- separable resampling ----

// Samples outside [0, n): Zero = 0 (the thesis's experiments), Clamp = the nearest edge sample.
enum class Boundary { Zero, Clamp };
// Which kernel an axis uses: k (values) or k' (derivative along that axis, per input sample).
enum class KernelPart { Value, Derivative };

// out[j] = sum_n in[n] k(x[j] - n), x in input sample units. Derivatives are per input
// sample. Throws std::invalid_argument for n < 1 or a position that is not finite or beyond
// 1e15 in magnitude.
std::vector<double> resample1D(const double* in, int64_t n, const std::vector<double>& x, Filter f,
                               Boundary boundary, KernelPart part = KernelPart::Value);
// in: nx * ny samples, x fastest. out[i + xs.size() j] =
// sum_{n,m} in[n + nx m] kx(xs[i] - n) ky(ys[j] - m), kx and ky chosen by partX and partY.
std::vector<double> resample2D(const double* in, int64_t nx, int64_t ny,
                               const std::vector<double>& xs, const std::vector<double>& ys,
                               Filter f, Boundary boundary, KernelPart partX = KernelPart::Value,
                               KernelPart partY = KernelPart::Value);

// The positions of a zoom from n to m samples, t_j = j n / m for j in [0, m): the same
// positions as a zero-padding zoom (spectral::zeroPad), so t_j > n - 1 for the last
// ceil(m / n) - 1 samples.
std::vector<double> zoomPositions(int64_t n, int64_t m);
// The positions of a shift by s samples, t_i = i + s for i in [0, n).
std::vector<double> shiftPositions(int64_t n, double s);

// Zoom of an nx * ny array to mx * my samples, and a shift by (sx, sy) samples.
std::vector<double> zoom2D(const double* in, int64_t nx, int64_t ny, int64_t mx, int64_t my,
                           Filter f, Boundary boundary, KernelPart partX = KernelPart::Value,
                           KernelPart partY = KernelPart::Value);
std::vector<double> shift2D(const double* in, int64_t nx, int64_t ny, double sx, double sy,
                            Filter f, Boundary boundary, KernelPart partX = KernelPart::Value,
                            KernelPart partY = KernelPart::Value);

}  // namespace fsw
