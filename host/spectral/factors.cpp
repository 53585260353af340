// Phase-shift, derivative and window factors; multiplies along an axis and per slice.
#include "spectral/factors.hpp"

#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace fsw::spectral {

namespace {

constexpr double kPi = 3.14159265358979323846;

void checkLength(int64_t n) {
    if (n < 1) throw std::invalid_argument("spectral: factor length must be >= 1");
}

}  // namespace

double windowValue(Window window, int64_t xi, int64_t n) {
    switch (window) {
        case Window::Rectangular:
            return 1.0;
        case Window::Bartlett:
            return 1.0 - 2.0 * double(std::llabs(xi)) / double(n);
        case Window::Hann:
            return 0.5 + 0.5 * std::cos(2 * kPi * double(xi) / double(n));
        case Window::Hamming:
            return 0.54 + 0.46 * std::cos(2 * kPi * double(xi) / double(n));
    }
    return 1.0;
}

std::complex<double> phaseShiftFactor(int64_t q, int64_t n, double f) {
    if (2 * q == n) return {std::cos(kPi * f), 0.0};
    // Reduce xi f modulo n so the angle stays small for long arrays and large shifts.
    const double turns = std::fmod(double(signedIndex(q, n)) * f, double(n)) / double(n);
    return std::polar(1.0, -2 * kPi * turns);
}

std::complex<double> derivativeFactor(int64_t q, int64_t n, int64_t nOriginal) {
    if (2 * q == n) return {0.0, 0.0};
    return {0.0, 2 * kPi * double(signedIndex(q, n)) / double(nOriginal)};
}

template <typename T>
std::vector<std::complex<T>> phaseShiftFactors(int64_t n, double f, Layout layout) {
    checkLength(n);
    std::vector<std::complex<T>> out(std::size_t(storedLength(n, layout)));
    for (std::size_t q = 0; q < out.size(); ++q)
        out[q] = std::complex<T>(phaseShiftFactor(int64_t(q), n, f));
    return out;
}

template <typename T>
std::vector<std::complex<T>> derivativeFactors(int64_t n, int64_t nOriginal, Layout layout) {
    checkLength(n);
    checkLength(nOriginal);
    std::vector<std::complex<T>> out(std::size_t(storedLength(n, layout)));
    for (std::size_t q = 0; q < out.size(); ++q)
        out[q] = std::complex<T>(derivativeFactor(int64_t(q), n, nOriginal));
    return out;
}

template <typename T>
std::vector<T> windowFactors(Window window, int64_t n, Layout layout) {
    checkLength(n);
    std::vector<T> out(std::size_t(storedLength(n, layout)));
    for (std::size_t q = 0; q < out.size(); ++q)
        out[q] = T(windowValue(window, signedIndex(int64_t(q), n), n));
    return out;
}

template <typename T>
std::vector<std::complex<T>> outerProduct(const std::vector<std::complex<T>>& f0,
                                          const std::vector<std::complex<T>>& f1) {
    std::vector<std::complex<T>> out(f0.size() * f1.size());
    for (std::size_t i1 = 0; i1 < f1.size(); ++i1)
        for (std::size_t i0 = 0; i0 < f0.size(); ++i0) out[i0 + f0.size() * i1] = f0[i0] * f1[i1];
    return out;
}

namespace {

template <typename T, typename F>
void multiplyLines(std::complex<T>* data, const SpectrumShape& shape, int axis, const F* factors) {
    checkShape(shape, axis);
    const Dims3 s = shape.stored();
    int64_t inner = 1, outer = 1;
    for (int a = 0; a < axis; ++a) inner *= s[a];
    for (int a = axis + 1; a < 3; ++a) outer *= s[a];
    const int64_t len = s[axis];
    for (int64_t o = 0; o < outer; ++o)
        for (int64_t q = 0; q < len; ++q) {
            const F f = factors[q];
            std::complex<T>* line = data + inner * (q + len * o);
            for (int64_t i = 0; i < inner; ++i) line[i] *= f;
        }
}

}  // namespace

template <typename T>
void multiplyAlongAxis(std::complex<T>* data, const SpectrumShape& shape, int axis,
                       const std::complex<T>* factors) {
    multiplyLines(data, shape, axis, factors);
}

template <typename T>
void multiplyAlongAxis(std::complex<T>* data, const SpectrumShape& shape, int axis,
                       const T* factors) {
    multiplyLines(data, shape, axis, factors);
}

template <typename T>
void multiplySlices(std::complex<T>* data, const SpectrumShape& shape,
                    const std::complex<T>* factors2d) {
    checkShape(shape, 0);
    const Dims3 s = shape.stored();
    const int64_t plane = s[0] * s[1];
    for (int64_t k = 0; k < s[2]; ++k) {
        std::complex<T>* slice = data + plane * k;
        for (int64_t i = 0; i < plane; ++i) slice[i] *= factors2d[i];
    }
}

template <typename T>
void phaseShift(std::complex<T>* data, const SpectrumShape& shape, int axis, double f) {
    checkShape(shape, axis);
    const auto factors = phaseShiftFactors<T>(shape.n[axis], f, shape.axisLayout(axis));
    multiplyAlongAxis(data, shape, axis, factors.data());
}

template <typename T>
void derivative(std::complex<T>* data, const SpectrumShape& shape, int axis, int64_t nOriginal) {
    checkShape(shape, axis);
    const auto factors = derivativeFactors<T>(shape.n[axis], nOriginal, shape.axisLayout(axis));
    multiplyAlongAxis(data, shape, axis, factors.data());
}

template <typename T>
void applyWindow(std::complex<T>* data, const SpectrumShape& shape, int axis, Window window) {
    checkShape(shape, axis);
    const auto factors = windowFactors<T>(window, shape.n[axis], shape.axisLayout(axis));
    multiplyAlongAxis(data, shape, axis, factors.data());
}

#define FSW_SPECTRAL_INSTANTIATE(T)                                                             \
    template std::vector<std::complex<T>> phaseShiftFactors<T>(int64_t, double, Layout);        \
    template std::vector<std::complex<T>> derivativeFactors<T>(int64_t, int64_t, Layout);       \
    template std::vector<T> windowFactors<T>(Window, int64_t, Layout);                          \
    template std::vector<std::complex<T>> outerProduct<T>(const std::vector<std::complex<T>>&,  \
                                                          const std::vector<std::complex<T>>&); \
    template void multiplyAlongAxis<T>(std::complex<T>*, const SpectrumShape&, int,             \
                                       const std::complex<T>*);                                 \
    template void multiplyAlongAxis<T>(std::complex<T>*, const SpectrumShape&, int, const T*);  \
    template void multiplySlices<T>(std::complex<T>*, const SpectrumShape&,                     \
                                    const std::complex<T>*);                                    \
    template void phaseShift<T>(std::complex<T>*, const SpectrumShape&, int, double);           \
    template void derivative<T>(std::complex<T>*, const SpectrumShape&, int, int64_t);          \
    template void applyWindow<T>(std::complex<T>*, const SpectrumShape&, int, Window);
FSW_SPECTRAL_INSTANTIATE(float)
FSW_SPECTRAL_INSTANTIATE(double)
#undef FSW_SPECTRAL_INSTANTIATE

}  // namespace fsw::spectral
