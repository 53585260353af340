// readNrrd of a detached NRRD header (.nhdr) and its data file.
// The input up to its first NUL byte is the header, written as volume.nhdr; the bytes after it are
// the data file, written as data.raw (the name the seeds' headers give).
#include "fsw/volume_io.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
    const fsw::fuzz::Split s = fsw::fuzz::splitAtNul(data, size);
    const std::string path = fsw::fuzz::writeScratch("volume.nhdr", s.head, s.headSize);
    fsw::fuzz::writeScratch("data.raw", s.tail, s.tailSize);
    fsw::fuzz::expectFswErrorsOnly([&] { fsw::readNrrd(path); });
    return 0;
}
