// OpenCL C sources embedded into the library at build time (kernels/*.cl, see
// cmake/FswEmbedKernels.cmake): no files are read at run time.
#pragma once
#include <string>
#include <vector>

namespace fsw::opencl {

// The text of kernels/<name>.cl (e.g. "classic"); throws Error for an unknown name.
const std::string& kernelSource(const std::string& name);
// The source a rendering program is built from: kernels/common.cl (arithmetic rules, the
// `real` type, classification and shading shared by every program) followed by <name>.cl.
inline std::string programSource(const std::string& name) {
    return kernelSource("common") + "\n" + kernelSource(name);
}

// Names of every embedded kernel file, sorted.
std::vector<std::string> kernelNames();

}  // namespace fsw::opencl
