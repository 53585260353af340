// Reading volumes from files: raw, NRRD (.nrrd/.nhdr), NIfTI-1 (.nii/.nii.gz),
// MetaImage (.mhd/.mha), VolPack (.den). The reader is chosen by extension and the
// content is checked (magic, header fields, data size).
#pragma once
#include <string>

#include "fsw/volume.hpp"

namespace fsw {

enum class Endian { Little, Big };

// Layout of a headerless raw file; required for .raw (or any file read as raw).
struct RawLayout {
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
Volume readVolume(const std::string& path, const RawLayout* raw = nullptr);

// Individual readers (readVolume dispatches to these).
Volume readRaw(const std::string& path, const RawLayout& layout);
Volume readNrrd(const std::string& path);
Volume readNifti(const std::string& path);
Volume readMetaImage(const std::string& path);
Volume readDen(const std::string& path);

// Writers used by tests and tools (NRRD attached raw encoding; raw samples).
void writeNrrd(const std::string& path, const Volume& v);
void writeRaw(const std::string& path, const Volume& v);

}  // namespace fsw
