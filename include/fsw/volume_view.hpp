// VolumeView: a non-owning view of a volume in the caller's memory (a numpy array, a
// simulation's buffer, a mapped file): pointer, dims, strides, scalar type, spacing and value
// range. Renderers and render() take a view; a Volume is one way to own the memory behind one
// (it converts to a view implicitly).
#pragma once
#include <array>
#include <cstdint>
#include <optional>

#include "fsw/export.hpp"
#include "fsw/volume.hpp"

namespace fsw {

// Distance in elements (not bytes) between neighbouring voxels along x, y and z. Any order and
// any positive spacing work: C order of an array a[z][y][x] is {1, nx, nx ny}, Fortran order of
// a(x, y, z) is the same, and a[x][y][z] in C order is {ny nz, nz, 1}.
using Strides = std::array<int64_t, 3>;

// Scalar values that map to 0 and 1 of the transfer function's normalized axis.
struct ValueRange {
    double lo = 0, hi = 0;
};

// The strides of a dense volume with x fastest: {1, nx, nx ny}.
FSW_API Strides denseStrides(const Dims& dims);

// Ownership: the view never owns or copies the voxels; the memory must stay valid and
// unchanged while a call that takes the view runs (a renderer's constructor, invalidate(),
// render()). Renderers read the view once and keep their own preprocessed representation, so
// the memory may change or go away afterwards; after a change, Renderer::invalidate() reads it
// again. Threads: a view is a value; reading it from several threads at once is safe.
class FSW_API VolumeView {
  public:
    VolumeView() = default;
    // `data` points at voxel (0, 0, 0). Throws InputError for a null pointer, dims that are not
    // positive or overflow (kMaxVoxels), strides that are not positive or reach past 2^62
    // bytes, a spacing that is not positive and finite, or a given range that is not finite
    // with lo <= hi. When `range` is not given it is computed from the data (min, max), and
    // float data holding NaN or Inf is refused naming the first bad voxel (x, y, z); so is a
    // span hi - lo that overflows a double (float64 data near +-1.8e308). The fourth
    // argument is always the strides: a dense view with a spacing or range passes
    // denseStrides(dims).
    VolumeView(const void* data, ScalarType type, const Dims& dims, const Strides& strides,
               const Vec3d& spacing = {1, 1, 1}, std::optional<ValueRange> range = std::nullopt);
    // The same with a NaN policy for float data (NanPolicy, fsw/volume.hpp). Under
    // NanPolicy::Transparent NaN samples are counted (nanCount()) and left out of the computed
    // range, and the renderers take them as the range's low end (normalized 0): a NaN voxel
    // renders as a voxel of value range().lo does, empty where the transfer function's opacity
    // at 0 is 0. Inf is refused as above. NanPolicy::Refuse is the constructor above.
    VolumeView(const void* data, ScalarType type, const Dims& dims, const Strides& strides,
               const Vec3d& spacing, std::optional<ValueRange> range, NanPolicy nan);
    // Dense, x fastest (denseStrides), unit spacing, the range computed.
    VolumeView(const void* data, ScalarType type, const Dims& dims);
    // A view of a Volume's memory with its spacing and its range when one was set (by
    // setRange(), updateRange(), a reader or a generator) and not made stale by writing to its
    // samples since; otherwise the range is computed from the data.
    VolumeView(const Volume& volume);  // NOLINT: implicit by design

    const void* data() const { return data_; }
    ScalarType type() const { return type_; }
    const Dims& dims() const { return dims_; }
    const Strides& strides() const { return strides_; }
    const Vec3d& spacing() const { return spacing_; }
    const ValueRange& range() const { return range_; }
    NanPolicy nanPolicy() const { return nan_; }
    // NaN samples in the view, counted at construction under NanPolicy::Transparent (0 under
    // Refuse, where there are none).
    int64_t nanCount() const { return nanCount_; }
    int64_t voxelCount() const { return dims_[0] * dims_[1] * dims_[2]; }
    bool empty() const { return data_ == nullptr; }
    // x fastest with no gaps (denseStrides).
    bool dense() const;

    // Element offset of voxel (x, y, z) from data().
    int64_t offset(int64_t x, int64_t y, int64_t z) const {
        return x * strides_[0] + y * strides_[1] + z * strides_[2];
    }
    // Sample value in its own units.
    double value(int64_t x, int64_t y, int64_t z) const;

  private:
    const void* data_ = nullptr;
    ScalarType type_ = ScalarType::UInt8;
    Dims dims_{0, 0, 0};
    Strides strides_{0, 0, 0};
    Vec3d spacing_{1, 1, 1};
    ValueRange range_;
    NanPolicy nan_ = NanPolicy::Refuse;
    int64_t nanCount_ = 0;
};

// The data's (min, max) over the view; throws InputError naming the first NaN or Inf voxel of
// float data (NaN is skipped under NanPolicy::Transparent; all NaN gives {0, 0}).
FSW_API ValueRange computeRange(const VolumeView& view);

}  // namespace fsw
