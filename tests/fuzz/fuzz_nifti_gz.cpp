// readNifti of a gzip-compressed NIfTI-1 volume (.nii.gz). An input that starts with the gzip
// magic (1f 8b) is the file as it is (corrupt and truncated streams); any other input is the
// uncompressed file, gzip-compressed here (so that mutations reach the header and the samples).
#include "fsw/volume_io.hpp"
#include "fuzz_common.hpp"
#include "io/io_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
    std::string path;
    if (size >= 2 && data[0] == 0x1f && data[1] == 0x8b) {
        path = fsw::fuzz::writeScratch("volume.nii.gz", data, size);
    } else {
        const std::vector<uint8_t> z = fsw::io::gzipCompress(data, size);
        path = fsw::fuzz::writeScratch("volume.nii.gz", z.data(), z.size());
    }
    fsw::fuzz::expectFswErrorsOnly([&] { fsw::readNifti(path); });
    return 0;
}
