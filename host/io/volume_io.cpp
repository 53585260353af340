// Volume file I/O: reader dispatch by extension, the raw reader, the NRRD and raw writers.
#include "fsw/volume_io.hpp"

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "fsw/error.hpp"
#include "io/io_util.hpp"

namespace fsw {

namespace {

const char* kKnownExtensions = ".raw, .nrrd, .nhdr, .nii, .nii.gz, .mhd, .mha or .den";

std::string extensionForMessage(const std::string& path) {
    const std::string name = io::lowerFileName(path);
    const auto dot = name.rfind('.');
    return dot == std::string::npos ? std::string("(none)") : "'" + name.substr(dot) + "'";
}

}  // namespace

Volume readVolume(const std::string& path, const RawLayout* raw) {
    return readVolume(path, raw, ReadOptions{});
}

Volume readVolume(const std::string& path, const RawLayout* raw, const ReadOptions& options,
                  ReadInfo* info) {
    io::fileSize(path);  // "file not found" before anything else
    if (io::hasSuffix(path, ".nrrd") || io::hasSuffix(path, ".nhdr"))
        return readNrrd(path, options, info);
    if (io::hasSuffix(path, ".nii") || io::hasSuffix(path, ".nii.gz"))
        return readNifti(path, options, info);
    if (io::hasSuffix(path, ".mhd") || io::hasSuffix(path, ".mha"))
        return readMetaImage(path, options, info);
    if (io::hasSuffix(path, ".den")) return readDen(path, options, info);
    if (io::hasSuffix(path, ".raw")) {
        if (!raw)
            io::fail(path,
                     "a .raw file has no header: its layout must be given (RawLayout: dims and "
                     "type, optionally endian, header bytes and spacing)");
        return readRaw(path, *raw, options, info);
    }
    // Any other extension is read as raw when a layout is given.
    if (raw) return readRaw(path, *raw, options, info);
    io::fail(path, "unknown extension " + extensionForMessage(path) + " (expected " +
                       kKnownExtensions + "; give a RawLayout (dims and type) to read it as raw)");
}

Volume readRaw(const std::string& path, const RawLayout& layout) {
    return readRaw(path, layout, ReadOptions{});
}

Volume readRaw(const std::string& path, const RawLayout& layout, const ReadOptions& options,
               ReadInfo* info) {
    const uint64_t size = io::fileSize(path);
    io::checkFrame(path, options, 1, 1, info);
    const std::size_t elem = scalarSize(layout.type);
    checkVolumeSize(layout.dims, elem, path);
    for (int a = 0; a < 3; ++a) {
        if (!(layout.spacing[a] > 0) || !std::isfinite(layout.spacing[a])) {
            std::ostringstream s;
            s << "raw layout spacing "
              << "xyz"[a] << " is " << layout.spacing[a] << " (expected a positive finite number)";
            io::fail(path, s.str());
        }
    }
    const uint64_t dataBytes =
        uint64_t(layout.dims[0]) * uint64_t(layout.dims[1]) * uint64_t(layout.dims[2]) * elem;
    const bool sizeOk = layout.headerBytes <= size && size - layout.headerBytes == dataBytes;
    if (!sizeOk) {
        std::ostringstream s;
        s << "file size does not match the raw layout: expected " << layout.headerBytes + dataBytes
          << " bytes (" << layout.headerBytes << " header bytes + " << io::dimsString(layout.dims)
          << " " << scalarName(layout.type) << " samples = " << dataBytes << " bytes), actual "
          << size << " bytes"
          << (size < layout.headerBytes + dataBytes ? " (truncated data or wrong dims/type)"
                                                    : " (wrong dims/type or header bytes)");
        io::fail(path, s.str());
    }
    Volume v(layout.dims, layout.type, layout.spacing);
    io::readExact(path, layout.headerBytes, v.bytes(), v.byteSize());
    io::toNative(v.bytes(), std::size_t(v.voxelCount()), elem, layout.endian);
    io::finishVolume(v, path, options, info);
    return v;
}

static const char* nrrdTypeName(ScalarType t) {
    switch (t) {
        case ScalarType::UInt8:
            return "uchar";
        case ScalarType::UInt16:
            return "ushort";
        case ScalarType::Int16:
            return "short";
        case ScalarType::Float32:
            return "float";
        case ScalarType::Int8:
            return "signed char";
        case ScalarType::Int32:
            return "int";
        case ScalarType::UInt32:
            return "uint";
        case ScalarType::Float64:
            return "double";
    }
    return "uchar";
}

void writeNrrd(const std::string& path, const Volume& v) {
    if (v.empty()) io::fail(path, "cannot write an empty volume");
    std::ostringstream h;
    h << std::setprecision(17);
    h << "NRRD0004\n"
      << "# Complete NRRD file format specification at:\n"
      << "# http://teem.sourceforge.net/nrrd/format.html\n"
      << "type: " << nrrdTypeName(v.type()) << "\n"
      << "dimension: 3\n"
      << "sizes: " << v.dims()[0] << " " << v.dims()[1] << " " << v.dims()[2] << "\n"
      << "spacings: " << v.spacing()[0] << " " << v.spacing()[1] << " " << v.spacing()[2] << "\n";
    if (scalarSize(v.type()) > 1)
        h << "endian: " << (io::nativeIsLittleEndian() ? "little" : "big") << "\n";
    h << "encoding: raw\n\n";
    io::writeFileBytes(path, h.str(), v.bytes(), v.byteSize());
}

void writeRaw(const std::string& path, const Volume& v) {
    io::writeFileBytes(path, v.bytes(), v.byteSize());
}

}  // namespace fsw
