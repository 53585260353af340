// clFFT plans made once per (context, descriptor) and cached: C2C (forward, backward), R2C and
// C2R, float and double (fp64 devices), over the leading axes of a dense 3D array (1D lines,
// batched 2D slices, 3D), out of place, unnormalized as in FFTW (spectrum.hpp's convention;
// clFFT's default backward scale 1/N is set to 1). The descriptor is spectral::FftDesc
// (fftw_plans.hpp), so a clFFT transform and its FFTW twin are described alike.
//
// Supported: axes 1 (1D, batch dims[1] dims[2]), 3 (2D, batch dims[2]), 7 (3D), or 4 for C2C
// only (lines along axis 2, batch dims[0] dims[1]: the k transform of the mixed-domain
// volume); inPlace false; threads and rigor are ignored. clFFT implements only lengths whose
// prime factors are 2, 3, 5, 7, 11 and 13: any other transformed length is an fsw::Error
// naming it (checked before clFFT is asked, which would answer CLFFT_NOTIMPLEMENTED).
//
// clfftSetup runs once per process, on first use. clfftTeardown runs once at process exit,
// from an exit handler registered right after clfftSetup: it destroys every cached plan, then
// tears clFFT down, before clFFT's and the OpenCL driver's own static objects are destroyed
// (they were all made earlier; the DeviceContexts of opencl/runtime.hpp are never destroyed).
// This is the one OpenCL/clFFT work done at exit; using clFFT later (from another exit handler
// or static destructor) is an fsw::Error. AddressSanitizer builds skip the teardown unless
// ASAN_OPTIONS holds new_delete_type_mismatch=0 (clFFT 2.12 bug, see clfft_plans.cpp).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

#include "opencl/runtime.hpp"
#include "spectral/clfft_version.hpp"
#include "spectral/fftw_plans.hpp"

namespace fsw::spectral::ocl {

// Whether clFFT implements a transform of length n (13-smooth).
bool clfftSupportsLength(int64_t n);

// Enqueues `desc` on ctx.queue(): `in` holds desc.inputElements() and `out`
// desc.outputElements() elements (complex: 2 reals; real: 1) of desc.precision; in != out.
// Thread-safe: the cache's lock is held from the plan lookup through the enqueue, so threads
// sharing a plan (renderers on one device) never enqueue it at once.
// Throws fsw::Error for an unsupported descriptor or a clFFT failure (status by name).
void clfftExecute(opencl::DeviceContext& ctx, const FftDesc& desc, const ::cl::Buffer& in,
                  const ::cl::Buffer& out);

// Host form on device `device`: uploads `in`, runs, downloads into `out`, waits.
void clfftTransform(int device, const FftDesc& desc, const void* in, void* out);

// Plans built so far (cache entries), and the clFFT status name ("CLFFT_NOTIMPLEMENTED").
std::size_t clfftPlanCacheSize();
std::string clfftStatusName(int status);

}  // namespace fsw::spectral::ocl
