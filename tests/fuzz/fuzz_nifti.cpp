// readNifti of a single-file NIfTI-1 volume (.nii): the input is the file.
#include "fsw/volume_io.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
    const std::string path = fsw::fuzz::writeScratch("volume.nii", data, size);
    fsw::fuzz::expectFswErrorsOnly([&] { fsw::readNifti(path); });
    return 0;
}
