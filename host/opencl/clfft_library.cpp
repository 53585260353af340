// clFFT version query (needs no setup, no device).
#include "opencl/clfft_library.hpp"

#include "opencl/cl_headers.hpp"
// clFFT.h after the OpenCL headers, so CL_TARGET_OPENCL_VERSION is set.
#include <clFFT.h>

namespace fsw::opencl {

std::string clfftVersion() {
    cl_uint major = 0, minor = 0, patch = 0;
    if (clfftGetVersion(&major, &minor, &patch) != CLFFT_SUCCESS) return "unknown";
    return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(patch);
}

}  // namespace fsw::opencl
