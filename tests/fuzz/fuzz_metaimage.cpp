// readMetaImage of a MetaImage file with its data attached (.mha, ElementDataFile = LOCAL): the
// input is the file.
#include "fsw/volume_io.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
    const std::string path = fsw::fuzz::writeScratch("volume.mha", data, size);
    fsw::fuzz::expectFswErrorsOnly([&] { fsw::readMetaImage(path); });
    return 0;
}
