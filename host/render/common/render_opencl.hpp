// Host-side pieces every OpenCL renderer shares: the shading parameters of kernels/common.cl,
// the arguments of warp.cl's warp kernel, the device copy of a slice stack, and the frame
// of the slice-compositing backends (classic and pre-integrated).
#pragma once
#include <array>
#include <cstddef>
#include <initializer_list>
#include <string>
#include <vector>

#include "fsw/error.hpp"
#include "fsw/factorization.hpp"
#include "fsw/image.hpp"
#include "fsw/math.hpp"
#include "fsw/render.hpp"
#include "opencl/runtime.hpp"
#include "render/common/slice_placement.hpp"
#include "render/common/slice_stack.hpp"
#include "util/timer.hpp"

namespace fsw {

// shadeSample's parameters (kernels/common.cl): the 3x3 normal matrix (row major), ambient,
// diffuse, specular, shininess.
constexpr int kShadeParams = 13;

// Writes them to `buffer` (kShadeParams values of the program's FSW_REAL, Real).
template <typename Real>
void writeShading(opencl::DeviceContext& ctx, const cl::Buffer& buffer, const Shading& s,
                  const Mat4& nm) {
    std::array<Real, kShadeParams> p{};
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) p[std::size_t(r * 3 + c)] = Real(nm.m[r][c]);
    p[9] = Real(s.ambient);
    p[10] = Real(s.diffuse);
    p[11] = Real(s.specular);
    p[12] = Real(s.shininess);
    ctx.write(buffer, sizeof(p), p.data());
}

// Arguments of classic.cl's warp: the W x H intermediate image into the width x height
// output through the inverse affine A (ShearWarp::inverseWarpAffine, zoom already applied).
template <typename Real>
void setWarpArgs(opencl::DeviceContext& ctx, cl::Kernel& warp, const cl::Buffer& inter, int W,
                 int H, const cl::Buffer& out, int width, int height,
                 const std::array<double, 6>& A, int catmull) {
    ctx.setArgs(warp, "warp", inter, cl_int(W), cl_int(H), out, cl_int(width), cl_int(height),
                Real(A[0]), Real(A[1]), Real(A[2]), Real(A[3]), Real(A[4]), Real(A[5]),
                cl_int(catmull));
}

// A slice stack on the device: uploaded once per stack, gradients on first need.
struct DeviceSliceStack {
    const SliceStack* source = nullptr;
    cl::Buffer values, gradients;
    bool hasGradients = false;

    // `who` names the renderer in the error for a stack without gradients.
    DeviceSliceStack& upload(opencl::DeviceContext& ctx, const SliceStack& S, bool withGradients,
                             const char* who) {
        if (source != &S) {
            *this = DeviceSliceStack{};
            // The kernels index the stack from its first voxel, without the head pad.
            const std::size_t n = S.values.size() - SliceStack::kHeadPad;
            values = ctx.buffer(n * sizeof(float), CL_MEM_READ_ONLY);
            ctx.write(values, n * sizeof(float), S.values.data() + SliceStack::kHeadPad);
            source = &S;
        }
        if (withGradients && !hasGradients) {
            if (S.gradients.size() != S.values.size() * 3)
                throw Error(std::string(who) + ": shading needs the slice stack's gradients");
            const std::size_t n = S.gradients.size() - 3 * SliceStack::kHeadPad;
            gradients = ctx.buffer(n * sizeof(float), CL_MEM_READ_ONLY);
            ctx.write(gradients, n * sizeof(float), S.gradients.data() + 3 * SliceStack::kHeadPad);
            hasGradients = true;
        }
        return *this;
    }
};

// Double precision for the warp coordinates and shading when the device has fp64 (as the CPU
// computes them), unless FSW_OPENCL_FP32=1 asks for the float path that devices without fp64
// take (the tests use it to cover that path on fp64 devices).
bool useFp64(const DeviceInfo& d);

// The options every renderer program (and classic.cl's warp) is built with: FSW_REAL and
// FSW_FP64 by `fp64`, FSW_LUT_ENTRIES (kernels/common.cl).
opencl::BuildOptions rendererBuildOptions(bool fp64);

// Halves the 2D local size lx x ly until it fits the work-group limit of every kernel.
void fitLocalSize(opencl::DeviceContext& ctx, std::initializer_list<const cl::Kernel*> kernels,
                  std::size_t& lx, std::size_t& ly);

// Grows `buf` to hold at least `bytes` (contents not kept).
void reserveBuffer(opencl::DeviceContext& ctx, cl::Buffer& buf, std::size_t& capacity,
                   std::size_t bytes, cl_mem_flags flags = CL_MEM_READ_WRITE);

// A frame of a slice-compositing backend: the slice stack, shading and placements uploaded,
// the program's composite kernel run over the intermediate image, which is read back, and
// classic.cl's warp. The renderer uploads its own table between beginFrame and endFrame.
class SliceFrameOpenCL {
  public:
    // Builds `program` (kernels/<program>.cl) and classic.cl for `device` (both cached per
    // device and options); `who` names the renderer in errors.
    SliceFrameOpenCL(int device, const char* program, const char* who);

    int device;
    opencl::DeviceContext& ctx;
    bool fp64;  // useFp64

    // Uploads the principal axis's stack (gradients when shading), the shading and the
    // placements, sizes the intermediate image and zeroes the sample counter.
    DeviceSliceStack& beginFrame(int axis, const SliceStack& S,
                                 const std::vector<SlicePlacement>& place, const ShearWarp& sw,
                                 const RenderOptions& opt);

    // Runs the composite kernel with the arguments every program takes (stack, `table`,
    // placements, shading, image, counter, sizes, flags) followed by `extra`, reads back the
    // intermediate image and warps it. `pre` timed the uploads since before beginFrame.
    template <typename... Extra>
    Image endFrame(const Timer& pre, const DeviceSliceStack& axis, const cl::Buffer& table,
                   const SliceStack& S, const ShearWarp& sw, const View& view,
                   const RenderOptions& opt, Image& inter, RenderStats* stats,
                   const Extra&... extra) {
        ctx.finish();
        const double preMs = pre.ms();
        Timer comp;
        ctx.setArgs(composite_, "composite", axis.values,
                    axis.hasGradients ? axis.gradients : axis.values, table, place_, shade_, inter_,
                    samples_, cl_int(sw.interWidth), cl_int(sw.interHeight), cl_int(S.K),
                    cl_int(S.rowStride), cl_long(S.sliceStride), cl_int(sw.frontIsK0 ? 1 : 0),
                    cl_int(opt.shading.enabled ? 1 : 0), cl_int(opt.ertThreshold < 1.0 ? 1 : 0),
                    cl_float(opt.ertThreshold), extra...);
        return compositeAndWarp(comp, preMs, S, sw, view, opt, inter, stats);
    }

  private:
    Image compositeAndWarp(const Timer& comp, double preMs, const SliceStack& S,
                           const ShearWarp& sw, const View& view, const RenderOptions& opt,
                           Image& inter, RenderStats* stats);

    std::string who_;
    cl::Kernel composite_, warp_;
    std::size_t lx_ = 16, ly_ = 8;  // fixed local size (PoCL compiles one per size)
    std::array<DeviceSliceStack, 3> axes_;
    cl::Buffer place_, shade_, inter_, out_, samples_;
    std::size_t placeCap_ = 0, interCap_ = 0, outCap_ = 0;
};

}  // namespace fsw
