// The Fourier frame on the CPU in float (the view-order frame): the spectrum taken in the
// view's axis order and the mixed-domain volumes made a range of slices at a time. Against the
// frame of fourier_volume.hpp (the x-halved spectrum, its re-indexed copy, whole mixed
// volumes), which OpenCL and double-precision frames keep, it holds no x-halved spectrum nor
// re-indexed copy, and its K resampling goes a row j at a time through contiguous buffers
// (measured at 512^3 unshaded, fsw-bench scale: first image 7.3 s against 11.1 s, a second
// frame 3.9 s against 8.9 s); a new principal axis costs a 3D FFT instead of a re-indexing.
//
// - The spectrum is taken straight in the view's (i, j, k) order: the bordered volume read
//   re-indexed, rows padded to 2 (Pi / 2 + 1) reals, an in-place R2C, the window. It is the
//   x-halved spectrum re-indexed and halved along i (the DFT of the re-indexed volume), so
//   no x-halved copy is held. It is kept between frames of one principal axis.
// - The frame's slices are composited in G groups of whole batches (front to back); before
//   each group, the slices [k0, k1) it uses are made from the spectrum one row j at a time
//   through a per-thread buffer: the bins zero padded (or cropped) along k from Pk to Kr
//   (padSource / cropSource of resize.hpp), the inverse C2C along k, the same bins as
//   kResample's (fourier_volume.hpp) up to rounding; with a derivative the ramp of kResample
//   first, kept in float or, where float would need more groups, in half precision
//   (half_mixed.hpp).
// G is the smallest that fits: each group costs one K resampling of every column.
#pragma once
#include <array>
#include <vector>

#include "fsw/render.hpp"
#include "render/common/slice_stack.hpp"
#include "render/fourier/fourier_frame.hpp"
#include "render/fourier/fourier_volume.hpp"
#include "render/fourier/half_mixed.hpp"
#include "spectral/spectrum.hpp"

namespace fsw {

struct ViewOrderTimes {
    double readMs = 0, fftMs = 0, windowMs = 0;  // the volume in view order; 3D R2C; window
};

// The bordered volume's spectrum over (i, j, k) = object axes (perm[0], perm[1], perm[2]),
// halved along i, windowed; `out` is freed first.
template <typename T>
void orientedSpectrum(const StackSource& source, int border, SpectralWindow window,
                      const std::array<int, 3>& perm, spectral::Spectrum<T>& out, int threads,
                      ViewOrderTimes* times = nullptr);

// A group of a view-order frame: the frame's slices [first, end) (positions in
// FourierFrame::slices) and the slice indices [k0, k1) they read.
struct SliceGroup {
    int first = 0, end = 0;
    int64_t k0 = 0, k1 = 0;
};
// The frame's slices in `groups` groups of whole batches of `batch` slices (fewer when
// there are fewer batches).
std::vector<SliceGroup> sliceGroups(const FourierFrame& f, int batch, int groups);
// The most slices one of them reads.
int64_t mostGroupSlices(const std::vector<SliceGroup>& groups);

// The k-derivative of a view-order frame: none, in float (complex<T>) or in half precision.
enum class Derivative { None, Full, Half };

// Bytes a view-order frame of these groups holds: the spectrum, one group's density and
// k-derivative slices, the per-thread row buffers.
uint64_t viewOrderFrameBytes(const FourierFrame& f, const std::vector<SliceGroup>& groups,
                             Derivative derivative, int threads, uint64_t complexBytes);

// Slices [k0, k1) of the mixed-domain density into `density` (slice k at k - k0; its storage
// kept when it has room for them, else made {Pi, Pj, k1 - k0}) and of the k-derivative into
// `dk` (float) or `dkHalf` (half precision), likewise, where one is given.
template <typename T>
void mixedSlices(const spectral::Spectrum<T>& spectrum, int64_t Kr, int64_t k0, int64_t k1,
                 spectral::Spectrum<T>& density, spectral::Spectrum<T>* dk, HalfMixedVolume* dkHalf,
                 int threads, KResampleTimes* times = nullptr);

}  // namespace fsw
