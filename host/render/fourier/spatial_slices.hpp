// The spatial-domain twin of the Fourier pipeline's slice synthesis (the thesis's Table 6.4
// emulation): the same K resampling, zoom and sub-pixel shear, and the same gradients, made
// by separable filtering with a Möller kernel instead of zero padding, phase shifts and the
// derivative theorem. Sample t of a zoomed slice holds the same position as in the Fourier
// pipeline (padded position (t - f) / z); samples outside the volume are zero.
//
// Per slice: the k pass (2R planes of the volume weighted by k(x_k - m), and by k' for the
// k derivative), then along i for every source row, then along j only for the rows asked
// for (the same row pruning as the Fourier source). Cost per slice and channel ~ 2R I J +
// 2R J Iz + 2R Iz Jz multiply-adds.
#pragma once
#include <cstdint>
#include <vector>

#include "fsw/filters.hpp"
#include "render/common/slice_stack.hpp"
#include "render/fourier/slice_source.hpp"
#include "spectral/fftw_plans.hpp"

namespace fsw {

// The renderer's copy of the volume (normalized floats or 8-bit codes) re-indexed to the
// principal axis: out[i + I (j + J k)] with (I, J, K) = permDims, i.e. object index p with
// p[perm[0]] = i, p[perm[1]] = j, p[perm[2]] = k.
template <typename T>
std::vector<T> orientVolume(const StackSource& source, const std::array<int, 3>& perm, int threads);

template <typename T>
class SpatialSliceSynthesizer : public SliceSource<T> {
  public:
    // `volume`: the oriented volume (orientVolume), I x J x K of the frame.
    SpatialSliceSynthesizer(const FourierFrame& f, Filter filter, const T* volume, bool gradients);

    void begin(const FourierSlice& s) override;
    void density(const std::vector<int>& rows, T* out, int64_t rowStride) override;
    void gradients(const std::vector<int>& rows, T* di, T* dj, T* dk, int64_t rowStride) override;

    using SliceSource<T>::times;

  private:
    // Taps of one output axis: first input index and 2R weights per output sample.
    struct Axis {
        int t0 = 0, t1 = -1;
        std::vector<int> first;
        std::vector<T> w, dw;  // k and k' weights, (t - t0) * taps + e
    };
    void axisWeights(const FourierSliceAxis& a, int64_t n, double z, Axis& out, bool deriv) const;
    // Filters the J rows of a k-resampled plane along i into `out` (J x Iz, valid t only).
    void filterI(const T* plane, const std::vector<T>& w, T* out) const;
    // Row t of the output from rows of `src` (J x Iz) weighted along j.
    void filterJ(const T* src, const std::vector<T>& w, int t, T* out) const;

    const FourierFrame& f_;
    Filter filter_;
    int taps_, margin_;
    const T* vol_;
    bool grad_;
    int64_t planeStride_;                        // padded row length of the k-resampled planes
    spectral::AlignedVector<T> plane_, planeK_;  // k-resampled slice and its k derivative
    spectral::AlignedVector<T> rowsV_, rowsD_, rowsK_;  // along i: k, k' of plane_, k of planeK_
    bool gradReady_ = false;
    Axis ai_, aj_;
};

}  // namespace fsw
