// Compute backends and OpenCL devices. Devices are numbered by one flat index over all
// platforms (platform order of the ICD loader, then device order within each platform), the
// numbering `fsw devices` prints.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "fsw/export.hpp"

namespace fsw {

enum class Backend { Cpu, OpenCL };

// "cpu" or "opencl"; throws InputError naming the backend and the choices for anything else.
FSW_API Backend parseBackend(const std::string& name);
FSW_API const char* backendName(Backend b);
// The backend named by the environment variable FSW_BACKEND (cpu|opencl), Cpu when unset
// or empty; throws InputError naming FSW_BACKEND for any other value.
FSW_API Backend backendFromEnv();

struct FSW_API DeviceInfo {
    int index = 0;  // flat index over all platforms
    std::string platform, name, version;
    std::string type;  // "CPU", "GPU", "accelerator", "custom" or "default"
    int computeUnits = 0;
    uint64_t globalMemBytes = 0;
    bool fp64 = false;
};

// Every OpenCL device of every platform. Empty (no exception, no hang) when there is no
// platform or the ICD loader finds none (CL_PLATFORM_NOT_FOUND_KHR); enumerated once per
// process. Throws Error for any other OpenCL failure.
FSW_API std::vector<DeviceInfo> listOpenCLDevices();

// Resolves a device index: `requested` >= 0 as given, -1 = the environment variable
// FSW_DEVICE, else 0. Throws InputError when there is no OpenCL platform/device or no such
// index (the message lists the devices found).
FSW_API int resolveOpenCLDevice(int requested = -1);

// What "auto" (`fsw render --backend auto`, FSW_BACKEND=auto) chooses: the first OpenCL GPU
// (its flat index in *device when given), else the CPU (*device = -1). Never throws for a
// missing OpenCL platform.
FSW_API Backend autoBackend(int* device = nullptr);

// The version of clFFT, the OpenCL backend's FFT library ("2.12.2"; needs no device).
FSW_API std::string clfftVersion();

}  // namespace fsw
