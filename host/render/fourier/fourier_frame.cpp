// Frame geometry of the Fourier-domain shear-warp.
#include "render/fourier/fourier_frame.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "fsw/error.hpp"
#include "spectral/smooth.hpp"

namespace fsw {

namespace {

constexpr double kEps = 1e-9;

// maxPrime 7 (the default): the fast lengths of spectral::fftLength; otherwise the smallest
// maxPrime-smooth length (e.g. 13 for what clFFT accepts).
int64_t fftLength(int64_t n, int maxPrime) {
    return maxPrime == 7 ? spectral::fftLength(n) : spectral::nextSmooth(n, maxPrime);
}

// Placement and valid range along one axis for a slice whose sheared offset is `offset`.
FourierSliceAxis placeAxis(double offset, int border, int64_t n, double z, int64_t nz, int size) {
    FourierSliceAxis a;
    const double shift = (offset - border) * z;
    double fl = std::floor(shift);
    double frac = shift - fl;
    if (frac > 1 - kEps) {
        fl += 1;
        frac = 0;
    }
    if (frac < kEps) frac = 0;
    a.n = int(fl);
    a.f = frac;
    // Zoomed sample t holds padded position (t - f) / z; keep original positions in [0, n-1].
    const double lo = border * z + frac, hi = double(n - 1 + border) * z + frac;
    a.t0 = std::max<int>(0, int(std::ceil(lo - kEps)));
    a.t1 = std::min<int>(int(nz - 1), int(std::floor(hi + kEps)));
    // And inside the intermediate image.
    a.t0 = std::max(a.t0, -a.n);
    a.t1 = std::min(a.t1, size - 1 - a.n);
    return a;
}

}  // namespace

double autoZoom(const ShearWarp& sw) {
    // The warp's largest singular value: its magnification along the least foreshortened
    // direction of the slice plane.
    const double a = sw.warp[0][0], b = sw.warp[0][1], c = sw.warp[1][0], d = sw.warp[1][1];
    const double S = a * a + b * b + c * c + d * d, D = a * d - b * c;
    const double sigma = std::sqrt(0.5 * (S + std::sqrt(std::max(0.0, S * S - 4 * D * D))));
    return std::clamp(std::ceil(sigma * 10 - 1e-9) / 10, 1.0, 8.0);
}

FourierFrame planFourierFrame(const ShearWarp& sw, int border, double step, double zoom,
                              int maxPrime) {
    if (zoom == 0) zoom = autoZoom(sw);
    if (!(step > 0) || !std::isfinite(step)) {
        std::ostringstream m;
        m << "fourier step is " << step << " (expected a positive ray sampling distance in voxels)";
        throw InputError(m.str());
    }
    if (!(zoom >= 1) || !std::isfinite(zoom) || zoom > 64) {
        std::ostringstream m;
        m << "fourier zoom is " << zoom << " (expected 1..64 pixels per voxel, or 0: automatic)";
        throw InputError(m.str());
    }
    if (border < 0 || border > 64)
        throw InputError("fourier border is " + std::to_string(border) +
                         " (expected 0..64 voxels)");
    FourierFrame f;
    f.sw = sw;
    f.border = border;
    f.I = sw.permDims[0];
    f.J = sw.permDims[1];
    f.K = sw.permDims[2];
    f.Pi = f.I + 2 * border;
    f.Pj = f.J + 2 * border;
    f.Pk = f.K + 2 * border;
    const double s = sw.sampleDistanceVoxels();
    const double want = std::ceil(double(f.Pk) * s / step - kEps);
    if (want > 1e6) {
        std::ostringstream m;
        m << "fourier step " << step << " needs " << want << " slices along the ray (at most 1e6)";
        throw InputError(m.str());
    }
    f.Kr = fftLength(std::max<int64_t>(1, int64_t(want)), maxPrime);
    f.dk = double(f.Pk) / double(f.Kr);
    f.Iz = fftLength(std::max<int64_t>(f.Pi, std::llround(zoom * double(f.Pi))), maxPrime);
    f.Jz = fftLength(std::max<int64_t>(f.Pj, std::llround(zoom * double(f.Pj))), maxPrime);
    f.zi = double(f.Iz) / double(f.Pi);
    f.zj = double(f.Jz) / double(f.Pj);
    // The sheared footprint spans [0, (I-1) + |s_i| (K-1)] (continuous, unlike the classic
    // renderer's whole-pixel interWidth).
    const double kMax = double(f.K - 1);
    f.W = int(std::floor((double(f.I - 1) + std::abs(sw.si) * kMax) * f.zi + kEps)) + 1;
    f.H = int(std::floor((double(f.J - 1) + std::abs(sw.sj) * kMax) * f.zj + kEps)) + 1;
    f.sampleDistanceVoxels = s * f.dk;
    f.sampleDistancePhysical = sw.sampleDistancePhysical() * f.dk;

    for (int64_t r = 0; r < f.Kr; ++r) {
        const double k = double(r) * f.dk - border;
        if (k < -kEps || k > double(f.K - 1) + kEps) continue;  // wrap-around slices
        FourierSlice sl;
        sl.index = int(r);
        sl.k = std::clamp(k, 0.0, double(f.K - 1));
        sl.i = placeAxis(sw.offsetI(sl.k), border, f.I, f.zi, f.Iz, f.W);
        sl.j = placeAxis(sw.offsetJ(sl.k), border, f.J, f.zj, f.Jz, f.H);
        f.slices.push_back(sl);
    }
    if (!sw.frontIsK0) std::reverse(f.slices.begin(), f.slices.end());
    return f;
}

}  // namespace fsw
