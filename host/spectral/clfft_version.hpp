// The clFFT version, in a header free of OpenCL types (the CLI includes it without linking
// OpenCL); defined in clfft_plans.cpp.
#pragma once
#include <string>

namespace fsw::spectral::ocl {

// "2.12.2": the version of the clFFT library fsw is linked against (needs no setup).
std::string clfftVersion();

}  // namespace fsw::spectral::ocl
