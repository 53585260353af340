// Classic shear-warp, OpenCL backend: the classification table, then the shared frame
// (render_opencl.hpp: uploads, kernels/classic.cl's composite, read-back, warp).
#include "render/classic/classic_opencl.hpp"

#include "classify/classification_lut.hpp"
#include "render/common/render_opencl.hpp"
#include "util/timer.hpp"

namespace fsw {

struct ClassicOpenCL::State {
    SliceFrameOpenCL frame;
    std::vector<float> lutHost;  // what the device's table holds
    cl::Buffer lut;

    explicit State(int device) : frame(device, "classic", "classic OpenCL renderer") {
        lut = frame.ctx.buffer(sizeof(float) * 4 * ClassificationLut::kEntries, CL_MEM_READ_ONLY);
    }
};

ClassicOpenCL::ClassicOpenCL(int device) : s_(std::make_unique<State>(device)) {}
ClassicOpenCL::~ClassicOpenCL() = default;

int ClassicOpenCL::device() const {
    return s_->frame.device;
}

bool ClassicOpenCL::doublePrecision() const {
    return s_->frame.fp64;
}

Image ClassicOpenCL::render(const SliceStack& S, const std::vector<SlicePlacement>& place,
                            const ShearWarp& sw, const ClassificationLut& lut, const View& view,
                            const RenderOptions& opt, Image& inter, RenderStats* stats) {
    State& st = *s_;
    Timer pre;
    const DeviceSliceStack& axis = st.frame.beginFrame(sw.principalAxis, S, place, sw, opt);
    if (lut.table() != st.lutHost) {
        st.frame.ctx.write(st.lut, lut.table().size() * sizeof(float), lut.table().data());
        st.lutHost = lut.table();
    }
    return st.frame.endFrame(pre, axis, st.lut, S, sw, view, opt, inter, stats);
}

}  // namespace fsw
