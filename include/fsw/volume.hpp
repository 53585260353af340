// Volume: a 3D grid of scalars (x fastest in memory) with physical spacing.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fsw/export.hpp"

namespace fsw {

enum class ScalarType { UInt8, UInt16, Int16, Float32 };

// Bytes per sample of a scalar type.
FSW_API std::size_t scalarSize(ScalarType t);
// "uint8", "uint16", "int16", "float32".
FSW_API const char* scalarName(ScalarType t);
// Parses the names above (plus common aliases: uchar, ushort, short, float, ...);
// throws InputError naming `what` when unknown.
FSW_API ScalarType parseScalarType(const std::string& name, const std::string& what = "type");

using Dims = std::array<int64_t, 3>;
using Vec3d = std::array<double, 3>;

// Largest volume fsw accepts, in voxels (refused before allocating).
constexpr int64_t kMaxVoxels = int64_t(1) << 32;

// Checks dims are positive and their product (times bytesPerVoxel) neither overflows nor
// exceeds kMaxVoxels or the machine's available memory. `what` names the source (file) in
// the error message. Throws InputError.
FSW_API void checkVolumeSize(const Dims& dims, std::size_t bytesPerVoxel, const std::string& what);

class FSW_API Volume {
  public:
    Volume() = default;
    // Allocates a zeroed volume. Throws InputError for absurd sizes.
    Volume(const Dims& dims, ScalarType type, const Vec3d& spacing = {1, 1, 1});

    const Dims& dims() const { return dims_; }
    const Vec3d& spacing() const { return spacing_; }
    void setSpacing(const Vec3d& s);
    ScalarType type() const { return type_; }
    int64_t voxelCount() const { return dims_[0] * dims_[1] * dims_[2]; }
    bool empty() const { return voxelCount() == 0; }

    // Raw sample storage, native endianness, x fastest. Writing through the mutable form
    // makes a range computed by updateRange() stale (hasRange() false) until it runs again; a
    // range given by setRange() stays.
    uint8_t* bytes() {
        if (rangeState_ == RangeState::Computed) rangeState_ = RangeState::None;
        return data_.data();
    }
    const uint8_t* bytes() const { return data_.data(); }
    std::size_t byteSize() const { return data_.size(); }

    int64_t index(int64_t x, int64_t y, int64_t z) const {
        return x + dims_[0] * (y + dims_[1] * z);
    }
    // Sample value in its own units (no normalization).
    double value(int64_t x, int64_t y, int64_t z) const { return valueAt(index(x, y, z)); }
    double valueAt(int64_t linearIndex) const;
    void setValueAt(int64_t linearIndex, double v);

    // Value range [lo, hi] used for normalization: given by setRange() or computed from the
    // data (min, max) by updateRange(). Readers and generators set it. A view of the volume
    // (VolumeView) takes it while hasRange(), else computes its own from the data, so a
    // forgotten updateRange() never renders a blank image.
    double rangeMin() const { return rangeMin_; }
    double rangeMax() const { return rangeMax_; }
    bool hasRange() const { return rangeState_ != RangeState::None; }
    // Throws InputError unless lo and hi are finite and lo <= hi.
    void setRange(double lo, double hi);
    // Recomputes the range from the data (min, max). Throws InputError if float data holds
    // NaN or Inf.
    void updateRange();

    // (v - lo) / (hi - lo) for one voxel; 0 when hi == lo.
    float normalized(int64_t x, int64_t y, int64_t z) const;
    // The whole volume normalized to [0, 1] floats, x fastest.
    std::vector<float> normalizedFloats() const;

  private:
    Dims dims_{0, 0, 0};
    Vec3d spacing_{1, 1, 1};
    ScalarType type_ = ScalarType::UInt8;
    std::vector<uint8_t> data_;
    double rangeMin_ = 0, rangeMax_ = 0;
    enum class RangeState { None, Given, Computed };
    RangeState rangeState_ = RangeState::None;
};

}  // namespace fsw
