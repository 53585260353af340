// Where a volume file's samples lie, for readers of boxes of it (fsw::VolumeFile): files whose
// samples are stored uncompressed in one data file can be read a box at a time.
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "fsw/volume.hpp"
#include "fsw/volume_io.hpp"

namespace fsw::io {

struct InPlaceLayout {
    std::string dataPath;  // the file that holds the samples
    uint64_t offset = 0;   // byte of the file's first sample
    ScalarType type = ScalarType::UInt8;
    Endian endian = Endian::Little;
    Dims dims{0, 0, 0};
    Vec3d spacing{1, 1, 1};
    // Element offset of voxel (x, y, z) of the frame and component read: base + x strides[0] +
    // y strides[1] + z strides[2], counted from `offset`.
    std::array<int64_t, 3> strides{1, 1, 1};
    int64_t base = 0;
    ReadInfo info;  // frames and components
};

// The layout of an NRRD file read in place: raw encoding, one data file, no line skip and a
// byte skip of 0 or more; nullopt for any other encoding or layout (read it whole). The header
// is checked as readNrrd checks it (InputError), the data file's size against the samples.
std::optional<InPlaceLayout> nrrdInPlace(const std::string& path, const ReadOptions& options);
// NIfTI-1 and -2 files uncompressed (.nii) without scaling (scl_slope 0 or 1 with no
// intercept); nullopt for .nii.gz or scaled data.
std::optional<InPlaceLayout> niftiInPlace(const std::string& path, const ReadOptions& options);
// MetaImage files whose data is not compressed (LOCAL or one data file); nullopt otherwise.
std::optional<InPlaceLayout> metaImageInPlace(const std::string& path, const ReadOptions& options);
// The layout of a raw file, checked as readRaw checks it (size, spacing, frame 0).
InPlaceLayout rawInPlace(const std::string& path, const RawLayout& layout,
                         const ReadOptions& options);

}  // namespace fsw::io
