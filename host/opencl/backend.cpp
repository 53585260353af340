// Backend names, the environment defaults (FSW_BACKEND, FSW_DEVICE) and the public device list.
#include "fsw/backend.hpp"

#include <cstdlib>

#include "fsw/error.hpp"
#include "opencl/runtime.hpp"
#include "spectral/clfft_version.hpp"

namespace fsw {

Backend parseBackend(const std::string& name) {
    if (name == "cpu") return Backend::Cpu;
    if (name == "opencl") return Backend::OpenCL;
    throw InputError("backend: unknown backend '" + name + "' (expected cpu or opencl)");
}

const char* backendName(Backend b) {
    return b == Backend::OpenCL ? "opencl" : "cpu";
}

Backend backendFromEnv() {
    const char* e = std::getenv("FSW_BACKEND");
    if (!e || !*e) return Backend::Cpu;
    const std::string v = e;
    if (v == "cpu") return Backend::Cpu;
    if (v == "opencl") return Backend::OpenCL;
    throw InputError("FSW_BACKEND='" + v +
                     "': unknown backend (expected cpu or opencl; the tool also takes auto)");
}

std::vector<DeviceInfo> listOpenCLDevices() {
    std::vector<DeviceInfo> out;
    for (const auto& e : opencl::devices()) out.push_back(e.info);
    return out;
}

int resolveOpenCLDevice(int requested) {
    std::string source = "device";
    int index = requested;
    if (requested < -1)
        throw InputError("device " + std::to_string(requested) +
                         ": expected a device index >= 0 (see listOpenCLDevices)");
    if (requested == -1) {
        index = 0;
        source = "default device";
        const char* e = std::getenv("FSW_DEVICE");
        if (e && *e) {
            char* end = nullptr;
            const long v = std::strtol(e, &end, 10);
            if (*end != '\0' || v < 0 || v > 1000000)
                throw InputError(std::string("FSW_DEVICE='") + e +
                                 "': expected a device index >= 0 (see `fsw devices`)");
            index = int(v);
            source = "FSW_DEVICE";
        }
    }
    const auto& list = opencl::devices();
    if (list.empty())
        throw InputError(
            "OpenCL backend: no OpenCL platform found (the OpenCL ICD loader found no "
            "platform or device; install a driver such as pocl-opencl-icd, check "
            "OCL_ICD_VENDORS, or use the CPU backend)");
    if (index >= int(list.size())) {
        std::string names;
        for (const auto& d : list)
            names +=
                (names.empty() ? "" : ", ") + std::to_string(d.info.index) + " = " + d.info.name;
        throw InputError(source + " " + std::to_string(index) + ": no such OpenCL device (" +
                         std::to_string(list.size()) + " found: " + names + ")");
    }
    return index;
}

Backend autoBackend(int* device) {
    int gpu = -1;
    try {
        for (const auto& e : opencl::devices())
            if (e.info.type == "GPU") {
                gpu = e.info.index;
                break;
            }
    } catch (const Error&) {
        gpu = -1;  // an OpenCL that cannot even list its devices: the CPU
    }
    if (device) *device = gpu;
    return gpu >= 0 ? Backend::OpenCL : Backend::Cpu;
}

std::string clfftVersion() {
    return spectral::ocl::clfftVersion();
}

}  // namespace fsw
