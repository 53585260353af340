// Separable resampling with the Möller filters: per output position, the 2R weights of the
// input samples floor(x) - R + 1 .. floor(x) + R, applied along x and then along y.
#include <cmath>
#include <stdexcept>
#include <string>

#include "fsw/filters.hpp"
#include "research/resample.hpp"

namespace fsw {

namespace {

// The input samples and weights of every output position along one axis.
struct AxisWeights {
    int taps = 0;
    std::vector<int64_t> first;  // first input index (may lie outside [0, n))
    std::vector<double> w;       // taps weights per position
};

AxisWeights axisWeights(const std::vector<double>& x, Filter f, KernelPart part) {
    AxisWeights a;
    const int r = filterRadius(f);
    a.taps = 2 * r;
    a.first.resize(x.size());
    a.w.resize(x.size() * std::size_t(a.taps));
    for (std::size_t j = 0; j < x.size(); ++j) {
        if (!(std::abs(x[j]) <= 1e15))  // also NaN and Inf; keeps floor(x) in int64_t
            throw std::invalid_argument("resample: position " + std::to_string(j) + " (" +
                                        std::to_string(x[j]) + ") is not a finite value in " +
                                        "[-1e15, 1e15]");
        const int64_t base = int64_t(std::floor(x[j])) - r + 1;
        a.first[j] = base;
        for (int k = 0; k < a.taps; ++k) {
            const double t = x[j] - double(base + k);
            a.w[j * a.taps + k] =
                part == KernelPart::Value ? filterValue(f, t) : filterDerivative(f, t);
        }
    }
    return a;
}

// Input index for a tap, or -1 where the zero boundary gives 0.
inline int64_t tapIndex(int64_t i, int64_t n, Boundary b) {
    if (i >= 0 && i < n) return i;
    if (b == Boundary::Zero) return -1;
    return i < 0 ? 0 : n - 1;
}

// out[j * stride] = sum_k w in[idx * inStride]: one axis of one line.
void applyLine(const double* in, int64_t n, int64_t inStride, const AxisWeights& a, Boundary b,
               double* out, int64_t outStride) {
    const std::size_t m = a.first.size();
    for (std::size_t j = 0; j < m; ++j) {
        double s = 0;
        const double* w = &a.w[j * a.taps];
        for (int k = 0; k < a.taps; ++k) {
            const int64_t i = tapIndex(a.first[j] + k, n, b);
            if (i >= 0) s += w[k] * in[i * inStride];
        }
        out[int64_t(j) * outStride] = s;
    }
}

void checkSize(int64_t n, const char* what) {
    if (n < 1) throw std::invalid_argument(std::string("resample: ") + what + " must be >= 1");
}

}  // namespace

std::vector<double> resample1D(const double* in, int64_t n, const std::vector<double>& x, Filter f,
                               Boundary boundary, KernelPart part) {
    checkSize(n, "n");
    const AxisWeights a = axisWeights(x, f, part);
    std::vector<double> out(x.size());
    applyLine(in, n, 1, a, boundary, out.data(), 1);
    return out;
}

std::vector<double> resample2D(const double* in, int64_t nx, int64_t ny,
                               const std::vector<double>& xs, const std::vector<double>& ys,
                               Filter f, Boundary boundary, KernelPart partX, KernelPart partY) {
    checkSize(nx, "nx");
    checkSize(ny, "ny");
    const AxisWeights ax = axisWeights(xs, f, partX), ay = axisWeights(ys, f, partY);
    const int64_t mx = int64_t(xs.size()), my = int64_t(ys.size());
    // Along x: ny rows of mx samples.
    std::vector<double> rows(static_cast<std::size_t>(mx * ny));
    for (int64_t j = 0; j < ny; ++j)
        applyLine(in + j * nx, nx, 1, ax, boundary, rows.data() + j * mx, 1);
    // Along y: mx columns of my samples.
    std::vector<double> out(static_cast<std::size_t>(mx * my));
    for (int64_t i = 0; i < mx; ++i)
        applyLine(rows.data() + i, ny, mx, ay, boundary, out.data() + i, mx);
    return out;
}

std::vector<double> zoomPositions(int64_t n, int64_t m) {
    checkSize(n, "n");
    checkSize(m, "m");
    std::vector<double> t(static_cast<std::size_t>(m));
    for (int64_t j = 0; j < m; ++j) t[j] = double(j * n) / double(m);
    return t;
}

std::vector<double> shiftPositions(int64_t n, double s) {
    checkSize(n, "n");
    std::vector<double> t(static_cast<std::size_t>(n));
    for (int64_t i = 0; i < n; ++i) t[i] = double(i) + s;
    return t;
}

std::vector<double> zoom2D(const double* in, int64_t nx, int64_t ny, int64_t mx, int64_t my,
                           Filter f, Boundary boundary, KernelPart partX, KernelPart partY) {
    return resample2D(in, nx, ny, zoomPositions(nx, mx), zoomPositions(ny, my), f, boundary, partX,
                      partY);
}

std::vector<double> shift2D(const double* in, int64_t nx, int64_t ny, double sx, double sy,
                            Filter f, Boundary boundary, KernelPart partX, KernelPart partY) {
    return resample2D(in, nx, ny, shiftPositions(nx, sx), shiftPositions(ny, sy), f, boundary,
                      partX, partY);
}

}  // namespace fsw
