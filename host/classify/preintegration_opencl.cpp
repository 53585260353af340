// Pre-integration tables on OpenCL: uploads of the TF pieces (or the integral functions),
// one launch of kernels/preintegration.cl, read-back.
#include "classify/preintegration_opencl.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "fsw/backend.hpp"
#include "opencl/kernels.hpp"
#include "opencl/runtime.hpp"

namespace fsw {

namespace {

// Double precision where the device has fp64 (as the CPU computes), unless FSW_OPENCL_FP32=1
// asks for the float path that devices without fp64 take.
bool useFp64(const DeviceInfo& d) {
    const char* e = std::getenv("FSW_OPENCL_FP32");
    return d.fp64 && !(e && std::strcmp(e, "1") == 0);
}

// A double written so that the compiler reads back the same value.
std::string exactLiteral(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

// Uploads `v` as an array of the device's real type.
cl::Buffer uploadReals(opencl::DeviceContext& ctx, const std::vector<double>& v, bool fp64) {
    const std::size_t n = std::max<std::size_t>(v.size(), 1);
    if (fp64) {
        cl::Buffer b = ctx.buffer(n * sizeof(cl_double), CL_MEM_READ_ONLY);
        if (!v.empty()) ctx.write(b, v.size() * sizeof(cl_double), v.data());
        return b;
    }
    const std::vector<cl_float> f(v.begin(), v.end());
    cl::Buffer b = ctx.buffer(n * sizeof(cl_float), CL_MEM_READ_ONLY);
    if (!f.empty()) ctx.write(b, f.size() * sizeof(cl_float), f.data());
    return b;
}

}  // namespace

PreintegrationTable buildPreintegrationTableOpenCL(int device, const TransferFunction& tf,
                                                   double length, int size,
                                                   PreintegrationMethod method) {
    preint::validate(size, length, "pre-integration table (OpenCL)");
    opencl::DeviceContext& ctx = opencl::deviceContext(resolveOpenCLDevice(device));
    const bool fp64 = useFp64(ctx.info());

    opencl::BuildOptions o;
    o.define("FSW_REAL", fp64 ? "double" : "float");
    o.define("FSW_FP64", fp64 ? 1 : 0);
    o.define("COLOUR_TOLERANCE", exactLiteral(kPreintegrationColourTolerance));
    o.define("MAX_SUBSTEPS", preint::kMaxSubsteps);
    const cl::Program prog =
        ctx.program("preintegration.cl", opencl::kernelSource("preintegration"), o);
    const bool exact = method == PreintegrationMethod::Exact;
    const std::string name = exact ? "preintegrateExact" : "preintegrateFast";
    cl::Kernel k = ctx.kernel(prog, name);

    std::size_t wg = 0;
    ctx.check(k.getWorkGroupInfo(ctx.device(), CL_KERNEL_WORK_GROUP_SIZE, &wg),
              "clGetKernelWorkGroupInfo(CL_KERNEL_WORK_GROUP_SIZE)");
    std::size_t lx = 16, ly = 8;  // fixed local size (PoCL compiles one per size)
    while (lx * ly > wg && lx * ly > 1) (lx >= ly ? lx : ly) /= 2;

    const std::size_t entries = std::size_t(size) * std::size_t(size);
    cl::Buffer out = ctx.buffer(entries * 4 * sizeof(cl_float), CL_MEM_WRITE_ONLY);
    const cl::Buffer nodes = uploadReals(ctx, preint::nodeValues(tf, size), fp64);
    const std::vector<double> pieces = preint::tfPieces(tf);
    // The inputs stay alive until the read-back (a kernel argument does not hold its buffer).
    cl::Buffer pc, tHi, tLo, kHi, kLo;
    if (exact) {
        pc = uploadReals(ctx, pieces, fp64);
        const cl_int nPieces = cl_int(pieces.size() / preint::kPieceStride);
        if (fp64)
            ctx.setArgs(k, name, pc, nodes, out, nPieces, cl_int(size), cl_double(length));
        else
            ctx.setArgs(k, name, pc, nodes, out, nPieces, cl_int(size), cl_float(length));
    } else {
        const preint::FastIntegrals F = preint::fastIntegrals(pieces, size, !fp64);
        tHi = uploadReals(ctx, F.tHi, fp64);
        tLo = uploadReals(ctx, F.tLo, fp64);
        kHi = uploadReals(ctx, F.kHi, fp64);
        kLo = uploadReals(ctx, F.kLo, fp64);
        if (fp64)
            ctx.setArgs(k, name, tHi, tLo, kHi, kLo, nodes, out, cl_int(size), cl_double(length));
        else
            ctx.setArgs(k, name, tHi, tLo, kHi, kLo, nodes, out, cl_int(size), cl_float(length));
    }
    ctx.run2d(k, name, std::size_t(size), std::size_t(size), lx, ly);

    PreintegrationTable table;
    table.size = size;
    table.length = length;
    table.method = method;
    table.rgba.resize(entries * 4);
    ctx.read(out, entries * 4 * sizeof(cl_float), table.rgba.data());
    return table;
}

}  // namespace fsw
