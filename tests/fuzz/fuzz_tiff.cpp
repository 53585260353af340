// readTiffStack (OpenImageIO) of a multi-page TIFF: the input is the file, volume.tif.
#include <OpenImageIO/imageio.h>

#include "fsw/volume_io.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    // OpenImageIO's thread pool: one thread, so a run's work (and its leaks) stays on the
    // fuzzer's thread.
    OIIO::attribute("threads", 1);
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
    const std::string path = fsw::fuzz::writeScratch("volume.tif", data, size);
    fsw::fuzz::expectFswErrorsOnly([&] { fsw::readTiffStack(path); });
    return 0;
}
