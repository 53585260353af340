// Pre-integrated shear-warp, OpenCL backend: uploads, kernel launches, read-back.
#include "render/preintegrated_opencl.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "classify/classification_lut.hpp"
#include "classify/shading.hpp"
#include "opencl/kernels.hpp"
#include "opencl/runtime.hpp"
#include "render/render_opencl.hpp"
#include "util/timer.hpp"

namespace fsw {

namespace {

static_assert(sizeof(SlicePlacement) == 32,
              "SlicePlacement must match SlicePlace in preintegrated.cl");

// Double precision for the shading and the warp coordinates when the device has fp64,
// unless FSW_OPENCL_FP32=1 (as in the classic backend).
bool useFp64(const DeviceInfo& d) {
    const char* e = std::getenv("FSW_OPENCL_FP32");
    return d.fp64 && !(e && std::strcmp(e, "1") == 0);
}

void reserve(opencl::DeviceContext& ctx, cl::Buffer& buf, std::size_t& capacity, std::size_t bytes,
             cl_mem_flags flags = CL_MEM_READ_WRITE) {
    if (bytes <= capacity && capacity > 0) return;
    buf = ctx.buffer(bytes, flags);
    capacity = bytes;
}

}  // namespace

struct PreintegratedOpenCL::State {
    int device;
    opencl::DeviceContext& ctx;
    bool fp64;
    cl::Kernel composite, warp;
    std::size_t lx = 16, ly = 8;

    using Axis = DeviceSliceStack;
    std::array<Axis, 3> axes;
    std::vector<float> tableHost;  // what the device's table holds
    cl::Buffer table, place, shade, inter, out, samples;
    std::size_t tableCap = 0, placeCap = 0, interCap = 0, outCap = 0;

    explicit State(int dev)
        : device(dev), ctx(opencl::deviceContext(dev)), fp64(useFp64(ctx.info())) {
        opencl::BuildOptions o;
        o.define("FSW_REAL", fp64 ? "double" : "float");
        o.define("FSW_FP64", fp64 ? 1 : 0);
        o.define("FSW_LUT_ENTRIES", ClassificationLut::kEntries);  // kernels/common.cl's
        const cl::Program prog =
            ctx.program("preintegrated.cl", opencl::programSource("preintegrated"), o);
        composite = ctx.kernel(prog, "composite");
        // The warp of the classic program (ClassicOpenCL's options: a cache hit when the
        // classic backend ran before in this process).
        const cl::Program classic = ctx.program("classic.cl", opencl::programSource("classic"), o);
        warp = ctx.kernel(classic, "warp");
        std::size_t wg = 0;
        for (const cl::Kernel* k : {&composite, &warp}) {
            std::size_t kwg = 0;
            ctx.check(k->getWorkGroupInfo(ctx.device(), CL_KERNEL_WORK_GROUP_SIZE, &kwg),
                      "clGetKernelWorkGroupInfo(CL_KERNEL_WORK_GROUP_SIZE)");
            wg = wg == 0 ? kwg : std::min(wg, kwg);
        }
        while (lx * ly > wg && lx * ly > 1) (lx >= ly ? lx : ly) /= 2;
        shade =
            ctx.buffer((fp64 ? sizeof(double) : sizeof(float)) * kShadeParams, CL_MEM_READ_ONLY);
        samples = ctx.buffer(sizeof(cl_uint));
    }

    Axis& upload(int axis, const SliceStack& S, bool gradients) {
        return axes[std::size_t(axis)].upload(ctx, S, gradients, "pre-integrated OpenCL renderer");
    }

    template <typename Real>
    void setWarpArgs(int W, int H, int width, int height, const std::array<double, 6>& A,
                     int catmull) {
        fsw::setWarpArgs<Real>(ctx, warp, inter, W, H, out, width, height, A, catmull);
    }

    template <typename Real>
    void uploadShading(const RenderOptions& opt, const Mat4& nm) {
        writeShading<Real>(ctx, shade, opt.shading, nm);
    }
};

PreintegratedOpenCL::PreintegratedOpenCL(int device) : s_(std::make_unique<State>(device)) {}
PreintegratedOpenCL::~PreintegratedOpenCL() = default;

int PreintegratedOpenCL::device() const {
    return s_->device;
}

bool PreintegratedOpenCL::doublePrecision() const {
    return s_->fp64;
}

Image PreintegratedOpenCL::render(const SliceStack& S, const std::vector<SlicePlacement>& place,
                                  const ShearWarp& sw, const PreintegrationTable& table,
                                  const View& view, const RenderOptions& opt, Image& inter,
                                  RenderStats* stats) {
    State& st = *s_;
    opencl::DeviceContext& ctx = st.ctx;
    const bool shade = opt.shading.enabled;
    if (place.size() != std::size_t(S.K))
        throw Error("pre-integrated OpenCL renderer: one placement per slice expected");
    if (table.size < 2 || table.rgba.size() != std::size_t(table.size) * table.size * 4)
        throw Error("pre-integrated OpenCL renderer: malformed table");

    Timer pre;
    State::Axis& axis = st.upload(sw.principalAxis, S, shade);
    if (table.rgba != st.tableHost) {
        const std::size_t bytes = table.rgba.size() * sizeof(float);
        reserve(ctx, st.table, st.tableCap, bytes, CL_MEM_READ_ONLY);
        ctx.write(st.table, bytes, table.rgba.data());
        st.tableHost = table.rgba;
    }
    if (shade) {
        const Mat4 nm = normalMatrix(sw.mPrime);
        st.fp64 ? st.uploadShading<cl_double>(opt, nm) : st.uploadShading<cl_float>(opt, nm);
    }
    const std::size_t placeBytes = place.size() * sizeof(SlicePlacement);
    reserve(ctx, st.place, st.placeCap, placeBytes);
    ctx.write(st.place, placeBytes, place.data());
    const int W = sw.interWidth, H = sw.interHeight;
    const std::size_t interBytes = std::size_t(W) * std::size_t(H) * 4 * sizeof(float);
    reserve(ctx, st.inter, st.interCap, interBytes);
    ctx.fill(st.samples, sizeof(cl_uint));
    ctx.finish();
    const double preMs = pre.ms();

    Timer comp;
    ctx.setArgs(
        st.composite, "composite", axis.values, axis.hasGradients ? axis.gradients : axis.values,
        st.table, st.place, st.shade, st.inter, st.samples, cl_int(W), cl_int(H), cl_int(S.K),
        cl_int(S.rowStride), cl_long(S.sliceStride), cl_int(sw.frontIsK0 ? 1 : 0),
        cl_int(shade ? 1 : 0), cl_int(opt.ertThreshold < 1.0 ? 1 : 0), cl_float(opt.ertThreshold),
        cl_int(table.size), cl_int(opt.preintegrated.lookup == TableLookup::Bilinear ? 1 : 0));
    ctx.run2d(st.composite, "composite", std::size_t(W), std::size_t(H), st.lx, st.ly);
    inter = Image(W, H);
    ctx.read(st.inter, interBytes, inter.pixels().data());
    cl_uint samples = 0;
    ctx.read(st.samples, sizeof samples, &samples);
    const double compMs = comp.ms();

    Timer warp;
    const std::array<double, 6> A = sw.inverseWarpAffine();
    const std::size_t outBytes =
        std::size_t(view.width) * std::size_t(view.height) * 4 * sizeof(float);
    reserve(ctx, st.out, st.outCap, outBytes);
    const int catmull = opt.warp == WarpFilter::CatmullRom ? 1 : 0;
    st.fp64 ? st.setWarpArgs<cl_double>(W, H, view.width, view.height, A, catmull)
            : st.setWarpArgs<cl_float>(W, H, view.width, view.height, A, catmull);
    ctx.run2d(st.warp, "warp", std::size_t(view.width), std::size_t(view.height), st.lx, st.ly);
    Image out(view.width, view.height);
    ctx.read(st.out, outBytes, out.pixels().data());
    if (stats) {
        stats->preprocessMs = preMs;
        stats->compositeMs = compMs;
        stats->warpMs = warp.ms();
        stats->totalMs = preMs + compMs + stats->warpMs;
        stats->samples = int64_t(samples);
        stats->slices = S.K;
        stats->interWidth = W;
        stats->interHeight = H;
    }
    return out;
}

}  // namespace fsw
