// Spatial-domain slice synthesis: separable Möller-filter resampling along k, i and j.
#include "render/fourier/spatial_slices.hpp"

#include <algorithm>
#include <cmath>

#include "util/parallel.hpp"
#include "util/timer.hpp"

namespace fsw {

template <typename T>
std::vector<T> orientVolume(const StackSource& source, const std::array<int, 3>& perm,
                            int threads) {
    const Dims& dims = source.dims;
    const int64_t I = dims[perm[0]], J = dims[perm[1]], K = dims[perm[2]];
    const int64_t objStride[3] = {1, dims[0], dims[0] * dims[1]};
    const int64_t si = objStride[perm[0]], sj = objStride[perm[1]], sk = objStride[perm[2]];
    std::vector<T> out(std::size_t(I * J * K));
    parallelFor(K, threads, 1, [&](int64_t k0, int64_t k1) {
        for (int64_t k = k0; k < k1; ++k)
            for (int64_t j = 0; j < J; ++j) {
                T* dst = &out[std::size_t(I * (j + J * k))];
                const std::size_t row = std::size_t(sk * k + sj * j);
                if (source.coded()) {
                    const uint8_t* src = source.codes.data() + row;
                    for (int64_t i = 0; i < I; ++i) dst[i] = T(source.codeValues[src[si * i]]);
                } else {
                    const float* src = source.normalized.data() + row;
                    for (int64_t i = 0; i < I; ++i) dst[i] = T(src[si * i]);
                }
            }
    });
    return out;
}

template <typename T>
SpatialSliceSynthesizer<T>::SpatialSliceSynthesizer(const FourierFrame& f, Filter filter,
                                                    const T* volume, bool gradients)
    : f_(f),
      filter_(filter),
      taps_(filterSupport(filter)),
      margin_(filterRadius(filter) + 1),
      vol_(volume),
      grad_(gradients) {
    planeStride_ = f.I + 2 * margin_;
    plane_.assign(std::size_t(planeStride_ * f.J), T(0));
    rowsV_.assign(std::size_t(f.J * f.Iz), T(0));
    if (grad_) {
        planeK_.assign(plane_.size(), T(0));
        rowsD_.assign(rowsV_.size(), T(0));
        rowsK_.assign(rowsV_.size(), T(0));
    }
}

template <typename T>
void SpatialSliceSynthesizer<T>::axisWeights(const FourierSliceAxis& a, int64_t n, double z,
                                             Axis& out, bool deriv) const {
    const int R = filterRadius(filter_);
    out.t0 = a.t0;
    out.t1 = a.t1;
    const std::size_t count = std::size_t(std::max(0, a.t1 - a.t0 + 1));
    out.first.resize(count);
    out.w.resize(count * std::size_t(taps_));
    out.dw.resize(deriv ? out.w.size() : 0);
    for (int t = a.t0; t <= a.t1; ++t) {
        // Original position of zoomed sample t (padded position (t - f) / z, less the border);
        // the frame keeps it in [0, n - 1], the clamp only guards the tap range.
        const double x = std::clamp((double(t) - a.f) / z - f_.border, -1.0, double(n));
        const int base = int(std::floor(x)) - R + 1;
        const std::size_t q = std::size_t(t - a.t0);
        out.first[q] = base;
        for (int e = 0; e < taps_; ++e) {
            const double d = x - double(base + e);
            out.w[q * std::size_t(taps_) + std::size_t(e)] = T(filterValue(filter_, d));
            if (deriv)
                out.dw[q * std::size_t(taps_) + std::size_t(e)] = T(filterDerivative(filter_, d));
        }
    }
}

template <typename T>
void SpatialSliceSynthesizer<T>::begin(const FourierSlice& s) {
    Timer tk;
    const int64_t I = f_.I, J = f_.J, K = f_.K;
    const int R = filterRadius(filter_);
    std::fill(plane_.begin(), plane_.end(), T(0));
    if (grad_) std::fill(planeK_.begin(), planeK_.end(), T(0));
    const int base = int(std::floor(s.k)) - R + 1;
    for (int e = 0; e < taps_; ++e) {
        const int64_t m = base + e;
        if (m < 0 || m >= K) continue;
        const double d = s.k - double(m);
        const T w = T(filterValue(filter_, d));
        const T dw = grad_ ? T(filterDerivative(filter_, d)) : T(0);
        const T* src = vol_ + I * J * m;
        for (int64_t j = 0; j < J; ++j) {
            T* p = plane_.data() + j * planeStride_ + margin_;
            const T* r = src + j * I;
            if (w != T(0))
                for (int64_t i = 0; i < I; ++i) p[i] += w * r[i];
            if (grad_ && dw != T(0)) {
                T* q = planeK_.data() + j * planeStride_ + margin_;
                for (int64_t i = 0; i < I; ++i) q[i] += dw * r[i];
            }
        }
    }
    times.padMs += tk.ms();
    Timer tf;
    axisWeights(s.i, I, f_.zi, ai_, grad_);
    axisWeights(s.j, J, f_.zj, aj_, grad_);
    filterI(plane_.data(), ai_.w, rowsV_.data());
    gradReady_ = false;
    times.inverseMs += tf.ms();
}

template <typename T>
void SpatialSliceSynthesizer<T>::filterI(const T* plane, const std::vector<T>& w, T* out) const {
    const int64_t Iz = f_.Iz;
    for (int64_t j = 0; j < f_.J; ++j) {
        const T* row = plane + j * planeStride_ + margin_;
        T* o = out + j * Iz;
        for (int t = ai_.t0; t <= ai_.t1; ++t) {
            const std::size_t q = std::size_t(t - ai_.t0);
            const T* x = row + ai_.first[q];
            const T* wq = &w[q * std::size_t(taps_)];
            T sum = 0;
            for (int e = 0; e < taps_; ++e) sum += wq[e] * x[e];
            o[t] = sum;
        }
    }
}

template <typename T>
void SpatialSliceSynthesizer<T>::filterJ(const T* src, const std::vector<T>& w, int t,
                                         T* out) const {
    const int64_t Iz = f_.Iz;
    const int a = ai_.t0, b = ai_.t1;
    std::fill(out + a, out + b + 1, T(0));
    const std::size_t q = std::size_t(t - aj_.t0);
    for (int e = 0; e < taps_; ++e) {
        const int64_t m = aj_.first[q] + e;
        const T we = w[q * std::size_t(taps_) + std::size_t(e)];
        if (m < 0 || m >= f_.J || we == T(0)) continue;
        const T* r = src + m * Iz;
        for (int x = a; x <= b; ++x) out[x] += we * r[x];
    }
}

template <typename T>
void SpatialSliceSynthesizer<T>::density(const std::vector<int>& rows, T* out, int64_t rowStride) {
    Timer t;
    for (int r : rows) filterJ(rowsV_.data(), aj_.w, r, out + r * rowStride);
    times.inverseMs += t.ms();
    times.rows += int64_t(rows.size());
}

template <typename T>
void SpatialSliceSynthesizer<T>::gradients(const std::vector<int>& rows, T* di, T* dj, T* dk,
                                           int64_t rowStride) {
    Timer t;
    if (!gradReady_) {
        filterI(plane_.data(), ai_.dw, rowsD_.data());
        filterI(planeK_.data(), ai_.w, rowsK_.data());
        gradReady_ = true;
    }
    for (int r : rows) {
        filterJ(rowsD_.data(), aj_.w, r, di + r * rowStride);
        filterJ(rowsV_.data(), aj_.dw, r, dj + r * rowStride);
        filterJ(rowsK_.data(), aj_.w, r, dk + r * rowStride);
    }
    times.inverseMs += t.ms();
    times.rows += 3 * int64_t(rows.size());
}

template std::vector<float> orientVolume<float>(const StackSource&, const std::array<int, 3>&, int);
template std::vector<double> orientVolume<double>(const StackSource&, const std::array<int, 3>&,
                                                  int);
template class SpatialSliceSynthesizer<float>;
template class SpatialSliceSynthesizer<double>;

}  // namespace fsw
