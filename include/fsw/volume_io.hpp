// Reading volumes from files: raw, NRRD (.nrrd/.nhdr), NIfTI-1 (.nii/.nii.gz),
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

// How float data with NaN or Inf is treated: refused (default) with an InputError naming
// the file and the first bad voxel.
// Reads a volume; `raw` is used for .raw files (and required for them). Throws InputError
// naming the file and the problem: unknown extension, missing file, truncated data,
// header dims that disagree with the data size, sizes that overflow or exceed memory,
// unsupported types or encodings, a missing detached data file, NaN/Inf in float data.
// A folder is read as a DICOM series when it holds DICOM files (.dcm or the DICM magic), as
// a TIFF stack when it holds .tif/.tiff files; holding both or neither is an InputError
// naming what it found.
FSW_API Volume readVolume(const std::string& path, const RawLayout* raw = nullptr);

// Individual readers (readVolume dispatches to these).
FSW_API Volume readRaw(const std::string& path, const RawLayout& layout);
FSW_API Volume readNrrd(const std::string& path);
FSW_API Volume readNifti(const std::string& path);
FSW_API Volume readMetaImage(const std::string& path);
FSW_API Volume readDen(const std::string& path);
// A DICOM series (GDCM): `path` is its folder, or one file of it (then the files of its
// folder with the same SeriesInstanceUID). Slices (a multi-frame file's frames included) are
// sorted along the slice normal (ImageOrientationPatient) by ImagePositionPatient; spacing
// from PixelSpacing and the positions; RescaleSlope/Intercept applied (float32 when not 1/0,
// else uint8, uint16 or int16 as stored). InputError naming the files for mixed sizes or
// pixel formats, missing or duplicated positions, uneven spacing (relative 1e-3), colour or
// unsupported bit depths, several series in a folder, pixel data GDCM cannot decode.
FSW_API Volume readDicom(const std::string& path);
// A TIFF stack (OpenImageIO): a multi-page TIFF (a slice per page) or a folder of
// single-page TIFFs (a slice per file, natural name order: slice2 before slice10). One
// channel of uint8, uint16, int16 or float32; spacing 1 1 1. InputError naming the page or
// file for multichannel pages, other types, pages of different sizes or types.
FSW_API Volume readTiffStack(const std::string& path);

// Writers used by tests and tools (NRRD attached raw encoding; raw samples).
FSW_API void writeNrrd(const std::string& path, const Volume& v);
FSW_API void writeRaw(const std::string& path, const Volume& v);

}  // namespace fsw
