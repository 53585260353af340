// The geometry of one Fourier-domain shear-warp frame, shared by the CPU and OpenCL
// pipelines: slice count after K resampling, zoomed slice sizes, and per slice the integer
// placement, the sub-pixel phase shift and the valid (non-wrap-around) output ranges.
//
// Coordinates. The volume carries a zero border of b voxels on every side before the 3D
// FFT, so the padded lengths are P = N + 2b and original index i sits at padded index i + b.
// K resampling makes Kr slices at padded positions kp = s dk (dk = Pk / Kr); only those with
// original position k = kp - b in [0, K-1] are kept (the rest interpolate across the
// periodic wrap-around). A slice is zero-padded from Pi x Pj to Iz x Jz (zoom z = Iz / Pi
// along i); zoomed sample t holds padded position t / z. Intermediate pixel U holds sheared
// position u = U / z (u = i + offsetI(k), as in the classic renderer), so
// U = t + (offsetI(k) - b) z: an integer placement n plus a phase shift by the fraction f.
#pragma once
#include <cstdint>
#include <vector>

#include "fsw/factorization.hpp"

namespace fsw {

struct FourierSliceAxis {
    int n = 0;            // intermediate pixel U = t + n
    double f = 0;         // phase shift in zoomed samples, in [0, 1): y(t) = x(t - f)
    int t0 = 0, t1 = -1;  // valid zoomed output samples t0..t1 (inclusive)
};

struct FourierSlice {
    int index = 0;  // slice of the K-resampled volume, 0..Kr-1
    double k = 0;   // original k position (voxel units)
    FourierSliceAxis i, j;
};

struct FourierFrame {
    ShearWarp sw;
    int border = 0;
    int64_t I = 0, J = 0, K = 0;        // original lengths along i, j, k
    int64_t Pi = 0, Pj = 0, Pk = 0;     // with the border
    int64_t Kr = 0;                     // slices after K resampling
    double dk = 1;                      // slice spacing (voxels along k)
    int64_t Iz = 0, Jz = 0;             // zoomed slice lengths
    double zi = 1, zj = 1;              // actual zoom Iz / Pi, Jz / Pj
    int W = 0, H = 0;                   // zoomed intermediate image
    double sampleDistanceVoxels = 0;    // along the ray between kept slices
    double sampleDistancePhysical = 0;  // same with the spacing
    std::vector<FourierSlice> slices;   // front to back
};

// The automatic zoom: the warp's magnification (output pixels per sheared-space voxel along
// the least foreshortened direction, its largest singular value), rounded up to a tenth,
// clamped to [1, 8].
double autoZoom(const ShearWarp& sw);

// Plans a frame for a factorized view. `step`: requested ray sampling distance in voxels
// (> 0); `zoom` >= 1 (0: autoZoom); lengths are rounded up to fast FFT lengths
// (spectral::fftLength; for another maxPrime the smallest maxPrime-smooth length). Throws
// InputError for bad values.
FourierFrame planFourierFrame(const ShearWarp& sw, int border, double step, double zoom,
                              int maxPrime = 7);

}  // namespace fsw
