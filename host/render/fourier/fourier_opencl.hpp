// The Fourier-domain shear-warp on an OpenCL device: K resampling (zero padding along k and
// a clFFT inverse along k), the per-slice zero padding, phase shift, derivative ramps and
// batched clFFT C2R transforms, compositing and the warp, all on the device; the CPU
// renderer (fourier_renderer.cpp) does the one-off preprocessing (FFTW 3D FFT of the
// bordered volume, any length) and the frame planning, and hands over this frame.
// Float only. The image agrees with the CPU float path within the tolerance its test states
// (tests/render/fourier/test_fourier_opencl.cpp). Kept on the device between frames: the
// oriented spectrum (re-uploaded when its FourierVolume::orientedId changes: a new volume,
// window, border or principal axis) and the mixed-domain volumes (recomputed when the
// spectrum or Kr changes).
#pragma once
#include <memory>

#include "classify/classification_lut.hpp"
#include "fsw/image.hpp"
#include "fsw/math.hpp"
#include "fsw/render.hpp"
#include "render/fourier/fourier_frame.hpp"
#include "render/fourier/fourier_renderer.hpp"
#include "spectral/spectrum.hpp"

namespace fsw {

// One frame as the CPU renderer prepared it.
struct FourierDeviceFrame {
    const spectral::Spectrum<float>* oriented = nullptr;  // half along i, {Pi, Pj, Pk}
    uint64_t orientedId = 0;                 // FourierVolume::orientedId: the device copy's key
    const FourierFrame* frame = nullptr;     // geometry, slices front to back
    const ClassificationLut* lut = nullptr;  // corrected for frame->sampleDistancePhysical
    Shading shading;
    Mat4 normalMatrix;  // index-space gradient -> image space (normalMatrix(sw.mPrime))
    double ertThreshold = 0.99;
    WarpFilter warp = WarpFilter::CatmullRom;
    int width = 0, height = 0;               // output image
    const RenderControl* control = nullptr;  // cancel checked and progress reported per batch
};

class FourierOpenCL {
  public:
    // `device`: a resolved flat device index (resolveOpenCLDevice).
    explicit FourierOpenCL(int device);
    ~FourierOpenCL();
    FourierOpenCL(const FourierOpenCL&) = delete;
    FourierOpenCL& operator=(const FourierOpenCL&) = delete;
    int device() const;

    // Renders the frame: fills `inter` (the zoomed intermediate image, frame->W x frame->H,
    // read back) and the stage times it measured (K and per-slice stages, compositing,
    // warp, bytes held on the device), returns the warped image.
    // Throws Cancelled (between batches) when frame.control's flag is raised.
    Image render(const FourierDeviceFrame& frame, Image& inter, FourierStageTimes& stages);

  private:
    struct State;
    std::unique_ptr<State> s_;
    int device_;
};

}  // namespace fsw
