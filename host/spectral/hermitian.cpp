// Hermitian symmetry: checker and fixup.
#include "spectral/hermitian.hpp"

#include <algorithm>
#include <cmath>

namespace fsw::spectral {

int64_t mirrorIndex(const SpectrumShape& shape, int64_t k0, int64_t k1, int64_t k2) {
    const Dims3 s = shape.stored();
    const int64_t m0 = binIndex(-k0, shape.n[0]);
    if (m0 >= s[0]) return -1;
    return m0 + s[0] * (binIndex(-k1, shape.n[1]) + s[1] * binIndex(-k2, shape.n[2]));
}

template <typename T>
double hermitianError(const std::complex<T>* data, const SpectrumShape& shape) {
    checkShape(shape, 0);
    const Dims3 s = shape.stored();
    double worst = 0, peak = 0;
    int64_t idx = 0;
    for (int64_t k2 = 0; k2 < s[2]; ++k2)
        for (int64_t k1 = 0; k1 < s[1]; ++k1)
            for (int64_t k0 = 0; k0 < s[0]; ++k0, ++idx) {
                const std::complex<double> x(data[idx]);
                peak = std::max(peak, std::abs(x));
                const int64_t m = mirrorIndex(shape, k0, k1, k2);
                if (m < 0) continue;
                worst = std::max(worst, std::abs(x - std::conj(std::complex<double>(data[m]))));
            }
    return peak > 0 ? worst / peak : 0.0;
}

template <typename T>
void enforceHermitian(std::complex<T>* data, const SpectrumShape& shape) {
    checkShape(shape, 0);
    const Dims3 s = shape.stored();
    int64_t idx = 0;
    for (int64_t k2 = 0; k2 < s[2]; ++k2)
        for (int64_t k1 = 0; k1 < s[1]; ++k1)
            for (int64_t k0 = 0; k0 < s[0]; ++k0, ++idx) {
                const int64_t m = mirrorIndex(shape, k0, k1, k2);
                if (m < idx) continue;  // not stored, or the pair was done at m
                if (m == idx) {
                    data[idx] = std::real(data[idx]);
                    continue;
                }
                const std::complex<T> avg = (data[idx] + std::conj(data[m])) / T(2);
                data[idx] = avg;
                data[m] = std::conj(avg);
            }
}

template double hermitianError<float>(const std::complex<float>*, const SpectrumShape&);
template double hermitianError<double>(const std::complex<double>*, const SpectrumShape&);
template void enforceHermitian<float>(std::complex<float>*, const SpectrumShape&);
template void enforceHermitian<double>(std::complex<double>*, const SpectrumShape&);

}  // namespace fsw::spectral
