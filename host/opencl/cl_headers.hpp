// The one place that includes the OpenCL headers: fixes the API versions the C++ wrapper
// targets (OpenCL 3.0 API, run-time fallbacks for older platforms) and uses it without
// exceptions (every call's status goes through checkCl in opencl/errors.hpp, which throws
// fsw::Error). Kernels are written in OpenCL C 1.2.
#pragma once

#ifndef CL_TARGET_OPENCL_VERSION
#define CL_TARGET_OPENCL_VERSION 300
#endif
#define CL_HPP_TARGET_OPENCL_VERSION 300
// 110, not 120: Debian 12's opencl-clhpp (2023.02.06) defines detail::getContextPlatformVersion
// only when the minimum is below 120 but calls it in CommandQueue whenever the minimum is
// below 200, so 120 does not compile. 110 only adds run-time version checks (images, markers).
#define CL_HPP_MINIMUM_OPENCL_VERSION 110

#include <CL/cl_ext.h>

#include <CL/opencl.hpp>

#ifndef CL_PLATFORM_NOT_FOUND_KHR
#define CL_PLATFORM_NOT_FOUND_KHR -1001
#endif
