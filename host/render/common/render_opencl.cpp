// The frame of the slice-compositing OpenCL backends (classic and pre-integrated).
#include "render/common/render_opencl.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>

#include "classify/classification_lut.hpp"
#include "classify/shading.hpp"
#include "opencl/kernels.hpp"
#include "render/common/frame_stats.hpp"

namespace fsw {

static_assert(sizeof(SlicePlacement) == 32, "SlicePlacement must match SlicePlace in the kernels");

bool useFp64(const DeviceInfo& d) {
    const char* e = std::getenv("FSW_OPENCL_FP32");
    return d.fp64 && !(e && std::strcmp(e, "1") == 0);
}

opencl::BuildOptions rendererBuildOptions(bool fp64) {
    opencl::BuildOptions o;
    o.define("FSW_REAL", fp64 ? "double" : "float");
    o.define("FSW_FP64", fp64 ? 1 : 0);
    o.define("FSW_LUT_ENTRIES", ClassificationLut::kEntries);
    return o;
}

void fitLocalSize(opencl::DeviceContext& ctx, std::initializer_list<const cl::Kernel*> kernels,
                  std::size_t& lx, std::size_t& ly) {
    std::size_t wg = 0;
    for (const cl::Kernel* k : kernels) {
        std::size_t kwg = 0;
        ctx.check(k->getWorkGroupInfo(ctx.device(), CL_KERNEL_WORK_GROUP_SIZE, &kwg),
                  "clGetKernelWorkGroupInfo(CL_KERNEL_WORK_GROUP_SIZE)");
        wg = wg == 0 ? kwg : std::min(wg, kwg);
    }
    while (lx * ly > wg && lx * ly > 1) (lx >= ly ? lx : ly) /= 2;
}

void reserveBuffer(opencl::DeviceContext& ctx, cl::Buffer& buf, std::size_t& capacity,
                   std::size_t bytes, cl_mem_flags flags) {
    if (bytes <= capacity && capacity > 0) return;
    buf = ctx.buffer(bytes, flags);
    capacity = bytes;
}

SliceFrameOpenCL::SliceFrameOpenCL(int dev, const char* program, const char* who)
    : device(dev), ctx(opencl::deviceContext(dev)), fp64(useFp64(ctx.info())), who_(who) {
    const opencl::BuildOptions o = rendererBuildOptions(fp64);
    const cl::Program prog =
        ctx.program(std::string(program) + ".cl", opencl::programSource(program), o);
    composite_ = ctx.kernel(prog, "composite");
    // The warp program (the same options: one build per device for every renderer).
    const cl::Program warpProgram = ctx.program("warp.cl", opencl::programSource("warp"), o);
    warp_ = ctx.kernel(warpProgram, "warp");
    fitLocalSize(ctx, {&composite_, &warp_}, lx_, ly_);
    shade_ = ctx.buffer((fp64 ? sizeof(double) : sizeof(float)) * kShadeParams, CL_MEM_READ_ONLY);
    samples_ = ctx.buffer(sizeof(cl_uint));
}

DeviceSliceStack& SliceFrameOpenCL::beginFrame(int axis, const SliceStack& S,
                                               const std::vector<SlicePlacement>& place,
                                               const ShearWarp& sw, const RenderOptions& opt) {
    if (place.size() != std::size_t(S.K)) throw Error(who_ + ": one placement per slice expected");
    const bool shade = opt.shading.enabled;
    DeviceSliceStack& a = axes_[std::size_t(axis)].upload(ctx, S, shade, who_.c_str());
    if (shade) {
        const Mat4 nm = normalMatrix(sw.mPrime);
        fp64 ? writeShading<cl_double>(ctx, shade_, opt.shading, nm)
             : writeShading<cl_float>(ctx, shade_, opt.shading, nm);
    }
    const std::size_t placeBytes = place.size() * sizeof(SlicePlacement);
    reserveBuffer(ctx, place_, placeCap_, placeBytes);
    ctx.write(place_, placeBytes, place.data());
    const std::size_t interBytes =
        std::size_t(sw.interWidth) * std::size_t(sw.interHeight) * 4 * sizeof(float);
    reserveBuffer(ctx, inter_, interCap_, interBytes);
    ctx.fill(samples_, sizeof(cl_uint));
    return a;
}

Image SliceFrameOpenCL::compositeAndWarp(const Timer& comp, double preMs, const SliceStack& S,
                                         const ShearWarp& sw, const View& view,
                                         const RenderOptions& opt, Image& inter,
                                         RenderStats* stats) {
    const int W = sw.interWidth, H = sw.interHeight;
    ctx.run2d(composite_, "composite", std::size_t(W), std::size_t(H), lx_, ly_);
    inter = Image(W, H);
    ctx.read(inter_, std::size_t(W) * std::size_t(H) * 4 * sizeof(float), inter.pixels().data());
    cl_uint samples = 0;
    ctx.read(samples_, sizeof samples, &samples);
    const double compMs = comp.ms();

    Timer warp;
    const std::array<double, 6> A = sw.inverseWarpAffine();
    const std::size_t outBytes =
        std::size_t(view.width) * std::size_t(view.height) * 4 * sizeof(float);
    reserveBuffer(ctx, out_, outCap_, outBytes);
    const int catmull = opt.warp == WarpFilter::CatmullRom ? 1 : 0;
    fp64 ? setWarpArgs<cl_double>(ctx, warp_, inter_, W, H, out_, view.width, view.height, A,
                                  catmull)
         : setWarpArgs<cl_float>(ctx, warp_, inter_, W, H, out_, view.width, view.height, A,
                                 catmull);
    ctx.run2d(warp_, "warp", std::size_t(view.width), std::size_t(view.height), lx_, ly_);
    Image out(view.width, view.height);
    ctx.read(out_, outBytes, out.pixels().data());
    FrameFigures fig;
    fig.preprocessMs = preMs;
    fig.compositeMs = compMs;
    fig.warpMs = warp.ms();
    fig.totalMs = preMs + compMs + fig.warpMs;
    fig.samples = int64_t(samples);
    fig.slices = S.K;
    fig.interWidth = W;
    fig.interHeight = H;
    fig.sampleDistance = sw.sampleDistanceVoxels();
    reportFrame(stats, fig);
    return out;
}

}  // namespace fsw
