// NIfTI-1 reader (.nii, .nii.gz) with nifticlib (niftiio) interpreting the header.
//
// Our own check of the 348-byte header comes first (sizeof_hdr, magic, dims, datatype, the
// size limits and, for uncompressed files, the file size). nifticlib then interprets the
// header bytes (nifti_convert_nhdr2nim: byte order, pixdim, scl_slope/scl_inter), which
// must agree with our reading. The samples are read with zlib's gzread (plain or gzip
// files, extension in any case) and byte-swapped here rather than by nifti_image_load(),
// so that a short read (truncated file or gzip stream) is an InputError and NaN/Inf stay
// visible to the NaN policy (see the comment at the read).
//
// Choices:
//  - Supported datatypes: DT_UINT8, DT_UINT16, DT_INT16, DT_FLOAT32; others are refused
//    with the datatype's name.
//  - Dims: 3D, or 4D..7D whose extra dimensions are all 1 (e.g. one time point).
//  - Spacing: |pixdim[1..3]|; 0 or non-finite values become 1 (no error).
//  - Scaling: when scl_slope is finite and non-zero and (slope, inter) != (1, 0), the
//    volume is converted to float32 holding slope * stored + inter (a non-finite scl_inter
//    counts as 0). Otherwise the stored values are kept in their own type.
//  - Orientation (qform/sform) is ignored: samples keep the file's i, j, k order.
#include <nifti1_io.h>

#include <cmath>
#include <cstring>
#include <sstream>
#include <vector>

#include "fsw/error.hpp"
#include "fsw/volume_io.hpp"
#include "io/io_util.hpp"

namespace fsw {

namespace {

struct RawHeader {
    std::vector<uint8_t> bytes;  // the 348 header bytes as stored
    bool swap = false;
    int16_t dim[8] = {};
    int16_t datatype = 0;
    float voxOffset = 0;
};

template <typename T>
T get(const std::vector<uint8_t>& b, std::size_t off, bool swap) {
    T v;
    std::memcpy(&v, b.data() + off, sizeof(T));
    if (swap) io::swapBytes(&v, 1, sizeof(T));
    return v;
}

std::string datatypeName(int dt) {
    std::ostringstream s;
    s << nifti_datatype_string(dt) << " (" << dt << ")";
    return s.str();
}

ScalarType supportedType(const std::string& path, int dt) {
    switch (dt) {
        case DT_UINT8:
            return ScalarType::UInt8;
        case DT_UINT16:
            return ScalarType::UInt16;
        case DT_INT16:
            return ScalarType::Int16;
        case DT_FLOAT32:
            return ScalarType::Float32;
        default:
            break;
    }
    io::fail(path, "unsupported NIfTI datatype " + datatypeName(dt) +
                       " (expected DT_UINT8, DT_UINT16, DT_INT16 or DT_FLOAT32)");
}

RawHeader checkHeader(const std::string& path) {
    const std::vector<uint8_t> b = io::readMaybeGzipPrefix(path, 348);
    if (b.size() < 4) io::fail(path, "truncated NIfTI header: the file is empty or unreadable");
    int32_t sizeofHdr;
    std::memcpy(&sizeofHdr, b.data(), 4);
    int32_t swapped = sizeofHdr;
    io::swapBytes(&swapped, 1, 4);
    RawHeader h;
    if (sizeofHdr == 540 || swapped == 540)
        io::fail(path, "NIfTI-2 files are not supported (expected NIfTI-1, sizeof_hdr 348)");
    if (sizeofHdr == 348) {
        h.swap = false;
    } else if (swapped == 348) {
        h.swap = true;
    } else {
        std::ostringstream s;
        s << "not a NIfTI-1 file: sizeof_hdr is " << sizeofHdr << " (expected 348)";
        io::fail(path, s.str());
    }
    if (b.size() < 348) {
        std::ostringstream s;
        s << "truncated NIfTI header: " << b.size() << " bytes (expected 348)";
        io::fail(path, s.str());
    }
    const char* magic = reinterpret_cast<const char*>(b.data() + 344);
    if (std::memcmp(magic, "n+1\0", 4) != 0) {
        if (std::memcmp(magic, "ni1\0", 4) == 0)
            io::fail(path,
                     "magic 'ni1' marks a two-file (.hdr/.img) NIfTI pair (expected "
                     "'n+1' for a single .nii file)");
        std::string got(magic, 3);
        for (char& c : got)
            if (!std::isprint(static_cast<unsigned char>(c))) c = '?';
        io::fail(path, "bad NIfTI-1 magic '" + got + "' (expected 'n+1')");
    }
    for (int i = 0; i < 8; ++i) h.dim[i] = get<int16_t>(b, 40 + 2 * i, h.swap);
    h.datatype = get<int16_t>(b, 70, h.swap);
    h.voxOffset = get<float>(b, 108, h.swap);
    h.bytes.assign(b.begin(), b.begin() + 348);
    return h;
}

struct NimFree {
    nifti_image* p;
    ~NimFree() {
        if (p) nifti_image_free(p);
    }
};

}  // namespace

Volume readNifti(const std::string& path) {
    const uint64_t fsize = io::fileSize(path);
    const bool gz = io::hasSuffix(path, ".gz");
    const RawHeader h = checkHeader(path);

    // Dims: 3D, or up to 7D with the extra dimensions all 1.
    const int ndim = h.dim[0];
    if (ndim < 3 || ndim > 7) {
        std::ostringstream s;
        s << "dim[0] is " << ndim << " (expected a 3D volume: 3, or 4 with dim[4] = 1)";
        io::fail(path, s.str());
    }
    for (int i = 4; i <= ndim; ++i) {
        if (h.dim[i] != 1) {
            std::ostringstream s;
            s << "dim[" << i << "] is " << h.dim[i] << " (expected 1: only 3D volumes are "
              << "supported" << (i == 4 ? ", not time series" : "") << ")";
            io::fail(path, s.str());
        }
    }
    const Dims dims{h.dim[1], h.dim[2], h.dim[3]};
    const ScalarType stored = supportedType(path, h.datatype);
    checkVolumeSize(dims, scalarSize(stored), path);
    const uint64_t dataBytes =
        uint64_t(dims[0]) * uint64_t(dims[1]) * uint64_t(dims[2]) * scalarSize(stored);
    // The samples start at or after byte 352 (the header plus the 4-byte extension flag) and
    // no later than 2^48 bytes into the data, so that offset + size cannot overflow.
    constexpr double kMaxVoxOffset = 281474976710656.0;  // 2^48
    if (!(h.voxOffset >= 352) || !(h.voxOffset <= kMaxVoxOffset) ||
        h.voxOffset != std::floor(h.voxOffset)) {
        std::ostringstream s;
        s << "vox_offset is " << h.voxOffset << " (expected a whole number in [352, 2^48])";
        io::fail(path, s.str());
    }
    const uint64_t offset = uint64_t(h.voxOffset);
    if (!gz && fsize < offset + dataBytes) {
        std::ostringstream s;
        s << "truncated data: expected " << offset + dataBytes << " bytes (vox_offset " << offset
          << " + " << io::dimsString(dims) << " " << scalarName(stored)
          << " samples), actual file size " << fsize << " bytes";
        io::fail(path, s.str());
    }
    if (!gz && fsize > offset + dataBytes) {
        std::ostringstream s;
        s << "data longer than the header says: expected " << offset + dataBytes
          << " bytes (vox_offset " << offset << " + " << io::dimsString(dims) << " "
          << scalarName(stored) << " samples), actual file size " << fsize << " bytes";
        io::fail(path, s.str());
    }

    // Before the volume is allocated: a tiny gzip file cannot declare a huge volume.
    if (gz) io::checkInflatable(path, fsize, offset + dataBytes, "gzip data");

    // nifticlib interprets the header (byte swapping, dims, pixdim, scaling) from the bytes
    // read above; nifti_image_read() would refuse mixed-case extensions such as ".Nii".
    nifti_set_debug_level(0);  // our messages replace nifticlib's stderr output
    nifti_1_header nhdr;
    static_assert(sizeof nhdr == 348, "NIfTI-1 header is 348 bytes");
    std::memcpy(&nhdr, h.bytes.data(), sizeof nhdr);
    NimFree nim{nifti_convert_nhdr2nim(nhdr, nullptr)};
    if (!nim.p) io::fail(path, "nifticlib could not interpret the NIfTI-1 header");
    if (nim.p->nx != dims[0] || nim.p->ny != dims[1] || nim.p->nz != dims[2] ||
        nim.p->datatype != h.datatype || std::size_t(nim.p->nbyper) != scalarSize(stored))
        io::fail(path, "nifticlib's view of the header disagrees with the file (dims " +
                           io::dimsString(dims) + ", datatype " + datatypeName(h.datatype) + ")");

    const Vec3d spacing = io::sanitizeSpacing(
        {double(nim.p->pixdim[1]), double(nim.p->pixdim[2]), double(nim.p->pixdim[3])});
    const double slope = nim.p->scl_slope;
    const double inter = std::isfinite(nim.p->scl_inter) ? double(nim.p->scl_inter) : 0.0;
    const bool scale = std::isfinite(slope) && slope != 0 && !(slope == 1 && inter == 0);
    const std::size_t n = std::size_t(dims[0] * dims[1] * dims[2]);
    if (scale)  // the stored samples plus the float32 volume
        checkVolumeSize(dims, scalarSize(stored) + 4, path);

    // The samples are read here rather than by nifti_image_load(): nifticlib zero-fills a
    // short read (with only a warning on stderr) and silently replaces NaN/Inf floats by 0,
    // which would hide truncated files and bypass the NaN policy.
    auto readSamples = [&](uint8_t* dst) {
        bool more = false;
        const std::size_t got =
            io::readMaybeGzip(path, offset, dst, std::size_t(dataBytes), gz ? &more : nullptr);
        if (got != std::size_t(dataBytes)) {
            std::ostringstream s;
            s << "truncated data: expected " << dataBytes << " bytes of " << io::dimsString(dims)
              << " " << scalarName(stored) << " samples at vox_offset " << offset << ", got " << got
              << (gz ? " (gzip stream ended early)" : "");
            io::fail(path, s.str());
        }
        if (more) {  // data past what the header says: the dims are wrong
            std::ostringstream s;
            s << "data longer than the header says: expected " << dataBytes << " bytes of "
              << io::dimsString(dims) << " " << scalarName(stored) << " samples at vox_offset "
              << offset << ", the gzip stream holds more (dims disagree with the data size)";
            io::fail(path, s.str());
        }
        if (h.swap) io::swapBytes(dst, n, scalarSize(stored));
    };

    if (!scale) {
        Volume v(dims, stored, spacing);
        readSamples(v.bytes());
        io::finishVolume(v, path);
        return v;
    }
    std::vector<uint8_t> samples(n * scalarSize(stored));
    readSamples(samples.data());
    // Scaled: float32 = slope * stored + inter.
    Volume v(dims, ScalarType::Float32, spacing);
    const uint8_t* src = samples.data();
    uint8_t* dst = v.bytes();
    for (std::size_t i = 0; i < n; ++i) {
        double x = 0;
        switch (stored) {
            case ScalarType::UInt8:
                x = src[i];
                break;
            case ScalarType::UInt16: {
                uint16_t t;
                std::memcpy(&t, src + 2 * i, 2);
                x = t;
                break;
            }
            case ScalarType::Int16: {
                int16_t t;
                std::memcpy(&t, src + 2 * i, 2);
                x = t;
                break;
            }
            case ScalarType::Float32: {
                float t;
                std::memcpy(&t, src + 4 * i, 4);
                x = t;
                break;
            }
        }
        const float f = float(slope * x + inter);
        std::memcpy(dst + 4 * i, &f, 4);
    }
    io::finishVolume(v, path);
    return v;
}

}  // namespace fsw
