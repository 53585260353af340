// NIfTI-1 and NIfTI-2 reader (.nii, .nii.gz); nifticlib (niftiio) interprets NIfTI-1 headers.
//
// Our own check of the header comes first (sizeof_hdr, magic, dims, datatype, the size limits
// and, for uncompressed files, the file size). For NIfTI-1 (348 bytes) nifticlib then
// interprets the header bytes (nifti_convert_nhdr2nim: byte order, pixdim,
// scl_slope/scl_inter), which must agree with our reading. NIfTI-2 (540 bytes, magic "n+2",
// 64-bit dims and vox_offset, double pixdim and scaling) is parsed here from the field
// offsets of nifti2.h; it reads as NIfTI-1 does. The samples are read with zlib's gzread (plain or
// gzip files, extension in any case) and byte-swapped here rather than by nifti_image_load(), so
// that a short read (truncated file or gzip stream) is an InputError and NaN/Inf stay visible to
// the NaN policy (see the comment at the read).
//
// Choices:
//  - Supported datatypes: DT_UINT8, DT_INT8, DT_UINT16, DT_INT16, DT_UINT32, DT_INT32,
//    DT_FLOAT32, DT_FLOAT64, each read as the ScalarType of its size and sign; others are
//    refused with the datatype's name.
//  - Dims: 3D; dim[4] > 1 (dim[0] >= 4) is a time series and dim[5] > 1 (dim[0] >= 5) a
//    vector: one frame (ReadOptions::frame) of one component (ReadOptions::component) is
//    read, at its own offset (x, y, z, t, u from fastest to slowest); dim[6] and dim[7] must
//    be 1.
//  - Spacing: |pixdim[1..3]|; 0 or non-finite values become 1 (no error).
//  - Scaling: when scl_slope is finite and non-zero and (slope, inter) != (1, 0), the
//    volume is converted to float32 (float64 for stored int32, uint32 and float64) holding
//    slope * stored + inter (a non-finite scl_inter counts as 0). Otherwise the stored values
//    are kept in their own type.
//  - Orientation (qform/sform) is ignored: samples keep the file's i, j, k order.
#include <nifti1_io.h>

#include <cmath>
#include <cstring>
#include <sstream>
#include <vector>

#include "fsw/error.hpp"
#include "fsw/volume_io.hpp"
#include "io/in_place.hpp"
#include "io/io_util.hpp"

namespace fsw {

namespace {

struct RawHeader {
    int version = 1;             // 1 or 2
    std::vector<uint8_t> bytes;  // the header bytes as stored (348 or 540)
    bool swap = false;
    int64_t dim[8] = {};
    int16_t datatype = 0;
    double voxOffset = 0;
    // NIfTI-2 only (NIfTI-1's come from nifticlib): pixdim[1..3], scl_slope, scl_inter.
    double pixdim[4] = {};
    double slope = 0, inter = 0;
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
        case DT_INT8:
            return ScalarType::Int8;
        case DT_INT32:
            return ScalarType::Int32;
        case DT_UINT32:
            return ScalarType::UInt32;
        case DT_FLOAT64:
            return ScalarType::Float64;
        default:
            break;
    }
    io::fail(path, "unsupported NIfTI datatype " + datatypeName(dt) +
                       " (expected DT_UINT8, DT_INT8, DT_UINT16, DT_INT16, DT_UINT32, DT_INT32, "
                       "DT_FLOAT32 or DT_FLOAT64)");
}

void checkHeaderBytes(const std::string& path, const std::vector<uint8_t>& b, std::size_t need,
                      const char* what) {
    if (b.size() >= need) return;
    std::ostringstream s;
    s << "truncated " << what << " header: " << b.size() << " bytes (expected " << need << ")";
    io::fail(path, s.str());
}

// The single-file magic "n+1" / "n+2" (version '1' or '2'); "ni1" / "ni2" mark a .hdr/.img
// pair.
void checkMagic(const std::string& path, const uint8_t* at, char version) {
    const char single[4] = {'n', '+', version, '\0'}, pair[4] = {'n', 'i', version, '\0'};
    const std::string v = version == '1' ? "NIfTI" : "NIfTI-2";
    const std::string expected = std::string("'n+") + version + "'";
    if (std::memcmp(at, single, 4) == 0) return;
    if (std::memcmp(at, pair, 4) == 0)
        io::fail(path, std::string("magic 'ni") + version + "' marks a two-file (.hdr/.img) " + v +
                           " pair (expected " + expected + " for a single .nii file)");
    std::string got(reinterpret_cast<const char*>(at), 3);
    for (char& c : got)
        if (!std::isprint(static_cast<unsigned char>(c))) c = '?';
    io::fail(path, "bad NIfTI-" + std::string(1, version) + " magic '" + got + "' (expected " +
                       expected + ")");
}

// The 540-byte NIfTI-2 header (field offsets of nifti2.h).
RawHeader checkHeader2(const std::string& path, const std::vector<uint8_t>& b, bool swap) {
    checkHeaderBytes(path, b, 540, "NIfTI-2");
    checkMagic(path, b.data() + 4, '2');
    RawHeader h;
    h.version = 2;
    h.swap = swap;
    h.datatype = get<int16_t>(b, 12, swap);
    for (int i = 0; i < 8; ++i) h.dim[i] = get<int64_t>(b, 16 + 8 * std::size_t(i), swap);
    for (int i = 1; i <= 3; ++i) h.pixdim[i] = get<double>(b, 104 + 8 * std::size_t(i), swap);
    h.voxOffset = double(get<int64_t>(b, 168, swap));
    h.slope = get<double>(b, 176, swap);
    h.inter = get<double>(b, 184, swap);
    h.bytes.assign(b.begin(), b.begin() + 540);
    return h;
}

RawHeader checkHeader(const std::string& path) {
    const std::vector<uint8_t> b = io::readMaybeGzipPrefix(path, 540);
    if (b.size() < 4) io::fail(path, "truncated NIfTI header: the file is empty or unreadable");
    int32_t sizeofHdr;
    std::memcpy(&sizeofHdr, b.data(), 4);
    int32_t swapped = sizeofHdr;
    io::swapBytes(&swapped, 1, 4);
    RawHeader h;
    if (sizeofHdr == 540 || swapped == 540) return checkHeader2(path, b, sizeofHdr != 540);
    if (sizeofHdr == 348) {
        h.swap = false;
    } else if (swapped == 348) {
        h.swap = true;
    } else {
        std::ostringstream s;
        s << "not a NIfTI file: sizeof_hdr is " << sizeofHdr
          << " (expected 348 for NIfTI-1 or 540 for NIfTI-2)";
        io::fail(path, s.str());
    }
    checkHeaderBytes(path, b, 348, "NIfTI");
    checkMagic(path, b.data() + 344, '1');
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

// What the header says of the samples (checked, InputError naming the field): their dims,
// type, scaling and the byte of the frame and component read.
struct NiftiLayout {
    Dims dims{};
    ScalarType stored = ScalarType::UInt8, scaledType = ScalarType::Float32;
    Vec3d spacing{1, 1, 1};
    double slope = 0, inter = 0;
    bool scale = false, gz = false, swap = false, last = true;
    std::size_t n = 0;
    uint64_t offset = 0, at = 0, block = 0, volumeBytes = 0, dataBytes = 0;
    std::string layout;
};

NiftiLayout analyse(const std::string& path, const ReadOptions& options, ReadInfo* info) {
    const uint64_t fsize = io::fileSize(path);
    const bool gz = io::hasSuffix(path, ".gz");
    const RawHeader h = checkHeader(path);

    // Dims: x, y, z, then frames (dim[4]) and components (dim[5]); dim[6] and dim[7] are 1.
    const int64_t ndim = h.dim[0];
    if (ndim < 3 || ndim > 7) {
        std::ostringstream s;
        s << "dim[0] is " << ndim
          << " (expected 3 for a volume, 4 for a time series, 5 with components; up to 7)";
        io::fail(path, s.str());
    }
    for (int i = 4; i <= ndim; ++i) {
        if (h.dim[i] < 1 || (i >= 6 && h.dim[i] != 1)) {
            std::ostringstream s;
            s << "dim[" << i << "] is " << h.dim[i]
              << (i >= 6 ? " (expected 1: dims 6 and 7 are not supported)"
                         : " (expected a positive size)");
            io::fail(path, s.str());
        }
    }
    const Dims dims{h.dim[1], h.dim[2], h.dim[3]};
    const ScalarType stored = supportedType(path, h.datatype);
    checkVolumeSize(dims, scalarSize(stored), path);
    const int64_t frames = ndim >= 4 ? h.dim[4] : 1;
    const int64_t components = ndim >= 5 ? h.dim[5] : 1;
    const uint64_t volumeBytes =
        uint64_t(dims[0]) * uint64_t(dims[1]) * uint64_t(dims[2]) * scalarSize(stored);
    // All frames and components: at most 2^48 bytes (so that offsets cannot overflow).
    constexpr double kMaxBytes = 281474976710656.0;  // 2^48
    if (double(volumeBytes) * double(frames) * double(components) > kMaxBytes) {
        std::ostringstream s;
        s << "dims " << io::dimsString(dims) << " x " << frames << " frames x " << components
          << " components of " << scalarName(stored)
          << " exceed 2^48 bytes (expected a file that can exist)";
        io::fail(path, s.str());
    }
    io::checkFrame(path, options, frames, components, info);
    const uint64_t dataBytes = volumeBytes * uint64_t(frames) * uint64_t(components);
    const std::string layout =
        io::dimsString(dims) +
        (frames * components > 1 ? " x " + std::to_string(frames * components) + " volumes of"
                                 : std::string()) +
        " " + scalarName(stored);
    // The samples start after the header and its 4-byte extension flag (352 for NIfTI-1, 544
    // for NIfTI-2) and no later than 2^48 bytes into the data, so that offset + size cannot
    // overflow.
    const double minOffset = h.version == 2 ? 544 : 352;
    constexpr double kMaxVoxOffset = 281474976710656.0;  // 2^48
    if (!(h.voxOffset >= minOffset) || !(h.voxOffset <= kMaxVoxOffset) ||
        h.voxOffset != std::floor(h.voxOffset)) {
        std::ostringstream s;
        s << "vox_offset is " << h.voxOffset << " (expected a whole number in [" << minOffset
          << ", 2^48])";
        io::fail(path, s.str());
    }
    const uint64_t offset = uint64_t(h.voxOffset);
    if (!gz && fsize < offset + dataBytes) {
        std::ostringstream s;
        s << "truncated data: expected " << offset + dataBytes << " bytes (vox_offset " << offset
          << " + " << layout << " samples), actual file size " << fsize << " bytes";
        io::fail(path, s.str());
    }
    if (!gz && fsize > offset + dataBytes) {
        std::ostringstream s;
        s << "data longer than the header says: expected " << offset + dataBytes
          << " bytes (vox_offset " << offset << " + " << layout << " samples), actual file size "
          << fsize << " bytes";
        io::fail(path, s.str());
    }

    // Before the volume is allocated: a tiny gzip file cannot declare a huge volume.
    if (gz) io::checkInflatable(path, fsize, offset + dataBytes, "gzip data");

    Vec3d spacing;
    double slope = 0, inter = 0;
    if (h.version == 1) {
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
                               io::dimsString(dims) + ", datatype " + datatypeName(h.datatype) +
                               ")");
        spacing = io::sanitizeSpacing(
            {double(nim.p->pixdim[1]), double(nim.p->pixdim[2]), double(nim.p->pixdim[3])});
        slope = nim.p->scl_slope;
        inter = nim.p->scl_inter;
    } else {
        spacing = io::sanitizeSpacing({h.pixdim[1], h.pixdim[2], h.pixdim[3]});
        slope = h.slope;
        inter = h.inter;
    }
    if (!std::isfinite(inter)) inter = 0.0;
    const bool scale = std::isfinite(slope) && slope != 0 && !(slope == 1 && inter == 0);
    const std::size_t n = std::size_t(dims[0] * dims[1] * dims[2]);
    const ScalarType scaledType =
        stored == ScalarType::Int32 || stored == ScalarType::UInt32 || stored == ScalarType::Float64
            ? ScalarType::Float64
            : ScalarType::Float32;
    if (scale)  // the stored samples plus the scaled volume
        checkVolumeSize(dims, scalarSize(stored) + scalarSize(scaledType), path);

    NiftiLayout L;
    L.dims = dims;
    L.stored = stored;
    L.scaledType = scaledType;
    L.spacing = spacing;
    L.slope = slope;
    L.inter = inter;
    L.scale = scale;
    L.gz = gz;
    L.swap = h.swap;
    L.n = n;
    L.offset = offset;
    L.volumeBytes = volumeBytes;
    L.dataBytes = dataBytes;
    L.layout = layout;
    L.block = uint64_t(options.component * frames + options.frame);
    L.at = offset + L.block * volumeBytes;
    L.last = L.block + 1 == uint64_t(frames * components);
    return L;
}

}  // namespace

Volume readNifti(const std::string& path) {
    return readNifti(path, ReadOptions{});
}

Volume readNifti(const std::string& path, const ReadOptions& options, ReadInfo* info) {
    const NiftiLayout L = analyse(path, options, info);
    const Dims& dims = L.dims;
    const ScalarType stored = L.stored, scaledType = L.scaledType;
    const Vec3d spacing = L.spacing;
    const double slope = L.slope, inter = L.inter;
    const bool scale = L.scale, gz = L.gz;
    const std::size_t n = L.n;
    const uint64_t offset = L.offset, volumeBytes = L.volumeBytes, dataBytes = L.dataBytes;
    const std::string& layout = L.layout;
    // The samples are read here rather than by nifti_image_load(): nifticlib zero-fills a
    // short read (with only a warning on stderr) and silently replaces NaN/Inf floats by 0,
    // which would hide truncated files and bypass the NaN policy. One frame of one component
    // is read at its own offset.
    const uint64_t block = L.block, at = L.at;
    const bool last = L.last;
    auto readSamples = [&](uint8_t* dst) {
        bool more = false;
        const std::size_t got = io::readMaybeGzip(path, at, dst, std::size_t(volumeBytes),
                                                  gz && last ? &more : nullptr);
        if (got != std::size_t(volumeBytes)) {
            std::ostringstream s;
            s << "truncated data: expected " << volumeBytes << " bytes of " << io::dimsString(dims)
              << " " << scalarName(stored) << " samples at byte " << at << " (vox_offset " << offset
              << (block > 0 ? ", volume " + std::to_string(block) : std::string()) << "), got "
              << got << (gz ? " (gzip stream ended early)" : "");
            io::fail(path, s.str());
        }
        if (gz && !last) {  // the stream must hold every volume the header declares
            uint8_t end = 0;
            if (io::readMaybeGzip(path, offset + dataBytes - 1, &end, 1, &more) != 1) {
                std::ostringstream s;
                s << "truncated data: expected " << dataBytes << " bytes of " << layout
                  << " samples at vox_offset " << offset << ", the gzip stream ends early";
                io::fail(path, s.str());
            }
        }
        if (more) {  // data past what the header says: the dims are wrong
            std::ostringstream s;
            s << "data longer than the header says: expected " << dataBytes << " bytes of "
              << layout << " samples at vox_offset " << offset
              << ", the gzip stream holds more (dims disagree with the data size)";
            io::fail(path, s.str());
        }
        if (L.swap) io::swapBytes(dst, n, scalarSize(stored));
    };

    if (!scale) {
        Volume v(dims, stored, spacing);
        readSamples(v.bytes());
        io::finishVolume(v, path, options, info);
        return v;
    }
    Volume samples(dims, stored, spacing);
    readSamples(samples.bytes());
    // Scaled: slope * stored + inter.
    Volume v(dims, scaledType, spacing);
    for (std::size_t i = 0; i < n; ++i)
        v.setValueAt(int64_t(i), slope * samples.valueAt(int64_t(i)) + inter);
    samples = Volume();
    io::finishVolume(v, path, options, info);
    return v;
}

}  // namespace fsw

namespace fsw::io {

std::optional<InPlaceLayout> niftiInPlace(const std::string& path, const ReadOptions& options) {
    InPlaceLayout out;
    const NiftiLayout L = analyse(path, options, &out.info);
    if (L.gz || L.scale) return std::nullopt;
    out.dataPath = path;
    out.offset = L.at;
    out.type = L.stored;
    const bool fileBig = nativeIsLittleEndian() == L.swap;
    out.endian = fileBig ? Endian::Big : Endian::Little;
    out.dims = L.dims;
    out.spacing = L.spacing;
    out.strides = {1, L.dims[0], L.dims[0] * L.dims[1]};
    return out;
}

}  // namespace fsw::io
