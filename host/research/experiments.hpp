// The thesis's slice-resampling quality experiments (ch. 6.2.1 and 6.2.2) on the z = 0 slice
// of Marschner-Lobb extended: zoom by zero padding vs the Möller filters (Fig. 6.6) and
// sub-sample shift by phase shift vs the filters (Fig. 6.9), as RMS errors against the
// analytic function. Shared by fsw-bench (zoom-error, shift-error) and the tests.
//
// The slice: 41 x 41 samples s[i, j] = f(i, j, 20) of MarschnerLobbField::extended() in voxel
// index coordinates (z = -1 + 20 * 0.05 = 0). The Fourier method is the double C2C reference
// path of host/spectral (forwardFull, zeroPad / phaseShift, inverseFull, divided by the
// product of the output lengths), i.e. periodic band-limited interpolation of the 41 x 41
// samples; the filters use fsw::resample2D with the chosen boundary (thesis: zero).
//
// RMS: sqrt(mean(e^2)) over the samples inside the frame only (the thesis sets the frame to
// 0 and takes the RMS of the whole image, which scales every method by the same factor).
#pragma once
#include <string>
#include <vector>

#include "research/resample.hpp"

namespace fsw::experiments {

// The z = 0 slice of ML extended (voxel k = 20), x fastest.
constexpr int kSliceSize = 41;
constexpr int kSliceZ = 20;
std::vector<double> mlExtendedSliceZ0();

// One experiment's figures: rms[row][method], methods = every filter (kAllFilters order),
// then the Fourier-domain method "fd" (last).
struct ErrorTable {
    std::string experiment;            // "zoom-error" or "shift-error"
    std::string parameter;             // "zoom" or "shift"
    std::vector<std::string> methods;  // CLI names, then "fd"
    std::vector<std::string> labels;   // thesis names, then "FD Method"
    std::vector<double> parameters;    // zoom factor or shift (samples, in x and in y)
    std::vector<int64_t> lengths;      // output image length per row (zoom: 41 z; shift: 41)
    std::vector<std::vector<double>> rms;
    std::size_t fdIndex() const { return methods.size() - 1; }
};

// Unit of the zoom experiment's frame: samples of the zoomed (fine) image, the thesis's "a
// frame of 15 samples ... in the resulting slices", or samples of the original slice.
enum class FrameUnit { Fine, Original };

struct ZoomErrorOptions {
    std::vector<int> factors{2, 3, 4, 5, 6, 7, 8, 9, 10};
    int frame = 15;
    FrameUnit frameUnit = FrameUnit::Fine;
    Boundary boundary = Boundary::Zero;
};

// Zoom by integer factor z to 41 z x 41 z samples at t_j = j / z (zoomPositions, the zero
// padding's positions); reference f(t_x, t_y, 20). The frame (frame fine samples, or
// frame * z for FrameUnit::Original) is excluded on every side; it must leave samples.
ErrorTable zoomError(const ZoomErrorOptions& options = {});

struct ShiftErrorOptions {
    int steps = 21;  // shifts s = i / (steps - 1), i in [0, steps)
    int frame = 7;   // original samples excluded on every side (thesis: 6 + 1)
    Boundary boundary = Boundary::Zero;
};

// Shift by s in x and in y: output sample (i, j) reconstructs position (i + s, j + s);
// reference f(i + s, j + s, 20). Fourier method: phaseShift by -s on both axes.
ErrorTable shiftError(const ShiftErrorOptions& options = {});

// RMS of a - b over the m0 x m1 image without a frame of `frame` samples on every side.
double rmsInside(const std::vector<double>& a, const std::vector<double>& b, int64_t m0, int64_t m1,
                 int64_t frame);

}  // namespace fsw::experiments
