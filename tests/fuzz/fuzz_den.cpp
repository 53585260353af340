// readDen of a VolPack .den file: the input is the file.
#include "fsw/volume_io.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
    const std::string path = fsw::fuzz::writeScratch("volume.den", data, size);
    fsw::fuzz::expectFswErrorsOnly([&] { fsw::readDen(path); });
    return 0;
}
