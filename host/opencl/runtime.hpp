// The OpenCL runtime layer: device enumeration (one flat index over all platforms), a
// process-wide context + in-order queue per device, and a program cache keyed by device,
// build options and source hash. Every failure is an fsw::Error naming the call, the CL
// status by name and the device; build failures carry the full build log.
//
// Quirks met so far (PoCL 3.1 CPU device, ocl-icd, Debian 12's opencl-clhpp):
// - PoCL compiles a work-group function per local size at the first launch with that size:
//   launch with a fixed local size (run2d) rather than NullRange, or every new image size
//   costs a compile. Its kernel cache (~/.cache/pocl, POCL_CACHE_DIR) makes later processes
//   fast: classic.cl takes ~1.7 s cold, ~0.1 s warm here.
// - OpenCL C contracts a * b + c into fma by default; kernels that must match the CPU
//   bit for bit say #pragma OPENCL FP_CONTRACT OFF.
// - ocl-icd answers CL_PLATFORM_NOT_FOUND_KHR (-1001) when no vendor is found
//   (OCL_ICD_VENDORS=/nonexistent): that is "no devices", not an error.
// - opencl-clhpp 2023.02.06 does not compile with CL_HPP_MINIMUM_OPENCL_VERSION 120
//   (see cl_headers.hpp).
#pragma once
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "fsw/backend.hpp"
#include "opencl/cl_headers.hpp"
#include "opencl/errors.hpp"

namespace fsw::opencl {

struct DeviceEntry {
    DeviceInfo info;
    cl::Platform platform;
    cl::Device device;
};

// Every device of every platform, enumerated once per process (empty when the ICD loader
// finds no platform).
const std::vector<DeviceEntry>& devices();

// Compile-time parameters of a program, passed as "-D NAME=VALUE" options (sorted by name,
// so equal sets give equal keys) followed by free-form compiler flags.
struct BuildOptions {
    std::map<std::string, std::string> defines;
    std::string flags;

    BuildOptions& define(const std::string& name, const std::string& value = "1");
    BuildOptions& define(const std::string& name, long long value) {
        return define(name, std::to_string(value));
    }
    // Throws Error for a name that is not an identifier or a value holding white space.
    std::string str() const;
};

// 64-bit FNV-1a of the text (the program cache's source key).
uint64_t sourceHash(const std::string& text);

// One device's context, queue and program cache; shared by every renderer in the process.
class DeviceContext {
  public:
    explicit DeviceContext(const DeviceEntry& entry);
    DeviceContext(const DeviceContext&) = delete;
    DeviceContext& operator=(const DeviceContext&) = delete;

    const DeviceInfo& info() const { return info_; }
    const std::string& name() const { return info_.name; }
    const cl::Device& device() const { return device_; }
    const cl::Context& context() const { return context_; }
    cl::CommandQueue& queue() { return queue_; }

    // Throws Error(call, status, this device) unless status is CL_SUCCESS.
    void check(cl_int status, const std::string& call) const;

    // The program for (source, options), built on first request and cached; `label` names
    // the source in error messages (e.g. "classic.cl"). A failed build throws Error with the
    // options and the full build log, and is not cached.
    cl::Program program(const std::string& label, const std::string& source,
                        const BuildOptions& options);
    // Programs actually built (cache misses) so far on this device.
    int programBuilds() const;

    cl::Kernel kernel(const cl::Program& program, const std::string& name);
    // A device buffer. A request over maxAllocBytes() is refused before the driver sees it:
    // InputError naming the bytes, the limit and the device (a request that cannot fit).
    cl::Buffer buffer(std::size_t bytes, cl_mem_flags flags = CL_MEM_READ_WRITE);
    // The largest buffer: the device's CL_DEVICE_MAX_MEM_ALLOC_SIZE (at most its global
    // memory), lowered by the environment variable FSW_OPENCL_MAX_ALLOC (bytes) when set,
    // e.g. to leave room on a shared device.
    uint64_t maxAllocBytes() const;
    void write(const cl::Buffer& b, std::size_t bytes, const void* src, std::size_t offset = 0);
    void read(const cl::Buffer& b, std::size_t bytes, void* dst, std::size_t offset = 0);
    void fill(const cl::Buffer& b, std::size_t bytes, cl_uint value = 0);
    void finish();

    // Sets every argument of `k` in order (`what` names the kernel in errors).
    template <typename... Args>
    void setArgs(cl::Kernel& k, const std::string& what, const Args&... args) {
        cl_uint i = 0;
        (setArg(k, what, i++, args), ...);
    }
    // Enqueues a 2D range: the global size is rounded up to a multiple of the local size
    // (kernels test their bounds). A fixed local size also spares PoCL a recompile per size.
    void run2d(cl::Kernel& k, const std::string& what, std::size_t gx, std::size_t gy,
               std::size_t lx, std::size_t ly);

  private:
    template <typename T>
    void setArg(cl::Kernel& k, const std::string& what, cl_uint index, const T& value) {
        const cl_int st = k.setArg(index, value);
        if (st != CL_SUCCESS)
            throw Error(clErrorMessage("clSetKernelArg", st, info_.name,
                                       what + " argument " + std::to_string(index)));
    }

    DeviceInfo info_;
    uint64_t deviceMaxAlloc_ = 0;
    cl::Device device_;
    cl::Context context_;
    cl::CommandQueue queue_;
    mutable std::mutex mutex_;
    struct Key {
        std::string options;
        uint64_t hash;
        bool operator<(const Key& o) const {
            return hash != o.hash ? hash < o.hash : options < o.options;
        }
    };
    std::map<Key, cl::Program> programs_;
    int builds_ = 0;
};

// The process-wide context of device `index` (flat index, already resolved), created on first
// use and never destroyed (no OpenCL call runs during static destruction, when the ICD
// loader or driver may already be gone). Throws Error for an index out of range.
DeviceContext& deviceContext(int index);

}  // namespace fsw::opencl
