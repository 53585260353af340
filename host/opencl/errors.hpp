// OpenCL status codes as names, and the check that turns a failed call into fsw::Error
// naming the call, the code (by name) and the device.
#pragma once
#include <string>

#include "fsw/error.hpp"
#include "opencl/cl_headers.hpp"

namespace fsw::opencl {

// "CL_OUT_OF_RESOURCES" for -5 ...; covers CL_SUCCESS, the standard codes -1..-19 and
// -30..-72, CL_PLATFORM_NOT_FOUND_KHR (-1001) and a few common extension codes;
// "CL_UNKNOWN_ERROR(<code>)" for anything else. (clFFT's own codes can join the table.)
std::string clErrorName(int code);

// "clCreateBuffer failed: CL_INVALID_BUFFER_SIZE (-61) on device 'NAME'" (+ ": detail").
std::string clErrorMessage(const std::string& call, int code, const std::string& device,
                           const std::string& detail = {});

// Throws fsw::Error(clErrorMessage(...)) when status != CL_SUCCESS.
inline void checkCl(cl_int status, const char* call, const std::string& device) {
    if (status != CL_SUCCESS) throw Error(clErrorMessage(call, status, device));
}

}  // namespace fsw::opencl
