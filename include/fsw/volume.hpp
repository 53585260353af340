// Volume: a 3D grid of scalars (x fastest in memory) with physical spacing.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <string>
#include <utility>
#include <vector>

#include "fsw/export.hpp"

namespace fsw {

// The sample types a volume holds, each carried natively (no conversion on reading): the
// renderers normalize every type by the volume's value range to the same floats.
// Int8, Int32, UInt32 and Float64 were added after 1.0 (appended: the values of the first
// four are unchanged).
enum class ScalarType { UInt8, UInt16, Int16, Float32, Int8, Int32, UInt32, Float64 };

// Bytes per sample of a scalar type.
FSW_API std::size_t scalarSize(ScalarType t);
// "uint8", "uint16", "int16", "float32", "int8", "int32", "uint32", "float64".
FSW_API const char* scalarName(ScalarType t);
// True for Float32 and Float64 (the types that can hold NaN and Inf).
FSW_API bool isFloatType(ScalarType t);
// Parses the names above plus common aliases (case-insensitive): uchar, unsigned char,
// uint8_t, u8; ushort, u16; short, i16; float, f32; char, signed char, schar, int8_t, i8;
// int, i32, int32_t; uint, unsigned int, u32, uint32_t; double, f64. Throws InputError
// naming `what` when unknown.
FSW_API ScalarType parseScalarType(const std::string& name, const std::string& what = "type");

// How float samples that are NaN are taken ("no data", as resampling tools write outside
// the field of view). Inf is always refused.
//  - Refuse: an InputError naming the first NaN voxel (x, y, z).
//  - Transparent: NaN voxels are left out of the value range and take the range's low end
//    (normalized value 0) wherever the renderers read the volume: they render as a voxel
//    of the minimum does, which is empty wherever the transfer function's opacity at 0 is 0
//    (every preset's is). See VolumeView and ReadOptions::nan.
enum class NanPolicy { Refuse, Transparent };

using Dims = std::array<int64_t, 3>;
using Vec3d = std::array<double, 3>;

// Largest volume fsw accepts, in voxels (refused before allocating).
constexpr int64_t kMaxVoxels = int64_t(1) << 32;

// Checks dims are positive and their product (times bytesPerVoxel) neither overflows nor
// exceeds kMaxVoxels or the machine's available memory. `what` names the source (file) in
// the error message. Throws InputError.
FSW_API void checkVolumeSize(const Dims& dims, std::size_t bytesPerVoxel, const std::string& what);

namespace detail {

// The storage of a volume's samples: calloc'ed zeros, so the pages of a large volume take no
// memory until they are written (a reader whose stream ends early has touched only what it
// decoded; a 1 GiB volume declared by a 1 MB file costs 1 MB).
template <typename T>
struct ZeroPageAllocator {
    using value_type = T;
    ZeroPageAllocator() = default;
    template <typename U>
    ZeroPageAllocator(const ZeroPageAllocator<U>&) noexcept {}
    T* allocate(std::size_t n) {
        void* p = std::calloc(n, sizeof(T));
        if (!p) throw std::bad_alloc();
        return static_cast<T*>(p);
    }
    void deallocate(T* p, std::size_t) noexcept { std::free(p); }
    // Value-initialization is the calloc's zero: nothing written.
    template <typename U>
    void construct(U*) noexcept {}
    template <typename U, typename... Args>
    void construct(U* p, Args&&... args) {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
    template <typename U>
    bool operator==(const ZeroPageAllocator<U>&) const noexcept { return true; }
    template <typename U>
    bool operator!=(const ZeroPageAllocator<U>&) const noexcept { return false; }
};

}  // namespace detail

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
    // Float volumes: replaces every NaN sample by the minimum of the finite samples (0 when
    // there are none) and recomputes the range (updateRange); returns the count replaced.
    // Throws InputError for Inf. Other types: updateRange() and 0. The readers call it under
    // NanPolicy::Transparent.
    int64_t fillNan();

    // (v - lo) / (hi - lo) for one voxel; 0 when hi == lo.
    float normalized(int64_t x, int64_t y, int64_t z) const;
    // The whole volume normalized to [0, 1] floats, x fastest.
    std::vector<float> normalizedFloats() const;
    // Counts of the normalized values in `bins` equal bins over [0, 1] (bin b holds
    // [b / bins, (b + 1) / bins), the last one also 1; all in bin 0 when the range is one
    // value), of every voxel, or of every k-th one so that at most `maxSamples` are read
    // (0: all). Throws InputError for bins < 1 or maxSamples < 0.
    std::vector<uint64_t> histogram(int bins, int64_t maxSamples = 0) const;

  private:
    Dims dims_{0, 0, 0};
    Vec3d spacing_{1, 1, 1};
    ScalarType type_ = ScalarType::UInt8;
    std::vector<uint8_t, detail::ZeroPageAllocator<uint8_t>> data_;  // never shrunk and regrown
    double rangeMin_ = 0, rangeMax_ = 0;
    enum class RangeState { None, Given, Computed };
    RangeState rangeState_ = RangeState::None;
};

}  // namespace fsw
