// OpenCL twins of the spectral operations: host orchestration of kernels/spectral.cl.
#include "spectral/spectral_opencl.hpp"

#include <limits>
#include <stdexcept>
#include <string>

#include "opencl/kernels.hpp"
#include "spectral/resize.hpp"

namespace fsw::spectral::ocl {

namespace {

constexpr std::size_t kLocalX = 64, kLocalY = 1;  // fixed (PoCL compiles one per size)

cl::Kernel kernelFor(opencl::DeviceContext& ctx, const char* name) {
    const cl::Program prog =
        ctx.program("spectral.cl", opencl::kernelSource("spectral"), opencl::BuildOptions{});
    return ctx.kernel(prog, name);
}

cl_int toInt(int64_t v, const char* what) {
    if (v < 0 || v > std::numeric_limits<cl_int>::max())
        throw std::invalid_argument(std::string("spectral OpenCL: ") + what + " " +
                                    std::to_string(v) + " does not fit the kernels' int");
    return cl_int(v);
}

struct Lines {
    int64_t inner = 1, len = 1, outer = 1;
};

Lines linesOf(const Dims3& stored, int axis) {
    Lines l;
    for (int a = 0; a < axis; ++a) l.inner *= stored[a];
    for (int a = axis + 1; a < 3; ++a) l.outer *= stored[a];
    l.len = stored[axis];
    return l;
}

void checkResize(const SpectrumShape& shape, int axis, int64_t m, bool pad) {
    checkShape(shape, axis);
    const int64_t n = shape.n[axis];
    if (m < 1 || (pad && m < n) || (!pad && m > n))
        throw std::invalid_argument(std::string(pad ? "zeroPad" : "crop") + ": length " +
                                    std::to_string(n) + " -> " + std::to_string(m) +
                                    " along axis " + std::to_string(axis));
}

std::size_t bytesOf(const SpectrumShape& s) {
    return std::size_t(s.storedSize()) * sizeof(std::complex<float>);
}

void resize(opencl::DeviceContext& ctx, const cl::Buffer& in, const SpectrumShape& shape, int axis,
            int64_t m, const cl::Buffer& out, bool pad) {
    checkResize(shape, axis, m, pad);
    const SpectrumShape outShape = shape.withLength(axis, m);
    const int64_t n = shape.n[axis];
    if (m == n) {
        const cl_int st =
            ctx.queue().enqueueCopyBuffer(in, out, 0, 0, bytesOf(shape), nullptr, nullptr);
        ctx.check(st, "clEnqueueCopyBuffer");
        return;
    }
    const Lines li = linesOf(shape.stored(), axis), lo = linesOf(outShape.stored(), axis);
    const cl_int half = shape.axisLayout(axis) == Layout::Half ? 1 : 0;
    const double scale = double(m) / double(n);
    const char* name = pad ? "zero_pad" : "crop";
    cl::Kernel k = kernelFor(ctx, name);
    const cl_int inner = toInt(li.inner, "inner"), lenIn = toInt(li.len, "length"),
                 lenOut = toInt(lo.len, "length"), outer = toInt(li.outer, "outer");
    toInt(lo.inner * lo.len, "line size");
    if (pad)
        ctx.setArgs(k, name, in, out, inner, lenIn, lenOut, outer, cl_int(n), cl_int(m), half,
                    cl_float(float(1.0 * scale)), cl_float(float(0.5 * scale)));
    else
        ctx.setArgs(k, name, in, out, inner, lenIn, lenOut, outer, cl_int(n), cl_int(m), half,
                    cl_float(float(scale)), toInt(shape.n[1], "n1"), toInt(shape.n[2], "n2"));
    ctx.run2d(k, name, std::size_t(lo.inner * lo.len), std::size_t(lo.outer), kLocalX, kLocalY);
}

void multiplyLines(opencl::DeviceContext& ctx, const cl::Buffer& data, const SpectrumShape& shape,
                   int axis, const cl::Buffer& factors, const char* name) {
    checkShape(shape, axis);
    const Lines l = linesOf(shape.stored(), axis);
    cl::Kernel k = kernelFor(ctx, name);
    ctx.setArgs(k, name, data, factors, toInt(l.inner, "inner"), toInt(l.len, "length"),
                toInt(l.outer, "outer"));
    toInt(l.inner * l.len, "line size");
    ctx.run2d(k, name, std::size_t(l.inner * l.len), std::size_t(l.outer), kLocalX, kLocalY);
}

template <typename V>
cl::Buffer upload(opencl::DeviceContext& ctx, const V* p, std::size_t count) {
    const std::size_t bytes = count * sizeof(V);
    cl::Buffer b = ctx.buffer(bytes == 0 ? sizeof(V) : bytes);
    if (bytes) ctx.write(b, bytes, p);
    return b;
}

void checkFactors(std::size_t got, int64_t want, const char* what) {
    if (int64_t(got) != want)
        throw std::invalid_argument(std::string(what) + ": " + std::to_string(got) +
                                    " factors, expected " + std::to_string(want));
}

}  // namespace

void zeroPad(opencl::DeviceContext& ctx, const cl::Buffer& in, const SpectrumShape& shape, int axis,
             int64_t m, const cl::Buffer& out) {
    resize(ctx, in, shape, axis, m, out, true);
}

void crop(opencl::DeviceContext& ctx, const cl::Buffer& in, const SpectrumShape& shape, int axis,
          int64_t m, const cl::Buffer& out) {
    resize(ctx, in, shape, axis, m, out, false);
}

void multiplyAlongAxis(opencl::DeviceContext& ctx, const cl::Buffer& data,
                       const SpectrumShape& shape, int axis, const cl::Buffer& factors) {
    multiplyLines(ctx, data, shape, axis, factors, "multiply_along_axis");
}

void multiplyRealAlongAxis(opencl::DeviceContext& ctx, const cl::Buffer& data,
                           const SpectrumShape& shape, int axis, const cl::Buffer& factors) {
    multiplyLines(ctx, data, shape, axis, factors, "multiply_real_along_axis");
}

void multiplySlices(opencl::DeviceContext& ctx, const cl::Buffer& data, const SpectrumShape& shape,
                    const cl::Buffer& factors2d) {
    checkShape(shape, 0);
    const Dims3 s = shape.stored();
    cl::Kernel k = kernelFor(ctx, "multiply_slices");
    ctx.setArgs(k, "multiply_slices", data, factors2d, toInt(s[0] * s[1], "plane"),
                toInt(s[2], "slices"));
    ctx.run2d(k, "multiply_slices", std::size_t(s[0] * s[1]), std::size_t(s[2]), kLocalX, kLocalY);
}

void enforceHermitian(opencl::DeviceContext& ctx, const cl::Buffer& data,
                      const SpectrumShape& shape) {
    checkShape(shape, 0);
    const Dims3 s = shape.stored();
    cl::Kernel k = kernelFor(ctx, "hermitian_fixup");
    ctx.setArgs(k, "hermitian_fixup", data, toInt(s[0], "s0"), toInt(s[1], "s1"), toInt(s[2], "s2"),
                toInt(shape.n[0], "n0"), toInt(shape.n[1], "n1"), toInt(shape.n[2], "n2"));
    toInt(s[1] * s[2], "planes");
    ctx.run2d(k, "hermitian_fixup", std::size_t(s[0]), std::size_t(s[1] * s[2]), kLocalX, kLocalY);
}

namespace {

Spectrum<float> resizeHost(int device, const Spectrum<float>& in, int axis, int64_t m, bool pad) {
    checkResize(in.shape, axis, m, pad);
    opencl::DeviceContext& ctx = opencl::deviceContext(device);
    Spectrum<float> out(in.shape.withLength(axis, m));
    const cl::Buffer bin = upload(ctx, in.ptr(), in.data.size());
    const cl::Buffer bout = ctx.buffer(bytesOf(out.shape));
    resize(ctx, bin, in.shape, axis, m, bout, pad);
    ctx.read(bout, bytesOf(out.shape), out.ptr());
    ctx.finish();
    return out;
}

template <typename F>
void multiplyHost(int device, Spectrum<float>& X, int axis, const std::vector<F>& factors,
                  const char* name) {
    checkShape(X.shape, axis);
    checkFactors(factors.size(), X.shape.storedLength(axis), name);
    opencl::DeviceContext& ctx = opencl::deviceContext(device);
    const cl::Buffer data = upload(ctx, X.ptr(), X.data.size());
    const cl::Buffer f = upload(ctx, factors.data(), factors.size());
    multiplyLines(ctx, data, X.shape, axis, f, name);
    ctx.read(data, bytesOf(X.shape), X.ptr());
    ctx.finish();
}

}  // namespace

Spectrum<float> zeroPad(int device, const Spectrum<float>& in, int axis, int64_t m) {
    return resizeHost(device, in, axis, m, true);
}

Spectrum<float> crop(int device, const Spectrum<float>& in, int axis, int64_t m) {
    return resizeHost(device, in, axis, m, false);
}

void multiplyAlongAxis(int device, Spectrum<float>& X, int axis,
                       const std::vector<std::complex<float>>& factors) {
    multiplyHost(device, X, axis, factors, "multiply_along_axis");
}

void multiplyAlongAxis(int device, Spectrum<float>& X, int axis,
                       const std::vector<float>& factors) {
    multiplyHost(device, X, axis, factors, "multiply_real_along_axis");
}

void multiplySlices(int device, Spectrum<float>& X,
                    const std::vector<std::complex<float>>& factors2d) {
    checkShape(X.shape, 0);
    checkFactors(factors2d.size(), X.shape.storedLength(0) * X.shape.n[1], "multiply_slices");
    opencl::DeviceContext& ctx = opencl::deviceContext(device);
    const cl::Buffer data = upload(ctx, X.ptr(), X.data.size());
    const cl::Buffer f = upload(ctx, factors2d.data(), factors2d.size());
    multiplySlices(ctx, data, X.shape, f);
    ctx.read(data, bytesOf(X.shape), X.ptr());
    ctx.finish();
}

void phaseShift(int device, Spectrum<float>& X, int axis, double f) {
    checkShape(X.shape, axis);
    multiplyAlongAxis(device, X, axis,
                      phaseShiftFactors<float>(X.shape.n[axis], f, X.shape.axisLayout(axis)));
}

void derivative(int device, Spectrum<float>& X, int axis, int64_t nOriginal) {
    checkShape(X.shape, axis);
    multiplyAlongAxis(
        device, X, axis,
        derivativeFactors<float>(X.shape.n[axis], nOriginal, X.shape.axisLayout(axis)));
}

void applyWindow(int device, Spectrum<float>& X, int axis, Window window) {
    checkShape(X.shape, axis);
    multiplyAlongAxis(device, X, axis,
                      windowFactors<float>(window, X.shape.n[axis], X.shape.axisLayout(axis)));
}

void enforceHermitian(int device, Spectrum<float>& X) {
    checkShape(X.shape, 0);
    opencl::DeviceContext& ctx = opencl::deviceContext(device);
    const cl::Buffer data = upload(ctx, X.ptr(), X.data.size());
    enforceHermitian(ctx, data, X.shape);
    ctx.read(data, bytesOf(X.shape), X.ptr());
    ctx.finish();
}

}  // namespace fsw::spectral::ocl
