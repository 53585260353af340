// VolPack .den reader (the format of VolPack's examples/denfile.c).
//
// 62-byte header of 16-bit shorts and one 32-bit int, in the byte order of the machine
// that wrote it:
//   map_version (1: the magic; read as 0x0100 it means the other byte order)
//   orig_min[3] orig_max[3] orig_len[3] extr_min[3] extr_max[3] extr_len[3]
//   map_min[3] map_max[3] map_len[3] map_warps   (shorts)
//   map_length = map_len[0] * map_len[1] * map_len[2]   (int)
// then map_length uint8 densities, x fastest. The dims are map_len; spacing is 1.
#include <cstring>
#include <sstream>

#include "fsw/error.hpp"
#include "fsw/volume_io.hpp"
#include "io/io_util.hpp"

namespace fsw {

namespace {
constexpr std::size_t kDenHeaderBytes = 62;
}

Volume readDen(const std::string& path) {
    return readDen(path, ReadOptions{});
}

Volume readDen(const std::string& path, const ReadOptions& options, ReadInfo* info) {
    const uint64_t fsize = io::fileSize(path);
    io::checkFrame(path, options, 1, 1, info);
    if (fsize < 2) io::fail(path, "truncated .den file: no header (expected 62 bytes)");
    uint8_t hdr[kDenHeaderBytes] = {};
    io::readExact(path, 0, hdr, fsize < kDenHeaderBytes ? std::size_t(fsize) : kDenHeaderBytes);
    Endian endian;
    if (hdr[0] == 1 && hdr[1] == 0)
        endian = Endian::Little;
    else if (hdr[0] == 0 && hdr[1] == 1)
        endian = Endian::Big;
    else {
        std::ostringstream s;
        s << "not a VolPack .den file: bad magic (map_version) bytes 0x" << std::hex << int(hdr[0])
          << " 0x" << int(hdr[1]) << " (expected version 1: 01 00 or 00 01)";
        io::fail(path, s.str());
    }
    if (fsize < kDenHeaderBytes) {
        std::ostringstream s;
        s << "truncated .den header: " << fsize << " bytes (expected 62)";
        io::fail(path, s.str());
    }
    auto shortAt = [&](std::size_t off) {
        int16_t v;
        std::memcpy(&v, hdr + off, 2);
        io::toNative(&v, 1, 2, endian);
        return v;
    };
    // map_len is the 9th triple: offset 2 + 8 * 6 = 50.
    const Dims dims{shortAt(50), shortAt(52), shortAt(54)};
    int32_t mapLength;
    std::memcpy(&mapLength, hdr + 58, 4);
    io::toNative(&mapLength, 1, 4, endian);
    checkVolumeSize(dims, 1, path);
    const uint64_t n = uint64_t(dims[0]) * uint64_t(dims[1]) * uint64_t(dims[2]);
    if (mapLength < 0 || uint64_t(mapLength) != n) {
        std::ostringstream s;
        s << "inconsistent .den header: map_length " << mapLength << " (expected map_len "
          << io::dimsString(dims) << " = " << n << ")";
        io::fail(path, s.str());
    }
    if (fsize != kDenHeaderBytes + n) {
        std::ostringstream s;
        s << (fsize < kDenHeaderBytes + n ? "truncated data"
                                          : "file size disagrees with the header")
          << ": dims " << io::dimsString(dims) << " need " << kDenHeaderBytes + n
          << " bytes (62-byte header + " << n << " uint8 samples), actual " << fsize << " bytes";
        io::fail(path, s.str());
    }
    Volume v(dims, ScalarType::UInt8);
    io::readExact(path, kDenHeaderBytes, v.bytes(), v.byteSize());
    io::finishVolume(v, path, options, info);
    return v;
}

}  // namespace fsw
