// Host-side pieces every OpenCL renderer shares: the shading parameters of kernels/common.cl,
// the arguments of classic.cl's warp kernel, and the device copy of a slice stack.
#pragma once
#include <array>
#include <cstddef>

#include "fsw/error.hpp"
#include "fsw/math.hpp"
#include "fsw/render.hpp"
#include "opencl/runtime.hpp"
#include "render/slice_stack.hpp"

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
            values = ctx.buffer(S.values.size() * sizeof(float), CL_MEM_READ_ONLY);
            ctx.write(values, S.values.size() * sizeof(float), S.values.data());
            source = &S;
        }
        if (withGradients && !hasGradients) {
            if (S.gradients.size() != S.values.size() * 3)
                throw Error(std::string(who) + ": shading needs the slice stack's gradients");
            gradients = ctx.buffer(S.gradients.size() * sizeof(float), CL_MEM_READ_ONLY);
            ctx.write(gradients, S.gradients.size() * sizeof(float), S.gradients.data());
            hasGradients = true;
        }
        return *this;
    }
};

}  // namespace fsw
