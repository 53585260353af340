// Private helpers of the volume readers and writers (host/io): file names and sizes,
// byte swapping, zlib, error messages that start with the file path.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <vector>

#include "fsw/volume.hpp"
#include "fsw/volume_io.hpp"

namespace fsw::io {

// Throws InputError("<path>: <message>").
[[noreturn]] void fail(const std::string& path, const std::string& message);

// The file name part of `path`, lowercased (for extension matching).
std::string lowerFileName(const std::string& path);
// Header text helpers: white space trimmed from both ends; ASCII lower case.
std::string trim(const std::string& s);
std::string lower(std::string s);
// True if `path` ends with `suffix` (ASCII case-insensitive; suffix given lowercase).
bool hasSuffix(const std::string& path, const std::string& suffix);
// Folder part of `path` ("" for a bare name); `name` resolved relative to it unless absolute.
std::string resolveRelative(const std::string& headerPath, const std::string& name);

// True for a DICOM file: "DICM" at byte 128 (the Part 10 preamble) or the extension .dcm.
bool isDicomFile(const std::string& path);
// True for a TIFF file by extension (.tif, .tiff).
bool isTiffFile(const std::string& path);

// Size of a regular file; throws InputError naming the path when it is missing, not a
// regular file, or unreadable. `what` prefixes the message (defaults to the path itself).
uint64_t fileSize(const std::string& path);
uint64_t fileSize(const std::string& path, const std::string& what);

// The reason part of an InputError thrown by fail(path, reason) ("file not found").
std::string reasonOf(const std::exception& e, const std::string& path);

// Reads exactly n bytes at `offset` into dst; throws InputError "truncated" on a short read.
void readExact(const std::string& path, uint64_t offset, void* dst, std::size_t n);
// Reads up to maxBytes from `offset` (fewer at the end of the file).
std::vector<uint8_t> readUpTo(const std::string& path, uint64_t offset, std::size_t maxBytes);

bool nativeIsLittleEndian();
// Reverses the bytes of `count` elements of `elemSize` bytes each (2, 4 or 8).
void swapBytes(void* data, std::size_t count, std::size_t elemSize);
// Converts samples stored with `fileEndian` byte order to native order in place.
void toNative(void* data, std::size_t count, std::size_t elemSize, Endian fileEndian);

// "256x256x128".
std::string dimsString(const Dims& d);
// Spacing read from a file: absolute value; 0, NaN or Inf become 1.
Vec3d sanitizeSpacing(const Vec3d& s);

// Volume::updateRange(), with the file path prefixed to any InputError (NaN/Inf data).
void finishVolume(Volume& v, const std::string& path);
// The same under a reader's options: NanPolicy::Transparent fills NaN (Volume::fillNan) and
// records the count in info->nanVoxels (when info is given); Refuse is updateRange().
void finishVolume(Volume& v, const std::string& path, const ReadOptions& options,
                  ReadInfo* info);

// Checks options.frame and options.component against a file's frame and component counts
// (InputError "<path>: frame 7 is out of range: the file has 3 frames (expected 0..2)") and
// records the counts in info (when given).
void checkFrame(const std::string& path, const ReadOptions& options, int64_t frames,
                int64_t components, ReadInfo* info);

// Copies one 3D volume of `elemSize`-byte samples out of a bigger array: voxel (x, y, z) is
// element base + x * strides[0] + y * strides[1] + z * strides[2] of src; dst is dense, x
// fastest.
void gatherVolume(const uint8_t* src, std::size_t elemSize, const Dims& dims,
                  const std::array<int64_t, 3>& strides, int64_t base, uint8_t* dst);

// zlib inflate of a zlib- or gzip-wrapped stream into dst; the result must be exactly
// `expected` bytes, else InputError "<path>: ..." (truncated / corrupt / too much data);
// `what` names the stream in the message ("compressed data").
void inflateExact(const uint8_t* src, std::size_t n, uint8_t* dst, std::size_t expected,
                  const std::string& path, const std::string& what);
// Refuses, before anything is allocated, compressed data of `compressedBytes` that cannot
// inflate to `expected` bytes: deflate expands at most 1032:1, so a tiny file declaring a
// huge volume is refused at once (InputError "<path>: <what>: ...").
void checkInflatable(const std::string& path, uint64_t compressedBytes, uint64_t expected,
                     const std::string& what);
// zlib-wrapped (deflate with zlib header) and gzip-wrapped compression (writers, tests).
std::vector<uint8_t> zlibCompress(const void* src, std::size_t n);
std::vector<uint8_t> gzipCompress(const void* src, std::size_t n);

// Reads up to maxBytes from the start of a file that may be gzip-compressed (zlib's
// gzread reads plain files transparently). Used to pre-parse .nii.gz headers.
std::vector<uint8_t> readMaybeGzipPrefix(const std::string& path, std::size_t maxBytes);
// Reads up to n bytes at uncompressed `offset` of a file that may be gzip-compressed;
// returns the count read (short at the end of the data). Throws InputError when the
// stream is corrupt. With `more`, it is set to whether data follows the n bytes read.
std::size_t readMaybeGzip(const std::string& path, uint64_t offset, void* dst, std::size_t n,
                          bool* more = nullptr);

// Writes bytes to a file (truncating it); throws InputError naming the path on failure.
void writeFileBytes(const std::string& path, const void* data, std::size_t n);
void writeFileBytes(const std::string& path, const std::string& prefix, const void* data,
                    std::size_t n);

}  // namespace fsw::io
