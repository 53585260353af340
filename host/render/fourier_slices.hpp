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

#include "render/fourier_frame.hpp"
#include "spectral/fftw_plans.hpp"
#include "spectral/pruned_inverse.hpp"

namespace fsw {

// Thread time spent in each per-slice stage, and the transforms run.
struct SliceStageTimes {
    double padMs = 0, phaseMs = 0, deriveMs = 0, inverseMs = 0;
    int64_t columnPasses = 0;  // each: cols backward C2C of length Jz
    int64_t rows = 0;          // C2R of length Iz
    void add(const SliceStageTimes& o);
};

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
class SliceSynthesizer {
  public:
    enum Channel { Density = 0, DI = 1, DJ = 2, DK = 3 };

    // `scale`: the factor that turns the mixed volume's bins into samples (1 / (Kr Pi Pj)).
    SliceSynthesizer(const FourierFrame& f, const ZoomMap& map,
                     const spectral::PrunedSliceInverse<T>& inverse, double scale);

    // Sets the slice's phase factors (per column and per target row).
    void setShift(const FourierSlice& s);
    // zeroPad + phaseShift of a source slice (cols x Pj, half along i) into channel c's
    // compact spectrum (Density or DK).
    void pad(const std::complex<T>* src, Channel c);
    void phaseShift(Channel c);
    // DI and DJ from the (padded, shifted) density spectrum.
    void derive();
    // Column pass of channel c, then rows `rows` (zoomed row indices) into
    // out + t * rowStride, each row Iz samples.
    void inverse(Channel c, const std::vector<int>& rows, T* out, int64_t rowStride);

    SliceStageTimes times;

  private:
    const FourierFrame& f_;
    const ZoomMap& map_;
    const spectral::PrunedSliceInverse<T>& inv_;
    double scale_;
    std::vector<std::complex<T>> phI_, phJ_;  // per column, per target
    spectral::AlignedVector<std::complex<T>> buf_[4];
    spectral::AlignedVector<std::complex<T>> scratch_;
};

}  // namespace fsw
