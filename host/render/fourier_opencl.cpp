// The Fourier-domain shear-warp on OpenCL: not yet implemented.
#include "render/fourier_opencl.hpp"

#include "fsw/error.hpp"

namespace fsw {

struct FourierOpenCL::State {};

FourierOpenCL::FourierOpenCL(int device) : device_(device) {
    throw InputError(
        "--backend opencl: the Fourier method runs on the CPU backend only in this version of "
        "fsw (not yet on OpenCL)");
}
FourierOpenCL::~FourierOpenCL() = default;
int FourierOpenCL::device() const {
    return device_;
}
Image FourierOpenCL::render(const FourierDeviceFrame&, Image&, FourierStageTimes&) {
    throw InputError("--backend opencl: the Fourier method is not yet available on OpenCL");
}

}  // namespace fsw
