// The view-order Fourier frame's spectrum and mixed-domain slices (view_order.hpp).
#include "render/fourier/view_order.hpp"

#include <algorithm>

#include "spectral/factors.hpp"
#include "spectral/fftw_plans.hpp"
#include "spectral/resize.hpp"
#include "util/parallel.hpp"
#include "util/timer.hpp"

namespace fsw {

namespace {

using spectral::Dims3;

// The bordered volume in (i, j, k) order into `real` (rows of `rowStride` reals; the rest of
// the buffer stays zero, as made).
template <typename T>
void readOriented(const StackSource& src, int64_t b, const std::array<int, 3>& perm, const Dims3& P,
                  int64_t rowStride, T* real, int threads) {
    const Dims& d = src.dims;
    const std::array<int64_t, 3> stride{1, d[0], d[0] * d[1]};
    const auto along = [&](int a) { return std::size_t(perm[std::size_t(a)]); };
    const int64_t ni = d[along(0)], nj = d[along(1)], nk = d[along(2)];
    const int64_t si = stride[along(0)], sj = stride[along(1)], sk = stride[along(2)];
    parallelFor(nk, threads, 1, [&](int64_t k0, int64_t k1) {
        for (int64_t k = k0; k < k1; ++k)
            for (int64_t j = 0; j < nj; ++j) {
                T* dst = real + ((k + b) * P[1] + j + b) * rowStride + b;
                const int64_t at = k * sk + j * sj;
                if (src.coded()) {
                    const uint8_t* c = src.codes.data() + at;
                    for (int64_t i = 0; i < ni; ++i) dst[i] = T(src.codeValues[c[i * si]]);
                } else {
                    const float* v = src.normalized.data() + at;
                    for (int64_t i = 0; i < ni; ++i) dst[i] = T(v[i * si]);
                }
            }
    });
}

// Row j of every slice of `X` (Pk slices of `plane` bins, rows of `cols`) resized along k to
// Kr bins with the factor Kr / Pk: row q of `out` (Kr rows of cols) from padSource or
// cropSource (the fold of the Nyquist pair).
template <typename T>
void resizedRow(const std::complex<T>* X, int64_t plane, int64_t cols, int64_t j, int64_t Pk,
                int64_t Kr, std::complex<T>* out) {
    const double f = double(Kr) / double(Pk);
    for (int64_t q = 0; q < Kr; ++q) {
        std::complex<T>* d = out + q * cols;
        int64_t bin = q, fold = -1;
        double w = f;
        if (Kr > Pk) {
            const spectral::PadSource p = spectral::padSource(q, Pk, Kr, spectral::Layout::Full);
            bin = p.bin;
            w *= p.weight;
        } else if (Kr < Pk) {
            const spectral::CropSource c = spectral::cropSource(q, Pk, Kr, spectral::Layout::Full);
            bin = c.bin;
            fold = c.foldBin;
        }
        if (bin < 0) {
            std::fill(d, d + cols, std::complex<T>(0));
            continue;
        }
        const std::complex<T>* s = X + bin * plane + j * cols;
        const T t = T(w);
        if (fold < 0) {
            for (int64_t i = 0; i < cols; ++i) d[i] = s[i] * t;
        } else {
            const std::complex<T>* s2 = X + fold * plane + j * cols;
            for (int64_t i = 0; i < cols; ++i) d[i] = (s[i] + s2[i]) * t;
        }
    }
}

}  // namespace

template <typename T>
void orientedSpectrum(const StackSource& source, int border, SpectralWindow window,
                      const std::array<int, 3>& perm, spectral::Spectrum<T>& out, int threads,
                      ViewOrderTimes* times) {
    out = spectral::Spectrum<T>();
    Timer t;
    const int64_t b = border;
    const Dims& dims = source.dims;
    const Dims3 P{dims[std::size_t(perm[0])] + 2 * b, dims[std::size_t(perm[1])] + 2 * b,
                  dims[std::size_t(perm[2])] + 2 * b};
    spectral::FftDesc d;
    d.kind = spectral::FftKind::R2C;
    d.precision = spectral::precisionOf<T>();
    d.dims = P;
    d.axes = 7u;
    d.inPlace = true;
    d.threads = threads;
    // Planned before the spectrum is made: a new plan is made on scratch arrays of its size.
    const std::shared_ptr<const spectral::FftPlan> plan = spectral::getPlan(d);
    spectral::SpectrumShape shape;
    shape.n = P;
    shape.layout = spectral::Layout::Half;
    out = spectral::Spectrum<T>(shape);
    T* real = reinterpret_cast<T*>(out.ptr());
    readOriented(source, b, perm, P, 2 * shape.storedLength(0), real, threads);
    ViewOrderTimes lt;
    lt.readMs = t.ms();
    t.reset();
    plan->execute(real, out.ptr());
    lt.fftMs = t.ms();
    t.reset();
    if (window != SpectralWindow::Rectangular)
        for (int a = 0; a < 3; ++a) spectral::applyWindow(out, a, toSpectralWindow(window));
    lt.windowMs = t.ms();
    if (times) *times = lt;
}

std::vector<SliceGroup> sliceGroups(const FourierFrame& f, int batch, int groups) {
    const int n = int(f.slices.size());
    const int batches = (n + batch - 1) / batch;
    const int g = std::max(1, std::min(groups, batches));
    const int perGroup = (batches + g - 1) / g * batch;
    std::vector<SliceGroup> out;
    for (int first = 0; first < n; first += perGroup) {
        SliceGroup lg;
        lg.first = first;
        lg.end = std::min(n, first + perGroup);
        lg.k0 = INT64_MAX;
        lg.k1 = 0;
        for (int s = lg.first; s < lg.end; ++s) {
            lg.k0 = std::min<int64_t>(lg.k0, f.slices[std::size_t(s)].index);
            lg.k1 = std::max<int64_t>(lg.k1, f.slices[std::size_t(s)].index + 1);
        }
        out.push_back(lg);
    }
    return out;
}

int64_t mostGroupSlices(const std::vector<SliceGroup>& groups) {
    int64_t most = 0;
    for (const SliceGroup& g : groups) most = std::max(most, g.k1 - g.k0);
    return most;
}

uint64_t viewOrderFrameBytes(const FourierFrame& f, const std::vector<SliceGroup>& groups,
                             Derivative derivative, int threads, uint64_t complexBytes) {
    const uint64_t cols = uint64_t(spectral::halfLength(f.Pi)), plane = cols * uint64_t(f.Pj);
    const uint64_t slices = uint64_t(mostGroupSlices(groups));
    uint64_t bytes = plane * uint64_t(f.Pk) * complexBytes + plane * slices * complexBytes;
    const uint64_t rowBuffers = derivative == Derivative::None ? 1 : 2;
    bytes += uint64_t(std::max(1, threads)) * rowBuffers * cols * uint64_t(f.Kr) * complexBytes;
    if (derivative == Derivative::Full) bytes += plane * slices * complexBytes;
    if (derivative == Derivative::Half)
        bytes += HalfMixedVolume::bytesFor(int64_t(cols), f.Pj, int64_t(slices));
    return bytes;
}

namespace {

// `X` given storage for `shape` (kept when it has room) and that shape.
template <typename T>
void reshape(spectral::Spectrum<T>& X, const spectral::SpectrumShape& shape) {
    if (X.data.size() < std::size_t(shape.storedSize())) {
        X = spectral::Spectrum<T>();
        X = spectral::Spectrum<T>(shape);
    }
    X.shape = shape;
}

}  // namespace

template <typename T>
void mixedSlices(const spectral::Spectrum<T>& spectrum, int64_t Kr, int64_t k0, int64_t k1,
                 spectral::Spectrum<T>& density, spectral::Spectrum<T>* dkFull,
                 HalfMixedVolume* dkHalf, int threads, KResampleTimes* times) {
    Timer t;
    const spectral::SpectrumShape& in = spectrum.shape;
    const int64_t cols = in.storedLength(0), Pj = in.n[1], Pk = in.n[2], plane = cols * Pj;
    const int64_t n = k1 - k0;
    const spectral::SpectrumShape shape = in.withLength(2, n);
    reshape(density, shape);
    if (dkFull) reshape(*dkFull, shape);
    if (dkHalf) dkHalf->resize(cols, Pj, n);
    const bool dk = dkFull || dkHalf;
    const std::vector<std::complex<T>> ramp =
        dk ? kDerivativeRamp<T>(Kr, Pk) : std::vector<std::complex<T>>();
    spectral::FftDesc d;
    d.kind = spectral::FftKind::Backward;
    d.precision = spectral::precisionOf<T>();
    d.dims = {cols, Kr, 1};
    d.axes = 2u;
    d.inPlace = true;
    const std::shared_ptr<const spectral::FftPlan> plan = spectral::getPlan(d);
    const std::complex<T>* X = spectrum.ptr();
    std::complex<T>* D = density.ptr();
    std::complex<T>* DK = dkFull ? dkFull->ptr() : nullptr;
    const int workers = std::max(1, std::min<int>(threads, int(Pj)));
    parallelFor(workers, workers, 1, [&](int64_t w0, int64_t w1) {
        spectral::AlignedVector<std::complex<T>> row(std::size_t(cols * Kr));
        spectral::AlignedVector<std::complex<T>> drow(dk ? row.size() : 0);
        for (int64_t w = w0; w < w1; ++w)
            for (int64_t j = w; j < Pj; j += workers) {
                resizedRow(X, plane, cols, j, Pk, Kr, row.data());
                if (dk) {
                    for (int64_t q = 0; q < Kr; ++q) {
                        const std::complex<T> f = ramp[std::size_t(q)];
                        const std::complex<T>* s = row.data() + q * cols;
                        std::complex<T>* r = drow.data() + q * cols;
                        for (int64_t i = 0; i < cols; ++i) r[i] = s[i] * f;
                    }
                    plan->execute(drow.data(), drow.data());
                    if (dkHalf)
                        for (int64_t i = 0; i < cols; ++i)
                            dkHalf->storeColumn(i, j, drow.data() + k0 * cols + i, cols);
                    else
                        for (int64_t k = k0; k < k1; ++k)
                            std::copy(drow.data() + k * cols, drow.data() + (k + 1) * cols,
                                      DK + (k - k0) * plane + j * cols);
                }
                plan->execute(row.data(), row.data());
                for (int64_t k = k0; k < k1; ++k)
                    std::copy(row.data() + k * cols, row.data() + (k + 1) * cols,
                              D + (k - k0) * plane + j * cols);
            }
    });
    if (times) times->inverseMs += t.ms();
}

template void orientedSpectrum<float>(const StackSource&, int, SpectralWindow,
                                      const std::array<int, 3>&, spectral::Spectrum<float>&, int,
                                      ViewOrderTimes*);
template void orientedSpectrum<double>(const StackSource&, int, SpectralWindow,
                                       const std::array<int, 3>&, spectral::Spectrum<double>&, int,
                                       ViewOrderTimes*);
template void mixedSlices<float>(const spectral::Spectrum<float>&, int64_t, int64_t, int64_t,
                                 spectral::Spectrum<float>&, spectral::Spectrum<float>*,
                                 HalfMixedVolume*, int, KResampleTimes*);
template void mixedSlices<double>(const spectral::Spectrum<double>&, int64_t, int64_t, int64_t,
                                  spectral::Spectrum<double>&, spectral::Spectrum<double>*,
                                  HalfMixedVolume*, int, KResampleTimes*);

}  // namespace fsw
