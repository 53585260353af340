// Spectrum shapes and whole-array transforms on cached FFTW plans.
#include "spectral/spectrum.hpp"

#include <algorithm>
#include <string>

namespace fsw::spectral {

void checkShape(const SpectrumShape& shape, int axis) {
    if (axis < 0 || axis > 2)
        throw std::invalid_argument("spectral: axis must be 0, 1 or 2, not " +
                                    std::to_string(axis));
    for (int64_t n : shape.n)
        if (n < 1) throw std::invalid_argument("spectral: every length must be >= 1");
}

template <typename T>
Spectrum<T> forwardFull(const T* x, const Dims3& n, int threads) {
    Spectrum<T> X(SpectrumShape{n, Layout::Full});
    for (std::size_t i = 0; i < X.data.size(); ++i) X.data[i] = x[i];
    FftDesc d;
    d.kind = FftKind::Forward;
    d.precision = precisionOf<T>();
    d.dims = n;
    d.threads = threads;
    d.inPlace = true;
    getPlan(d)->execute(X.ptr(), X.ptr());
    return X;
}

template <typename T>
Spectrum<T> forwardHalf(const T* x, const Dims3& n, int threads) {
    Spectrum<T> X(SpectrumShape{n, Layout::Half});
    AlignedVector<T> in(x, x + n[0] * n[1] * n[2]);
    FftDesc d;
    d.kind = FftKind::R2C;
    d.precision = precisionOf<T>();
    d.dims = n;
    d.threads = threads;
    getPlan(d)->execute(in.data(), X.ptr());
    return X;
}

template <typename T>
AlignedVector<std::complex<T>> inverseFull(const Spectrum<T>& X, int threads) {
    if (X.shape.layout != Layout::Full) throw std::invalid_argument("inverseFull: half layout");
    AlignedVector<std::complex<T>> out(X.data);
    FftDesc d;
    d.kind = FftKind::Backward;
    d.precision = precisionOf<T>();
    d.dims = X.shape.n;
    d.threads = threads;
    d.inPlace = true;
    getPlan(d)->execute(out.data(), out.data());
    return out;
}

template <typename T>
AlignedVector<T> inverseHalf(const Spectrum<T>& X, int threads) {
    if (X.shape.layout != Layout::Half) throw std::invalid_argument("inverseHalf: full layout");
    AlignedVector<std::complex<T>> in(X.data);
    AlignedVector<T> out(std::size_t(X.shape.logicalSize()));
    FftDesc d;
    d.kind = FftKind::C2R;
    d.precision = precisionOf<T>();
    d.dims = X.shape.n;
    d.threads = threads;
    getPlan(d)->execute(in.data(), out.data());
    return out;
}

template <typename T>
void transformAxes(Spectrum<T>& X, unsigned axes, FftKind direction, int threads) {
    if (direction != FftKind::Forward && direction != FftKind::Backward)
        throw std::invalid_argument("transformAxes: direction must be Forward or Backward");
    if (X.shape.layout == Layout::Half && (axes & 1u))
        throw std::invalid_argument("transformAxes: axis 0 of a half spectrum is not a C2C axis");
    FftDesc d;
    d.kind = direction;
    d.precision = precisionOf<T>();
    d.dims = X.shape.stored();
    d.axes = axes;
    d.threads = threads;
    d.inPlace = true;
    getPlan(d)->execute(X.ptr(), X.ptr());
}

#define FSW_SPECTRAL_INSTANTIATE(T)                                                  \
    template Spectrum<T> forwardFull<T>(const T*, const Dims3&, int);                \
    template Spectrum<T> forwardHalf<T>(const T*, const Dims3&, int);                \
    template AlignedVector<std::complex<T>> inverseFull<T>(const Spectrum<T>&, int); \
    template AlignedVector<T> inverseHalf<T>(const Spectrum<T>&, int);               \
    template void transformAxes<T>(Spectrum<T>&, unsigned, FftKind, int);
FSW_SPECTRAL_INSTANTIATE(float)
FSW_SPECTRAL_INSTANTIATE(double)
#undef FSW_SPECTRAL_INSTANTIATE

}  // namespace fsw::spectral
