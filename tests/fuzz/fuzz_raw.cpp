// readVolume of a .raw file with its RawLayout taken from the input's first 22 bytes:
//   int16 dims x, y, z (little endian; zero and negative ones included),
//   uint8 type (mod 4: uint8, uint16, int16, float32),
//   uint8 flags (bit 0: big endian; bit 1: header bytes shifted up by 48 bits, an overflow),
//   uint16 header bytes, float32 spacing x, y, z (NaN, Inf and negative ones included);
// the rest is the file. Layouts over 256 MiB are skipped (the file itself is the data, so the
// reader allocates only what the input holds).
#include <cstring>

#include "fsw/volume_io.hpp"
#include "fuzz_common.hpp"

namespace {

template <typename T>
T take(const uint8_t* p) {
    T v;
    std::memcpy(&v, p, sizeof v);
    return v;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
    constexpr std::size_t kLayoutBytes = 22;
    if (size < kLayoutBytes) return 0;
    fsw::RawLayout layout;
    for (int a = 0; a < 3; ++a) layout.dims[a] = take<int16_t>(data + 2 * a);
    static const fsw::ScalarType kTypes[] = {fsw::ScalarType::UInt8, fsw::ScalarType::UInt16,
                                             fsw::ScalarType::Int16, fsw::ScalarType::Float32};
    layout.type = kTypes[data[6] % 4];
    const uint8_t flags = data[7];
    layout.endian = (flags & 1) ? fsw::Endian::Big : fsw::Endian::Little;
    layout.headerBytes = take<uint16_t>(data + 8);
    if (flags & 2) layout.headerBytes <<= 48;
    for (int a = 0; a < 3; ++a) layout.spacing[a] = take<float>(data + 10 + 4 * a);
    uint64_t bytes = fsw::scalarSize(layout.type);
    for (int a = 0; a < 3; ++a)
        if (layout.dims[a] > 0) bytes *= uint64_t(layout.dims[a]);
    if (bytes > (uint64_t(256) << 20)) return 0;
    const std::string path =
        fsw::fuzz::writeScratch("volume.raw", data + kLayoutBytes, size - kLayoutBytes);
    fsw::fuzz::expectFswErrorsOnly([&] { fsw::readVolume(path, &layout); });
    return 0;
}
