// Classic shear-warp, OpenCL backend: uploads, kernel launches, read-back.
#include "render/classic_opencl.hpp"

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

static_assert(sizeof(SlicePlacement) == 32, "SlicePlacement must match SlicePlace in classic.cl");

// Double precision for the warp coordinates and shading when the device has fp64 (as the CPU
// computes them), unless FSW_OPENCL_FP32=1 asks for the float path that devices without fp64
// take (the tests use it to cover that path on fp64 devices).
bool useFp64(const DeviceInfo& d) {
    const char* e = std::getenv("FSW_OPENCL_FP32");
    return d.fp64 && !(e && std::strcmp(e, "1") == 0);
}

// Grows `buf` to hold at least `bytes` (contents not kept).
void reserve(opencl::DeviceContext& ctx, cl::Buffer& buf, std::size_t& capacity,
             std::size_t bytes) {
    if (bytes <= capacity && capacity > 0) return;
    buf = ctx.buffer(bytes);
    capacity = bytes;
}

}  // namespace

struct ClassicOpenCL::State {
    int device;
    opencl::DeviceContext& ctx;
    bool fp64;
    cl::Kernel composite, warp;
    std::size_t lx = 16, ly = 8;  // fixed local size (PoCL compiles one per size)

    using Axis = DeviceSliceStack;
    std::array<Axis, 3> axes;
    std::vector<float> lutHost;
    cl::Buffer lut, place, shade, inter, out, samples;
    std::size_t placeCap = 0, interCap = 0, outCap = 0;

    explicit State(int dev)
        : device(dev), ctx(opencl::deviceContext(dev)), fp64(useFp64(ctx.info())) {
        opencl::BuildOptions o;
        o.define("FSW_REAL", fp64 ? "double" : "float");
        o.define("FSW_FP64", fp64 ? 1 : 0);
        o.define("FSW_LUT_ENTRIES", ClassificationLut::kEntries);
        const cl::Program prog = ctx.program("classic.cl", opencl::programSource("classic"), o);
        composite = ctx.kernel(prog, "composite");
        warp = ctx.kernel(prog, "warp");
        std::size_t wg = 0;
        for (const cl::Kernel* k : {&composite, &warp}) {
            std::size_t kwg = 0;
            ctx.check(k->getWorkGroupInfo(ctx.device(), CL_KERNEL_WORK_GROUP_SIZE, &kwg),
                      "clGetKernelWorkGroupInfo(CL_KERNEL_WORK_GROUP_SIZE)");
            wg = wg == 0 ? kwg : std::min(wg, kwg);
        }
        while (lx * ly > wg && lx * ly > 1) (lx >= ly ? lx : ly) /= 2;
        lut = ctx.buffer(sizeof(float) * 4 * ClassificationLut::kEntries, CL_MEM_READ_ONLY);
        shade =
            ctx.buffer((fp64 ? sizeof(double) : sizeof(float)) * kShadeParams, CL_MEM_READ_ONLY);
        samples = ctx.buffer(sizeof(cl_uint));
    }

    // The device copy of `S` (uploaded once per principal axis; gradients on first need).
    Axis& upload(int axis, const SliceStack& S, bool gradients) {
        return axes[std::size_t(axis)].upload(ctx, S, gradients, "classic OpenCL renderer");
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

ClassicOpenCL::ClassicOpenCL(int device) : s_(std::make_unique<State>(device)) {}
ClassicOpenCL::~ClassicOpenCL() = default;

int ClassicOpenCL::device() const {
    return s_->device;
}

bool ClassicOpenCL::doublePrecision() const {
    return s_->fp64;
}

Image ClassicOpenCL::render(const SliceStack& S, const std::vector<SlicePlacement>& place,
                            const ShearWarp& sw, const ClassificationLut& lut, const View& view,
                            const RenderOptions& opt, Image& inter, RenderStats* stats) {
    State& st = *s_;
    opencl::DeviceContext& ctx = st.ctx;
    const bool shade = opt.shading.enabled;
    if (place.size() != std::size_t(S.K))
        throw Error("classic OpenCL renderer: one placement per slice expected");

    Timer pre;
    State::Axis& axis = st.upload(sw.principalAxis, S, shade);
    if (lut.table() != st.lutHost) {
        ctx.write(st.lut, lut.table().size() * sizeof(float), lut.table().data());
        st.lutHost = lut.table();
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
    ctx.setArgs(st.composite, "composite", axis.values,
                axis.hasGradients ? axis.gradients : axis.values, st.lut, st.place, st.shade,
                st.inter, st.samples, cl_int(W), cl_int(H), cl_int(S.K), cl_int(S.rowStride),
                cl_long(S.sliceStride), cl_int(sw.frontIsK0 ? 1 : 0), cl_int(shade ? 1 : 0),
                cl_int(opt.ertThreshold < 1.0 ? 1 : 0), cl_float(opt.ertThreshold));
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
