// Per-slice stages of the Fourier-domain shear-warp (CPU).
#include "render/fourier/fourier_slices.hpp"

#include <algorithm>
#include <cmath>

#include "spectral/factors.hpp"
#include "spectral/spectrum.hpp"
#include "util/timer.hpp"

namespace fsw {

using spectral::binIndex;
using spectral::signedIndex;

void SliceStageTimes::add(const SliceStageTimes& o) {
    padMs += o.padMs;
    phaseMs += o.phaseMs;
    deriveMs += o.deriveMs;
    inverseMs += o.inverseMs;
    columnPasses += o.columnPasses;
    rows += o.rows;
}

ZoomMap ZoomMap::make(const FourierFrame& f) {
    constexpr double kTwoPi = 6.283185307179586476925286766559;
    ZoomMap m;
    const int64_t Pi = f.Pi, Pj = f.Pj;
    m.cols = Pi / 2 + 1;
    m.colWeight.assign(std::size_t(m.cols), 1.0);
    m.rampI.resize(std::size_t(m.cols));
    for (int64_t c = 0; c < m.cols; ++c) {
        const bool nyquist = Pi % 2 == 0 && 2 * c == Pi;
        if (nyquist && f.Iz > Pi) m.colWeight[std::size_t(c)] = 0.5;
        m.rampI[std::size_t(c)] = nyquist ? 0.0 : kTwoPi * double(c) / double(Pi);
    }
    for (int64_t q = 0; q < Pj; ++q) {
        const int64_t xi = signedIndex(q, Pj);
        const bool nyquist = Pj % 2 == 0 && 2 * xi == Pj;
        const double ramp = nyquist ? 0.0 : kTwoPi * double(xi) / double(Pj);
        if (f.Jz == Pj) {
            m.rows.push_back({q, q, 1.0});
            m.rampJ.push_back(ramp);
        } else if (!nyquist) {
            m.rows.push_back({q, binIndex(xi, f.Jz), 1.0});
            m.rampJ.push_back(ramp);
        } else {  // split the Nyquist bin into halves at +Pj/2 and -Pj/2
            m.rows.push_back({q, Pj / 2, 0.5});
            m.rows.push_back({q, f.Jz - Pj / 2, 0.5});
            m.rampJ.push_back(0.0);
            m.rampJ.push_back(0.0);
        }
    }
    return m;
}

template <typename T>
SliceSynthesizer<T>::SliceSynthesizer(const FourierFrame& f, const ZoomMap& map,
                                      const spectral::PrunedSliceInverse<T>& inverse, double scale,
                                      const std::complex<T>* density, const std::complex<T>* dk,
                                      const HalfMixedVolume* dkHalf)
    : f_(f),
      map_(map),
      inv_(inverse),
      scale_(scale),
      density_(density),
      dk_(dk),
      dkHalf_(dk ? nullptr : dkHalf) {
    phI_.resize(std::size_t(map.cols));
    phJ_.resize(map.rows.size());
    for (auto& b : buf_) b.resize(std::size_t(map.cols * f.Jz));
    scratch_.resize(std::size_t(f.Iz / 2 + 1));
}

template <typename T>
void SliceSynthesizer<T>::setShift(const FourierSlice& s) {
    for (int64_t c = 0; c < map_.cols; ++c)
        phI_[std::size_t(c)] = std::complex<T>(spectral::phaseShiftFactor(c, f_.Iz, s.i.f));
    for (std::size_t t = 0; t < map_.rows.size(); ++t)
        phJ_[t] = std::complex<T>(spectral::phaseShiftFactor(map_.rows[t].dst, f_.Jz, s.j.f));
}

template <typename T>
void SliceSynthesizer<T>::pad(const std::complex<T>* src, Channel c) {
    Timer t;
    auto& B = buf_[c];
    std::fill(B.begin(), B.end(), std::complex<T>(0));
    const int64_t cols = map_.cols;
    for (const ZoomMap::Target& r : map_.rows) {
        const std::complex<T>* s = src + r.src * cols;
        std::complex<T>* d = B.data() + r.dst * cols;
        const double w = r.weight * scale_;
        for (int64_t q = 0; q < cols; ++q) d[q] = s[q] * T(w * map_.colWeight[std::size_t(q)]);
    }
    times.padMs += t.ms();
}

template <typename T>
void SliceSynthesizer<T>::pad(const HalfMixedVolume& src, int64_t k, Channel c) {
    Timer t;
    auto& B = buf_[c];
    std::fill(B.begin(), B.end(), std::complex<T>(0));
    for (const ZoomMap::Target& r : map_.rows)
        src.decodeRow(r.src, k, map_.cols, map_.colWeight.data(), r.weight * scale_,
                      B.data() + r.dst * map_.cols);
    times.padMs += t.ms();
}

template <typename T>
void SliceSynthesizer<T>::phaseShift(Channel c) {
    Timer t;
    auto& B = buf_[c];
    const int64_t cols = map_.cols;
    for (std::size_t r = 0; r < map_.rows.size(); ++r) {
        std::complex<T>* d = B.data() + map_.rows[r].dst * cols;
        const std::complex<T> pj = phJ_[r];
        for (int64_t q = 0; q < cols; ++q) d[q] *= phI_[std::size_t(q)] * pj;
    }
    times.phaseMs += t.ms();
}

template <typename T>
void SliceSynthesizer<T>::derive() {
    Timer t;
    const auto& B = buf_[Density];
    auto& Bi = buf_[DI];
    auto& Bj = buf_[DJ];
    std::fill(Bi.begin(), Bi.end(), std::complex<T>(0));
    std::fill(Bj.begin(), Bj.end(), std::complex<T>(0));
    const int64_t cols = map_.cols;
    for (std::size_t r = 0; r < map_.rows.size(); ++r) {
        const int64_t o = map_.rows[r].dst * cols;
        const T rj = T(map_.rampJ[r]);
        for (int64_t q = 0; q < cols; ++q) {
            const std::complex<T> v = B[std::size_t(o + q)];
            const T ri = T(map_.rampI[std::size_t(q)]);
            Bi[std::size_t(o + q)] = {-v.imag() * ri, v.real() * ri};  // v * i ri
            Bj[std::size_t(o + q)] = {-v.imag() * rj, v.real() * rj};
        }
    }
    times.deriveMs += t.ms();
}

template <typename T>
void SliceSynthesizer<T>::inverse(Channel c, const std::vector<int>& rows, T* out,
                                  int64_t rowStride) {
    Timer t;
    inv_.columns(buf_[c].data());
    for (int r : rows) inv_.row(buf_[c].data(), r, scratch_.data(), out + r * rowStride);
    times.inverseMs += t.ms();
    times.columnPasses += 1;
    times.rows += int64_t(rows.size());
}

template <typename T>
void SliceSynthesizer<T>::begin(const FourierSlice& s) {
    index_ = s.index;
    setShift(s);
    pad(density_ + (int64_t(s.index) - first_) * map_.cols * f_.Pj, Density);
    phaseShift(Density);
    if (dk_ || dkHalf_) derive();
}

template <typename T>
void SliceSynthesizer<T>::density(const std::vector<int>& rows, T* out, int64_t rowStride) {
    inverse(Density, rows, out, rowStride);
}

template <typename T>
void SliceSynthesizer<T>::gradients(const std::vector<int>& rows, T* di, T* dj, T* dk,
                                    int64_t rowStride) {
    inverse(DI, rows, di, rowStride);
    inverse(DJ, rows, dj, rowStride);
    if (dk_)
        pad(dk_ + (int64_t(index_) - first_) * map_.cols * f_.Pj, DK);
    else
        pad(*dkHalf_, int64_t(index_) - first_, DK);
    phaseShift(DK);
    inverse(DK, rows, dk, rowStride);
}

template class SliceSynthesizer<float>;
template class SliceSynthesizer<double>;

}  // namespace fsw
