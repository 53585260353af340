// Reading volumes from files: raw, NRRD (.nrrd/.nhdr), NIfTI-1 and -2 (.nii/.nii.gz),
// MetaImage (.mhd/.mha), VolPack (.den), DICOM series and TIFF stacks (a file or a folder).
// The reader is chosen by extension (DICOM also by its magic; a folder by the files it
// holds) and the content is checked (magic, header fields, data size).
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

// What to read from a file that holds more than one 3D scalar volume, and how NaN is taken.
struct FSW_API ReadOptions {
    // The frame of a 4D file (time series): NRRD with a fourth (time or unlabelled) axis,
    // NIfTI dim[4] (dim[0] >= 4), MetaImage NDims = 4 (the slowest axis). 0 is the first; out of
    // range (frame >= the file's frame count, or < 0) is an InputError naming the file, the
    // frame count and the index. Files of one frame take only 0.
    int64_t frame = 0;
    // The component of a vector (multi-channel) volume: NRRD's axis of a range kind (vector,
    // list, point, covariant-vector, normal, RGB-color, 3-vector, ...), NIfTI dim[5]
    // (dim[0] = 5), MetaImage ElementNumberOfChannels > 1. Out of range: an InputError as for
    // the frame.
    int64_t component = 0;
    // Float samples that are NaN: Transparent (the default) replaces each by the minimum of the
    // finite samples (Volume::fillNan) and reports the count in ReadInfo::nanVoxels; Refuse
    // throws an InputError naming the file and the first NaN voxel. Inf is always refused.
    NanPolicy nan = NanPolicy::Transparent;
};

// What a reader found beyond the volume it returns (the library prints nothing: a caller such
// as the CLI tells the user).
struct FSW_API ReadInfo {
    int64_t frames = 1;      // frames in the file (the volume is ReadOptions::frame of them)
    int64_t components = 1;  // components per voxel (the volume is ReadOptions::component)
    int64_t nanVoxels = 0;   // NaN samples replaced by the minimum (NanPolicy::Transparent)
};

// Reads a volume; `raw` is used for .raw files (and required for them). Throws InputError
// naming the file and the problem: unknown extension, missing file, truncated data,
// header dims that disagree with the data size, sizes that overflow or exceed memory,
// unsupported types or encodings, a missing detached data file, Inf in float data (and NaN
// under NanPolicy::Refuse), a frame or component out of range. The forms without options
// read with ReadOptions{} (frame 0, component 0, NaN transparent).
// A folder is read as a DICOM series when it holds DICOM files (.dcm or the DICM magic), as
// a TIFF stack when it holds .tif/.tiff files; holding both or neither is an InputError
// naming what it found.
FSW_API Volume readVolume(const std::string& path, const RawLayout* raw = nullptr);
FSW_API Volume readVolume(const std::string& path, const RawLayout* raw,
                          const ReadOptions& options, ReadInfo* info = nullptr);

// Individual readers (readVolume dispatches to these). Types: raw any ScalarType; NRRD uchar,
// signed char, ushort, short, uint, int, float, double; NIfTI-1 and NIfTI-2 DT_UINT8, DT_INT8,
// DT_UINT16, DT_INT16, DT_UINT32, DT_INT32, DT_FLOAT32, DT_FLOAT64; MetaImage MET_UCHAR,
// MET_CHAR, MET_USHORT, MET_SHORT, MET_UINT, MET_INT, MET_FLOAT, MET_DOUBLE; .den uint8.
// Each is read as the ScalarType of its own size and sign.
FSW_API Volume readRaw(const std::string& path, const RawLayout& layout);
FSW_API Volume readNrrd(const std::string& path);
FSW_API Volume readNifti(const std::string& path);
FSW_API Volume readMetaImage(const std::string& path);
FSW_API Volume readDen(const std::string& path);
FSW_API Volume readRaw(const std::string& path, const RawLayout& layout,
                       const ReadOptions& options, ReadInfo* info = nullptr);
FSW_API Volume readNrrd(const std::string& path, const ReadOptions& options,
                        ReadInfo* info = nullptr);
FSW_API Volume readNifti(const std::string& path, const ReadOptions& options,
                         ReadInfo* info = nullptr);
FSW_API Volume readMetaImage(const std::string& path, const ReadOptions& options,
                             ReadInfo* info = nullptr);
FSW_API Volume readDen(const std::string& path, const ReadOptions& options,
                       ReadInfo* info = nullptr);
// A DICOM series (GDCM): `path` is its folder, or one file of it (then the files of its
// folder with the same SeriesInstanceUID). Slices (a multi-frame file's frames included) are
// sorted along the slice normal (ImageOrientationPatient) by ImagePositionPatient; spacing
// from PixelSpacing and the positions; RescaleSlope/Intercept applied (float32 when not 1/0,
// else uint8, uint16 or int16 as stored). InputError naming the files for mixed sizes or
// pixel formats, missing or duplicated positions, uneven spacing (relative 1e-3), colour or
// unsupported bit depths, several series in a folder, pixel data GDCM cannot decode, a
// malformed element structure (checked before GDCM parses the file).
FSW_API Volume readDicom(const std::string& path);
// (DICOM series and TIFF stacks have one frame and one component: other indices are refused.)
FSW_API Volume readDicom(const std::string& path, const ReadOptions& options,
                         ReadInfo* info = nullptr);
// A TIFF stack (OpenImageIO): a multi-page TIFF (a slice per page) or a folder of
// single-page TIFFs (a slice per file, natural name order: slice2 before slice10). One
// channel of uint8, uint16, int16 or float32; spacing 1 1 1. InputError naming the page or
// file for multichannel pages, other types, pages of different sizes or types, files without
// a TIFF header (OpenImageIO's TIFF reader only: a .tif holding a PNG is refused).
FSW_API Volume readTiffStack(const std::string& path);
FSW_API Volume readTiffStack(const std::string& path, const ReadOptions& options,
                             ReadInfo* info = nullptr);

// Writers used by tests and tools (NRRD attached raw encoding; raw samples).
FSW_API void writeNrrd(const std::string& path, const Volume& v);
FSW_API void writeRaw(const std::string& path, const Volume& v);

}  // namespace fsw
