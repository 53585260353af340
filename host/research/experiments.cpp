// Zoom-error and shift-error experiments (thesis Figs. 6.6 and 6.9) on ML extended, z = 0.
#include "research/experiments.hpp"

#include <cmath>
#include <complex>
#include <stdexcept>

#include "fsw/generators.hpp"
#include "spectral/factors.hpp"
#include "spectral/resize.hpp"
#include "spectral/spectrum.hpp"

namespace fsw::experiments {

namespace {

ErrorTable makeTable(const char* experiment, const char* parameter) {
    ErrorTable t;
    t.experiment = experiment;
    t.parameter = parameter;
    for (Filter f : kAllFilters) {
        t.methods.push_back(filterName(f));
        t.labels.push_back(filterDisplayName(f, true));
    }
    t.methods.push_back("fd");
    t.labels.push_back("FD Method");
    return t;
}

// Real part of the double C2C inverse of X, divided by the product of its lengths.
std::vector<double> inverseReal(const spectral::Spectrum<double>& X) {
    const auto y = spectral::inverseFull(X);
    const double scale = 1.0 / double(X.shape.logicalSize());
    std::vector<double> out(y.size());
    for (std::size_t i = 0; i < y.size(); ++i) out[i] = y[i].real() * scale;
    return out;
}

// The analytic slice at the tensor grid xs x ys (voxel index coordinates, z = kSliceZ).
std::vector<double> analytic(const std::vector<double>& xs, const std::vector<double>& ys) {
    const MarschnerLobbField ml = MarschnerLobbField::extended();
    std::vector<double> v(xs.size() * ys.size());
    for (std::size_t j = 0; j < ys.size(); ++j)
        for (std::size_t i = 0; i < xs.size(); ++i)
            v[i + xs.size() * j] = ml.value({xs[i], ys[j], double(kSliceZ)});
    return v;
}

}  // namespace

std::vector<double> mlExtendedSliceZ0() {
    std::vector<double> idx(kSliceSize);
    for (int i = 0; i < kSliceSize; ++i) idx[i] = i;
    return analytic(idx, idx);
}

double rmsInside(const std::vector<double>& a, const std::vector<double>& b, int64_t m0, int64_t m1,
                 int64_t frame) {
    if (a.size() != std::size_t(m0 * m1) || b.size() != a.size())
        throw std::invalid_argument("rmsInside: sizes differ");
    if (frame < 0 || 2 * frame >= m0 || 2 * frame >= m1)
        throw std::invalid_argument("frame " + std::to_string(frame) +
                                    " leaves no samples of the " + std::to_string(m0) + " x " +
                                    std::to_string(m1) + " image");
    double s = 0;
    int64_t count = 0;
    for (int64_t j = frame; j < m1 - frame; ++j)
        for (int64_t i = frame; i < m0 - frame; ++i) {
            const double e = a[i + m0 * j] - b[i + m0 * j];
            s += e * e;
            ++count;
        }
    return std::sqrt(s / double(count));
}

ErrorTable zoomError(const ZoomErrorOptions& o) {
    ErrorTable t = makeTable("zoom-error", "zoom");
    const int64_t n = kSliceSize;
    const std::vector<double> slice = mlExtendedSliceZ0();
    const spectral::Spectrum<double> X = spectral::forwardFull(slice.data(), {n, n, 1});
    for (int z : o.factors) {
        if (z < 1) throw std::invalid_argument("zoomError: factor " + std::to_string(z));
        const int64_t m = n * z;
        const int64_t frame = o.frameUnit == FrameUnit::Fine ? o.frame : int64_t(o.frame) * z;
        const std::vector<double> pos = zoomPositions(n, m);
        const std::vector<double> ref = analytic(pos, pos);
        std::vector<double> row;
        for (Filter f : kAllFilters) {
            const auto out = resample2D(slice.data(), n, n, pos, pos, f, o.boundary);
            row.push_back(rmsInside(out, ref, m, m, frame));
        }
        const auto fd = inverseReal(spectral::resize(X, {m, m, 1}));
        row.push_back(rmsInside(fd, ref, m, m, frame));
        t.parameters.push_back(z);
        t.lengths.push_back(m);
        t.rms.push_back(row);
    }
    return t;
}

ErrorTable shiftError(const ShiftErrorOptions& o) {
    if (o.steps < 2) throw std::invalid_argument("shiftError: steps must be >= 2");
    ErrorTable t = makeTable("shift-error", "shift");
    const int64_t n = kSliceSize;
    const std::vector<double> slice = mlExtendedSliceZ0();
    const spectral::Spectrum<double> X = spectral::forwardFull(slice.data(), {n, n, 1});
    for (int k = 0; k < o.steps; ++k) {
        const double s = double(k) / double(o.steps - 1);
        const std::vector<double> pos = shiftPositions(n, s);
        const std::vector<double> ref = analytic(pos, pos);
        std::vector<double> row;
        for (Filter f : kAllFilters) {
            const auto out = resample2D(slice.data(), n, n, pos, pos, f, o.boundary);
            row.push_back(rmsInside(out, ref, n, n, o.frame));
        }
        spectral::Spectrum<double> Y = X;
        spectral::phaseShift(Y, 0, -s);
        spectral::phaseShift(Y, 1, -s);
        row.push_back(rmsInside(inverseReal(Y), ref, n, n, o.frame));
        t.parameters.push_back(s);
        t.lengths.push_back(n);
        t.rms.push_back(row);
    }
    return t;
}

}  // namespace fsw::experiments
