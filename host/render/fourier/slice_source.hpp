// Where the Fourier pipeline's slices come from: one object per thread that makes the
// zoomed, sheared slice of a frame (FourierSlice) and its gradients, row by row. The
// frequency-domain source (SliceSynthesizer: zero padding, phase shift, derivative theorem,
// pruned inverse FFT) and the spatial-domain one (SpatialSliceSynthesizer: separable
// Möller filters, the thesis's Table 6.4 emulation) fill the same rows with the same meaning,
// so the compositing after them is shared.
#pragma once
#include <cstdint>
#include <vector>

#include "render/fourier/fourier_frame.hpp"

namespace fsw {

// Thread time spent in each per-slice stage, and the transforms run. The spatial source
// reports its resampling along k as padMs and its filtering along i and j as inverseMs.
struct SliceStageTimes {
    double padMs = 0, phaseMs = 0, deriveMs = 0, inverseMs = 0;
    int64_t columnPasses = 0;  // each: cols backward C2C of length Jz
    int64_t rows = 0;          // C2R of length Iz (spatial: filtered rows)
    void add(const SliceStageTimes& o);
};

template <typename T>
class SliceSource {
  public:
    virtual ~SliceSource() = default;
    // Prepares slice s (called once per slice, before density).
    virtual void begin(const FourierSlice& s) = 0;
    // Density rows `rows` (zoomed row indices t) into out + t * rowStride; at least the
    // valid samples s.i.t0..s.i.t1 of each row are written.
    virtual void density(const std::vector<int>& rows, T* out, int64_t rowStride) = 0;
    // The gradient (d/di, d/dj, d/dk in voxel-index units) of rows `rows` (a subset of the
    // density rows), same layout. Only for sources made with gradients on.
    virtual void gradients(const std::vector<int>& rows, T* di, T* dj, T* dk,
                           int64_t rowStride) = 0;

    SliceStageTimes times;
};

}  // namespace fsw
