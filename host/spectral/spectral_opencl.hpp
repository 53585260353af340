// OpenCL twins of the spectral operations (kernels/spectral.cl): the same names and meaning
// as the CPU reference in resize.hpp and factors.hpp, float data (complex interleaved, the
// stored layout of spectrum.hpp) in device buffers. Results agree with the CPU's float path
// to rounding (the kernels repeat its arithmetic, no FMA contraction).
//
// The device forms enqueue on ctx.queue() (in order) and return without waiting; the host
// forms (device index + Spectrum<float>) upload, run, download and wait: for tests and tools.
// Every failure is an fsw::Error (std::invalid_argument for a bad shape, axis or length).
#pragma once
#include <complex>
#include <cstdint>
#include <vector>

#include "opencl/runtime.hpp"
#include "spectral/factors.hpp"
#include "spectral/spectrum.hpp"

namespace fsw::spectral::ocl {

// out (shape.withLength(axis, m)) = zeroPad / crop of in (shape) along `axis`; in != out.
void zeroPad(opencl::DeviceContext& ctx, const ::cl::Buffer& in, const SpectrumShape& shape,
             int axis, int64_t m, const ::cl::Buffer& out);
void crop(opencl::DeviceContext& ctx, const ::cl::Buffer& in, const SpectrumShape& shape, int axis,
          int64_t m, const ::cl::Buffer& out);
// data[.., q, ..] *= factors[q] along `axis` (shape.storedLength(axis) entries), in place.
void multiplyAlongAxis(opencl::DeviceContext& ctx, const ::cl::Buffer& data,
                       const SpectrumShape& shape, int axis, const ::cl::Buffer& factors);
void multiplyRealAlongAxis(opencl::DeviceContext& ctx, const ::cl::Buffer& data,
                           const SpectrumShape& shape, int axis, const ::cl::Buffer& factors);
// data[i0, i1, k] *= factors2d[i0 + stored0 i1] for every slice k.
void multiplySlices(opencl::DeviceContext& ctx, const ::cl::Buffer& data,
                    const SpectrumShape& shape, const ::cl::Buffer& factors2d);
// enforceHermitian (hermitian.hpp), in place.
void enforceHermitian(opencl::DeviceContext& ctx, const ::cl::Buffer& data,
                      const SpectrumShape& shape);

// Host forms on device `device` (flat index, see opencl::devices()).
Spectrum<float> zeroPad(int device, const Spectrum<float>& in, int axis, int64_t m);
Spectrum<float> crop(int device, const Spectrum<float>& in, int axis, int64_t m);
void multiplyAlongAxis(int device, Spectrum<float>& X, int axis,
                       const std::vector<std::complex<float>>& factors);
void multiplyAlongAxis(int device, Spectrum<float>& X, int axis, const std::vector<float>& factors);
void multiplySlices(int device, Spectrum<float>& X,
                    const std::vector<std::complex<float>>& factors2d);
// The operations of factors.hpp (factors computed on the host, as on the CPU).
void phaseShift(int device, Spectrum<float>& X, int axis, double f);
void derivative(int device, Spectrum<float>& X, int axis, int64_t nOriginal);
void applyWindow(int device, Spectrum<float>& X, int axis, Window window);
void enforceHermitian(int device, Spectrum<float>& X);

}  // namespace fsw::spectral::ocl
