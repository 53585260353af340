// Per-slice stages of the Fourier-domain shear-warp on the CPU: zoom by zero padding, the
// sub-pixel shear as a phase shift, gradients by the derivative theorem, and the pruned
// inverse transform (only the non-zero columns, only the rows that can still be seen).
//
// One SliceSynthesizer per thread; it owns the sparse slice spectra (compact: the Pi/2+1
// non-zero bins along i times Jz rows) and writes real rows of the zoomed, sheared slice.
// Every stage touches only the non-zero bins; the zero padding itself is implicit in the
// compact layout and the pruned transform.
#pragma once
#include <complex>
#include <cstdint>
#include <vector>

#include "render/fourier/fourier_frame.hpp"
#include "render/fourier/half_mixed.hpp"
#include "render/fourier/slice_source.hpp"
#include "spectral/fftw_plans.hpp"
#include "spectral/pruned_inverse.hpp"

namespace fsw {

// The frame-constant bin maps: where each source bin of a Pi x Pj slice spectrum (half
// along i) lands in the zoomed Iz x Jz spectrum, with the even-length Nyquist split, and
// the derivative ramps i 2 pi xi / P (Nyquist bin 0).
struct ZoomMap {
    int64_t cols = 0;               // Pi / 2 + 1
    std::vector<double> colWeight;  // per source column (1, or 1/2: split Nyquist)
    struct Target {
        int64_t src, dst;
        double weight;
    };
    std::vector<Target> rows;   // source row -> zoomed row (one or two each)
    std::vector<double> rampI;  // per column: 2 pi xi / Pi (imaginary ramp)
    std::vector<double> rampJ;  // per target in `rows`
    static ZoomMap make(const FourierFrame& f);
};

template <typename T>
class SliceSynthesizer : public SliceSource<T> {
  public:
    enum Channel { Density = 0, DI = 1, DJ = 2, DK = 3 };

    // `scale`: the factor that turns the mixed volume's bins into samples (1 / (Kr Pi Pj)).
    // `density`, `dk`: the K-resampled mixed volumes (cols x Pj per slice, half along i);
    // dk may be null when no gradients are wanted; `dkHalf`, the k-derivative in half
    // precision (a view-order frame), is used in its place when dk is null.
    SliceSynthesizer(const FourierFrame& f, const ZoomMap& map,
                     const spectral::PrunedSliceInverse<T>& inverse, double scale,
                     const std::complex<T>* density, const std::complex<T>* dk,
                     const HalfMixedVolume* dkHalf = nullptr);

    // SliceSource: setShift + pad + phaseShift (+ derive); inverse of the density; the
    // gradient channels (the k derivative padded and shifted on demand).
    void begin(const FourierSlice& s) override;
    void density(const std::vector<int>& rows, T* out, int64_t rowStride) override;
    void gradients(const std::vector<int>& rows, T* di, T* dj, T* dk, int64_t rowStride) override;

    // A view-order frame (view_order.hpp): the mixed volumes hold slices from k0 on.
    void setFirstSlice(int64_t k0) { first_ = k0; }

    // Sets the slice's phase factors (per column and per target row).
    void setShift(const FourierSlice& s);
    // zeroPad + phaseShift of a source slice (cols x Pj, half along i) into channel c's
    // compact spectrum (Density or DK).
    void pad(const std::complex<T>* src, Channel c);
    // The same from slice `k` of a half-precision mixed volume.
    void pad(const HalfMixedVolume& src, int64_t k, Channel c);
    void phaseShift(Channel c);
    // DI and DJ from the (padded, shifted) density spectrum.
    void derive();
    // Column pass of channel c, then rows `rows` (zoomed row indices) into
    // out + t * rowStride, each row Iz samples.
    void inverse(Channel c, const std::vector<int>& rows, T* out, int64_t rowStride);

    using SliceSource<T>::times;

  private:
    const FourierFrame& f_;
    const ZoomMap& map_;
    const spectral::PrunedSliceInverse<T>& inv_;
    double scale_;
    const std::complex<T>*density_, *dk_;
    const HalfMixedVolume* dkHalf_;
    int index_ = 0;                           // the current slice
    int64_t first_ = 0;                       // the mixed volumes' first slice
    std::vector<std::complex<T>> phI_, phJ_;  // per column, per target
    spectral::AlignedVector<std::complex<T>> buf_[4];
    spectral::AlignedVector<std::complex<T>> scratch_;
};

}  // namespace fsw
