// Volume file I/O: reader dispatch by extension, the raw reader, the NRRD and raw writers.
#include "fsw/volume_io.hpp"

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <sstream>

#include "fsw/error.hpp"
#include "io/in_place.hpp"
#include "io/io_util.hpp"

namespace fsw {

namespace {

namespace fs = std::filesystem;

const char* kKnownExtensions =
    ".raw, .nrrd, .nhdr, .nii, .nii.gz, .mhd, .mha, .den, .dcm, .tif or .tiff";

std::string extensionForMessage(const std::string& path) {
    const std::string name = io::lowerFileName(path);
    const auto dot = name.rfind('.');
    return dot == std::string::npos ? std::string("(none)") : "'" + name.substr(dot) + "'";
}

// A folder: a DICOM series or a TIFF stack, by the files it holds.
Volume readFolder(const std::string& path, const ReadOptions& options, ReadInfo* info) {
    std::size_t dicom = 0, tiff = 0, other = 0;
    std::string firstDicom, firstTiff, firstOther;
    std::error_code ec;
    for (fs::directory_iterator it(path, ec), end; !ec && it != end; it.increment(ec)) {
        std::error_code e2;
        if (!it->is_regular_file(e2)) continue;
        const std::string p = it->path().string();
        const std::string name = it->path().filename().string();
        if (io::isTiffFile(p)) {
            if (tiff++ == 0) firstTiff = name;
        } else if (io::isDicomFile(p)) {
            if (dicom++ == 0) firstDicom = name;
        } else if (other++ == 0) {
            firstOther = name;
        }
    }
    if (ec) io::fail(path, "cannot list the folder (" + ec.message() + ")");
    if (dicom && !tiff) return readDicom(path, options, info);
    if (tiff && !dicom) return readTiffStack(path, options, info);
    std::ostringstream s;
    if (dicom)
        s << "a directory holding both DICOM files (" << dicom << ", e.g. " << firstDicom
          << ") and TIFF files (" << tiff << ", e.g. " << firstTiff
          << "); expected one kind: a DICOM series or a TIFF stack";
    else
        s << "a directory holding no DICOM (.dcm or the DICM magic) or TIFF (.tif, .tiff) files ("
          << other << " other file" << (other == 1 ? "" : "s")
          << (other ? ", e.g. " + firstOther : std::string()) << "; expected a DICOM series "
          << "or a TIFF stack)";
    io::fail(path, s.str());
}

}  // namespace

Volume readVolume(const std::string& path, const RawLayout* raw) {
    return readVolume(path, raw, ReadOptions{});
}

Volume readVolume(const std::string& path, const RawLayout* raw, const ReadOptions& options,
                  ReadInfo* info) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) return readFolder(path, options, info);
    io::fileSize(path);  // "file not found" before anything else
    if (io::hasSuffix(path, ".nrrd") || io::hasSuffix(path, ".nhdr"))
        return readNrrd(path, options, info);
    if (io::hasSuffix(path, ".nii") || io::hasSuffix(path, ".nii.gz"))
        return readNifti(path, options, info);
    if (io::hasSuffix(path, ".mhd") || io::hasSuffix(path, ".mha"))
        return readMetaImage(path, options, info);
    if (io::hasSuffix(path, ".den")) return readDen(path, options, info);
    if (io::isTiffFile(path)) return readTiffStack(path, options, info);
    if (io::hasSuffix(path, ".raw")) {
        if (!raw)
            io::fail(path,
                     "a .raw file has no header: its layout must be given (RawLayout: dims and "
                     "type, optionally endian, header bytes and spacing)");
        return readRaw(path, *raw, options, info);
    }
    // Any other extension is read as raw when a layout is given, else as DICOM when it has
    // the DICM magic (or .dcm).
    if (raw) return readRaw(path, *raw, options, info);
    if (io::isDicomFile(path)) return readDicom(path, options, info);
    io::fail(path, "unknown extension " + extensionForMessage(path) + " (expected " +
                       kKnownExtensions + "; give a RawLayout (dims and type) to read it as raw)");
}

Volume readRaw(const std::string& path, const RawLayout& layout) {
    return readRaw(path, layout, ReadOptions{});
}

namespace io {

InPlaceLayout rawInPlace(const std::string& path, const RawLayout& layout,
                         const ReadOptions& options) {
    const uint64_t size = io::fileSize(path);
    InPlaceLayout L;
    io::checkFrame(path, options, 1, 1, &L.info);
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
    L.dataPath = path;
    L.offset = layout.headerBytes;
    L.type = layout.type;
    L.endian = layout.endian;
    L.dims = layout.dims;
    L.spacing = layout.spacing;
    L.strides = {1, layout.dims[0], layout.dims[0] * layout.dims[1]};
    return L;
}

}  // namespace io

Volume readRaw(const std::string& path, const RawLayout& layout, const ReadOptions& options,
               ReadInfo* info) {
    const io::InPlaceLayout L = io::rawInPlace(path, layout, options);
    if (info) {
        info->frames = L.info.frames;
        info->components = L.info.components;
    }
    Volume v(layout.dims, layout.type, layout.spacing);
    io::readExact(path, layout.headerBytes, v.bytes(), v.byteSize());
    io::toNative(v.bytes(), std::size_t(v.voxelCount()), scalarSize(layout.type), layout.endian);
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
