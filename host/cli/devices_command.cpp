// fsw devices: the OpenCL platforms and devices, numbered as --device / FSW_DEVICE expect.
#include <cstdio>
#include <string>

#include "commands.hpp"
#include "fsw/backend.hpp"

namespace fsw::cli {

std::function<int()> addDevicesCommand(CLI::App& app) {
    app.add_subcommand("devices",
                       "List OpenCL platforms and devices (index for --device / FSW_DEVICE)");
    return []() {
        const std::vector<DeviceInfo> devs = listOpenCLDevices();
        if (devs.empty()) {
            std::printf(
                "no OpenCL platform found (the OpenCL ICD loader found no platform or device; "
                "install a driver such as pocl-opencl-icd, or check OCL_ICD_VENDORS).\n"
                "fsw render runs on the CPU backend (--backend cpu).\n");
            return 0;
        }
        std::printf("OpenCL devices (%zu; clFFT %s):\n", devs.size(), clfftVersion().c_str());
        std::string platform;
        for (const DeviceInfo& d : devs) {
            if (d.platform != platform) {
                platform = d.platform;
                std::printf("platform: %s\n", platform.c_str());
            }
            std::printf("  [%d] %s\n", d.index, d.name.c_str());
            std::printf("      type %s, %d compute units, %.1f GiB, fp64 %s, %s\n", d.type.c_str(),
                        d.computeUnits, double(d.globalMemBytes) / (1024.0 * 1024.0 * 1024.0),
                        d.fp64 ? "yes" : "no", d.version.c_str());
        }
        return 0;
    };
}

}  // namespace fsw::cli
