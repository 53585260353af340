// Preprocessing and K resampling of the Fourier-domain shear-warp.
#include "render/fourier/fourier_volume.hpp"

#include <algorithm>
#include <atomic>

#include "spectral/factors.hpp"
#include "spectral/resize.hpp"
#include "util/parallel.hpp"
#include "util/timer.hpp"

namespace fsw {

namespace {

// The next spectrum id (orientedId): unique in the process, never 0.
uint64_t nextSpectrumId() {
    static std::atomic<uint64_t> next{1};
    return next++;
}

}  // namespace

spectral::Window toSpectralWindow(SpectralWindow w) {
    switch (w) {
        case SpectralWindow::Bartlett:
            return spectral::Window::Bartlett;
        case SpectralWindow::Hann:
            return spectral::Window::Hann;
        case SpectralWindow::Hamming:
            return spectral::Window::Hamming;
        case SpectralWindow::Rectangular:
            break;
    }
    return spectral::Window::Rectangular;
}

template <typename T>
FourierVolume<T>::FourierVolume(const StackSource& source, int border, SpectralWindow window,
                                int threads)
    : border_(border), window_(window) {
    Timer t;
    const Dims& dims = source.dims;
    const int64_t b = border;
    const spectral::Dims3 P{dims[0] + 2 * b, dims[1] + 2 * b, dims[2] + 2 * b};
    {
        spectral::AlignedVector<T> x(std::size_t(P[0] * P[1] * P[2]), T(0));
        parallelFor(dims[2], threads, 4, [&](int64_t z0, int64_t z1) {
            for (int64_t z = z0; z < z1; ++z)
                for (int64_t y = 0; y < dims[1]; ++y) {
                    const std::size_t row = std::size_t((z * dims[1] + y) * dims[0]);
                    T* dst = &x[std::size_t(((z + b) * P[1] + y + b) * P[0] + b)];
                    if (source.coded()) {
                        const uint8_t* src = source.codes.data() + row;
                        for (int64_t i = 0; i < dims[0]; ++i) dst[i] = T(source.codeValues[src[i]]);
                    } else {
                        const float* src = source.normalized.data() + row;
                        for (int64_t i = 0; i < dims[0]; ++i) dst[i] = T(src[i]);
                    }
                }
        });
        spectrum_ = spectral::forwardHalf<T>(x.data(), P, threads);
    }
    if (window != SpectralWindow::Rectangular)
        for (int a = 0; a < 3; ++a) spectral::applyWindow(spectrum_, a, toSpectralWindow(window));
    spectrumId_ = nextSpectrumId();
    preprocessMs_ = t.ms();
}

template <typename T>
const spectral::Spectrum<T>& FourierVolume<T>::oriented(const std::array<int, 3>& perm,
                                                        int threads) {
    if (perm == std::array<int, 3>{0, 1, 2}) return spectrum_;
    if (!oriented_.data.empty() && perm == orientedPerm_) return oriented_;
    const spectral::Dims3& P = spectrum_.shape.n;
    spectral::SpectrumShape shape;
    shape.n = {P[std::size_t(perm[0])], P[std::size_t(perm[1])], P[std::size_t(perm[2])]};
    shape.layout = spectral::Layout::Half;
    oriented_ = spectral::Spectrum<T>();  // free the old one first
    oriented_ = spectral::Spectrum<T>(shape);
    orientedPerm_ = perm;
    orientedId_ = nextSpectrumId();
    const int64_t Ih = shape.storedLength(0), Pj = shape.n[1], Pk = shape.n[2];
    const int64_t Sx = spectrum_.shape.storedLength(0);
    const std::complex<T>* X = spectrum_.ptr();
    std::complex<T>* Y = oriented_.ptr();
    parallelFor(Pk, threads, 1, [&](int64_t k0, int64_t k1) {
        std::array<int64_t, 3> q{};
        for (int64_t qk = k0; qk < k1; ++qk)
            for (int64_t qj = 0; qj < Pj; ++qj)
                for (int64_t qi = 0; qi < Ih; ++qi) {
                    q[std::size_t(perm[0])] = qi;
                    q[std::size_t(perm[1])] = qj;
                    q[std::size_t(perm[2])] = qk;
                    std::complex<T> v;
                    if (2 * q[0] <= P[0]) {
                        v = X[std::size_t((q[2] * P[1] + q[1]) * Sx + q[0])];
                    } else {  // not stored: the conjugate of the mirror bin
                        const int64_t m0 = P[0] - q[0], m1 = (P[1] - q[1]) % P[1],
                                      m2 = (P[2] - q[2]) % P[2];
                        v = std::conj(X[std::size_t((m2 * P[1] + m1) * Sx + m0)]);
                    }
                    Y[std::size_t((qk * Pj + qj) * Ih + qi)] = v;
                }
    });
    return oriented_;
}

template <typename T>
std::vector<std::complex<T>> kDerivativeRamp(int64_t Kr, int64_t Pk) {
    std::vector<std::complex<T>> ramp = spectral::derivativeFactors<T>(Kr, Pk);
    if (Pk % 2 == 0 && Kr > Pk) {  // the split halves of the original Nyquist bin
        ramp[std::size_t(Pk / 2)] = 0;
        ramp[std::size_t(Kr - Pk / 2)] = 0;
    }
    return ramp;
}

template <typename T>
void kResample(const spectral::Spectrum<T>& in, int64_t Kr, bool derivative,
               spectral::Spectrum<T>& out, int threads, KResampleTimes* times) {
    const spectral::SpectrumShape outShape = in.shape.withLength(2, Kr);
    const int64_t Pk = in.shape.n[2];
    Timer t;
    if (out.shape != outShape || out.data.size() != std::size_t(outShape.storedSize()))
        out = spectral::Spectrum<T>(outShape);
    if (Kr >= Pk)
        spectral::zeroPad(in.ptr(), in.shape, 2, Kr, out.ptr());
    else
        spectral::crop(in.ptr(), in.shape, 2, Kr, out.ptr());
    if (times) times->padMs += t.ms();
    if (derivative) {
        t.reset();
        const std::vector<std::complex<T>> ramp = kDerivativeRamp<T>(Kr, Pk);
        spectral::multiplyAlongAxis(out.ptr(), out.shape, 2, ramp.data());
        if (times) times->deriveMs += t.ms();
    }
    t.reset();
    spectral::transformAxes(out, 4u, spectral::FftKind::Backward, threads);
    if (times) times->inverseMs += t.ms();
}

template class FourierVolume<float>;
template class FourierVolume<double>;
template std::vector<std::complex<float>> kDerivativeRamp<float>(int64_t, int64_t);
template std::vector<std::complex<double>> kDerivativeRamp<double>(int64_t, int64_t);
template void kResample<float>(const spectral::Spectrum<float>&, int64_t, bool,
                               spectral::Spectrum<float>&, int, KResampleTimes*);
template void kResample<double>(const spectral::Spectrum<double>&, int64_t, bool,
                                spectral::Spectrum<double>&, int, KResampleTimes*);

}  // namespace fsw
