// Reading volumes from files: raw, NRRD (.nrrd/.nhdr), NIfTI-1 (.nii/.nii.gz),
// MetaImage (.mhd/.mha), VolPack (.den). The reader is chosen by extension and the
// content is checked (magic, header fields, data size).
#pragma once
#include <string>

#include "fsw/export.hpp"
#include "fsw/volume.hpp"

namespace fsw {

enum class Endian { Little, Big };

// Layout of a headerless raw file; required for .raw (or any file read as raw).
struct FSW_API RawLayout {
    Dims dims{0, 0, 0};
    ScalarType type = ScalarType::UInt8;
    Endian endian = Endian::Little;
    Vec3d spacing{1, 1, 1};
    uint64_t headerBytes = 0;  // bytes to skip before the samples
};

// How float data with NaN or Inf is treated: refused (default) with an InputError naming
// the file and the first bad voxel.
// Reads a volume; `raw` is used for .raw files (and required for them). Throws InputError
// naming the file and the problem: unknown extension, missing file, truncated data,
// header dims that disagree with the data size, sizes that overflow or exceed memory,
// unsupported types or encodings, a missing detached data file, NaN/Inf in float data.
FSW_API Volume readVolume(const std::string& path, const RawLayout* raw = nullptr);

// Individual readers (readVolume dispatches to these).
FSW_API Volume readRaw(const std::string& path, const RawLayout& layout);
FSW_API Volume readNrrd(const std::string& path);
FSW_API Volume readNifti(const std::string& path);
FSW_API Volume readMetaImage(const std::string& path);
FSW_API Volume readDen(const std::string& path);

// Writers used by tests and tools (NRRD attached raw encoding; raw samples).
FSW_API void writeNrrd(const std::string& path, const Volume& v);
FSW_API void writeRaw(const std::string& path, const Volume& v);

}  // namespace fsw
