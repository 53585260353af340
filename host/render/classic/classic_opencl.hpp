// The classic shear-warp on an OpenCL device (kernels/classic.cl): the CPU builds the slice
// stacks (and gradients), this uploads each principal axis's stack once and keeps it, the LUT
// and the per-frame buffers on the device between frames. The images agree with the CPU
// backend's to float rounding.
#pragma once
#include <memory>
#include <vector>

#include "classify/classification_lut.hpp"
#include "fsw/factorization.hpp"
#include "fsw/image.hpp"
#include "fsw/render.hpp"
#include "render/common/slice_placement.hpp"
#include "render/common/slice_stack.hpp"

namespace fsw {

class ClassicOpenCL {
  public:
    // `device`: a resolved flat device index (resolveOpenCLDevice). Builds (or takes from the
    // process-wide cache) the program of kernels/classic.cl for the device.
    explicit ClassicOpenCL(int device);
    ~ClassicOpenCL();
    ClassicOpenCL(const ClassicOpenCL&) = delete;
    ClassicOpenCL& operator=(const ClassicOpenCL&) = delete;

    int device() const;
    // Whether warp coordinates and shading run in double (fp64 devices, as on the CPU) or
    // float (devices without fp64, or FSW_OPENCL_FP32=1 at construction).
    bool doublePrecision() const;

    // Composites `stack` (the principal axis's stack of `sw`, with gradients when shading),
    // placed slice by slice by `place` (K entries), onto `inter` (resized, read back) and
    // returns the warped image. `lut`: the renderer's classification table, already corrected
    // for this view's sample distance (uploaded when it changed). Fills the timing fields of
    // `stats` (preprocessMs: uploads), samples, slices and the intermediate size.
    Image render(const SliceStack& stack, const std::vector<SlicePlacement>& place,
                 const ShearWarp& sw, const ClassificationLut& lut, const View& view,
                 const RenderOptions& opt, Image& inter, RenderStats* stats);

  private:
    struct State;
    std::unique_ptr<State> s_;
};

}  // namespace fsw
