// Pre-integrated shear-warp, OpenCL backend: the pre-integration table, then the shared frame
// (render_opencl.hpp: uploads, kernels/preintegrated.cl's composite, read-back, warp).
#include "render/preintegrated/preintegrated_opencl.hpp"

#include "render/common/render_opencl.hpp"
#include "util/timer.hpp"

namespace fsw {

struct PreintegratedOpenCL::State {
    SliceFrameOpenCL frame;
    std::vector<float> tableHost;  // what the device's table holds
    cl::Buffer table;
    std::size_t tableCap = 0;

    explicit State(int device) : frame(device, "preintegrated", "pre-integrated OpenCL renderer") {}
};

PreintegratedOpenCL::PreintegratedOpenCL(int device) : s_(std::make_unique<State>(device)) {}
PreintegratedOpenCL::~PreintegratedOpenCL() = default;

int PreintegratedOpenCL::device() const {
    return s_->frame.device;
}

bool PreintegratedOpenCL::doublePrecision() const {
    return s_->frame.fp64;
}

Image PreintegratedOpenCL::render(const SliceStack& S, const std::vector<SlicePlacement>& place,
                                  const ShearWarp& sw, const PreintegrationTable& table,
                                  const View& view, const RenderOptions& opt, Image& inter,
                                  RenderStats* stats) {
    State& st = *s_;
    if (table.size < 2 || table.rgba.size() != std::size_t(table.size) * table.size * 4)
        throw Error("pre-integrated OpenCL renderer: malformed table");
    Timer pre;
    const DeviceSliceStack& axis = st.frame.beginFrame(sw.principalAxis, S, place, sw, opt);
    if (table.rgba != st.tableHost) {
        const std::size_t bytes = table.rgba.size() * sizeof(float);
        reserveBuffer(st.frame.ctx, st.table, st.tableCap, bytes, CL_MEM_READ_ONLY);
        st.frame.ctx.write(st.table, bytes, table.rgba.data());
        st.tableHost = table.rgba;
    }
    return st.frame.endFrame(pre, axis, st.table, S, sw, view, opt, inter, stats,
                             cl_int(table.size),
                             cl_int(opt.preintegrated.lookup == TableLookup::Bilinear ? 1 : 0));
}

}  // namespace fsw
