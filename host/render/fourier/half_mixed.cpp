// Half-precision mixed volumes (half_mixed.hpp): Imath's binary16 conversions, round to
// nearest even on the way in.
#include "render/fourier/half_mixed.hpp"

#include <Imath/half.h>

#include <algorithm>
#include <cmath>

namespace fsw {

namespace {

constexpr float kColumnPeak = 32768.0f;  // 2^15: the largest component of a column, stored

inline uint16_t toHalf(float x) {
    return imath_float_to_half(x);
}
inline float fromHalf(uint16_t h) {
    return imath_half_to_float(h);
}

}  // namespace

void HalfMixedVolume::resize(int64_t c, int64_t r, int64_t s) {
    cols = c;
    rows = r;
    slices = s;
    const std::size_t n = std::size_t(c * r * s * 2);
    if (n > bins.capacity()) bins = std::vector<uint16_t>();  // free the old ones first
    bins.resize(n);                                           // every bin is written by storeColumn
    scale.assign(std::size_t(c * r), 0.0f);
}

template <typename T>
void HalfMixedVolume::storeColumn(int64_t i, int64_t j, const std::complex<T>* values,
                                  int64_t stride) {
    double peak = 0;
    for (int64_t k = 0; k < slices; ++k) {
        const std::complex<T> v = values[k * stride];
        const double m = std::max(std::abs(double(v.real())), std::abs(double(v.imag())));
        peak = std::isnan(m) ? m : std::max(peak, m);  // a NaN makes the peak NaN
        if (std::isnan(peak)) break;
    }
    const std::size_t column = std::size_t(j * cols + i);
    if (!(peak > 0) || !std::isfinite(peak)) {  // zero column (or garbage: stored as zero)
        scale[column] = 0.0f;
        for (int64_t k = 0; k < slices; ++k) {
            const std::size_t at = std::size_t(((k * rows + j) * cols + i) * 2);
            bins[at] = bins[at + 1] = 0;
        }
        return;
    }
    const double up = double(kColumnPeak) / peak;
    scale[column] = float(peak / double(kColumnPeak));
    for (int64_t k = 0; k < slices; ++k) {
        const std::complex<T> v = values[k * stride];
        const std::size_t at = std::size_t(((k * rows + j) * cols + i) * 2);
        bins[at] = toHalf(float(double(v.real()) * up));
        bins[at + 1] = toHalf(float(double(v.imag()) * up));
    }
}

std::complex<float> HalfMixedVolume::at(int64_t i, int64_t j, int64_t k) const {
    const std::size_t a = std::size_t(((k * rows + j) * cols + i) * 2);
    const float s = scale[std::size_t(j * cols + i)];
    return {fromHalf(bins[a]) * s, fromHalf(bins[a + 1]) * s};
}

template <typename T>
void HalfMixedVolume::decodeRow(int64_t j, int64_t k, int64_t n, const double* factor,
                                double common, std::complex<T>* out) const {
    const uint16_t* b = bins.data() + std::size_t((k * rows + j) * cols * 2);
    const float* s = scale.data() + std::size_t(j * cols);
    for (int64_t i = 0; i < n; ++i) {
        const T f = T(double(s[i]) * common * factor[i]);
        out[i] = {T(fromHalf(b[2 * i])) * f, T(fromHalf(b[2 * i + 1])) * f};
    }
}

template void HalfMixedVolume::storeColumn<float>(int64_t, int64_t, const std::complex<float>*,
                                                  int64_t);
template void HalfMixedVolume::storeColumn<double>(int64_t, int64_t, const std::complex<double>*,
                                                   int64_t);
template void HalfMixedVolume::decodeRow<float>(int64_t, int64_t, int64_t, const double*, double,
                                                std::complex<float>*) const;
template void HalfMixedVolume::decodeRow<double>(int64_t, int64_t, int64_t, const double*, double,
                                                 std::complex<double>*) const;

}  // namespace fsw
