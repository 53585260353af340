// The pre-integrated shear-warp on an OpenCL device (kernels/preintegrated.cl): the CPU
// builds the slice stacks (and gradients) and the table; this uploads each principal axis's
// stack once and keeps it, the table when it changed, and the per-frame buffers on the
// device between frames. One work item per intermediate pixel walks the slabs front to back
// keeping the back slice's scalar for the next slab; the warp is the classic program's.
#pragma once
#include <memory>
#include <vector>

#include "fsw/factorization.hpp"
#include "fsw/image.hpp"
#include "fsw/preintegration.hpp"
#include "fsw/render.hpp"
#include "render/classic/classic_opencl.hpp"
#include "render/common/slice_stack.hpp"

namespace fsw {

class PreintegratedOpenCL {
  public:
    // `device`: a resolved flat device index (resolveOpenCLDevice).
    explicit PreintegratedOpenCL(int device);
    ~PreintegratedOpenCL();
    PreintegratedOpenCL(const PreintegratedOpenCL&) = delete;
    PreintegratedOpenCL& operator=(const PreintegratedOpenCL&) = delete;

    int device() const;
    bool doublePrecision() const;

    // Composites the slabs of `stack` placed by `place` (K entries, the CPU renderer's
    // placements) with `table` (already corrected for this view when opacity correction is
    // on) onto `inter` (resized, read back) and returns the warped image. Fills the timing
    // fields of `stats`, samples, slices and the intermediate size.
    Image render(const SliceStack& stack, const std::vector<SlicePlacement>& place,
                 const ShearWarp& sw, const PreintegrationTable& table, const View& view,
                 const RenderOptions& opt, Image& inter, RenderStats* stats);

  private:
    struct State;
    std::unique_ptr<State> s_;
};

}  // namespace fsw
