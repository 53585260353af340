// VolumeView: checks at construction, typed access through strides, the range.
#include "fsw/volume_view.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "fsw/error.hpp"
#include "volume/view_samples.hpp"

namespace fsw {

namespace {

void checkDims(const Dims& dims) {
    for (int a = 0; a < 3; ++a)
        if (dims[a] <= 0) {
            std::ostringstream m;
            m << "volume view: dimension "
              << "xyz"[a] << " is " << dims[a] << " (expected a positive size)";
            throw InputError(m.str());
        }
    if (double(dims[0]) * double(dims[1]) * double(dims[2]) > double(kMaxVoxels)) {
        std::ostringstream m;
        m << "volume view: dims " << dims[0] << "x" << dims[1] << "x" << dims[2]
          << " exceed the limit of " << kMaxVoxels << " voxels";
        throw InputError(m.str());
    }
}

// Positive, and the last voxel's byte offset, sum of (dims - 1) strides times the sample
// size, below 2^62: no offset arithmetic can overflow.
void checkStrides(const Strides& s, const Dims& dims, ScalarType type) {
    double reach = 0;
    for (int a = 0; a < 3; ++a) {
        if (s[a] <= 0) {
            std::ostringstream m;
            m << "volume view: stride "
              << "xyz"[a] << " is " << s[a] << " (expected a positive number of elements)";
            throw InputError(m.str());
        }
        reach += double(dims[a] - 1) * double(s[a]);
    }
    if (reach * double(scalarSize(type)) >= 4.6e18) {
        std::ostringstream m;
        m << "volume view: strides " << s[0] << ", " << s[1] << ", " << s[2]
          << " reach past 2^62 bytes (expected the strides of an array in memory)";
        throw InputError(m.str());
    }
}

// denseStrides once the dims are checked (their products cannot overflow then).
Strides checkedDenseStrides(const Dims& dims) {
    checkDims(dims);
    return denseStrides(dims);
}

void checkRange(const ValueRange& r) {
    if (!std::isfinite(r.lo) || !std::isfinite(r.hi) || r.lo > r.hi ||
        !std::isfinite(r.hi - r.lo)) {
        std::ostringstream m;
        m << "volume view: value range [" << r.lo << ", " << r.hi
          << "] (expected finite lo <= hi with a finite span)";
        throw InputError(m.str());
    }
}

}  // namespace

Strides denseStrides(const Dims& d) {
    return {1, d[0], d[0] * d[1]};
}

VolumeView::VolumeView(const void* data, ScalarType type, const Dims& dims, const Strides& strides,
                       const Vec3d& spacing, std::optional<ValueRange> range)
    : VolumeView(data, type, dims, strides, spacing, range, NanPolicy::Refuse) {}

VolumeView::VolumeView(const void* data, ScalarType type, const Dims& dims, const Strides& strides,
                       const Vec3d& spacing, std::optional<ValueRange> range, NanPolicy nan)
    : data_(data), type_(type), dims_(dims), strides_(strides), nan_(nan) {
    if (!data) throw InputError("volume view: the data pointer is null");
    // Sizes only: the memory is the caller's, nothing is allocated for it.
    checkDims(dims);
    checkStrides(strides, dims, type);
    for (int a = 0; a < 3; ++a)
        if (!(spacing[a] > 0) || !std::isfinite(spacing[a])) {
            std::ostringstream m;
            m << "volume view: spacing "
              << "xyz"[a] << " is " << spacing[a] << " (expected a positive finite number)";
            throw InputError(m.str());
        }
    spacing_ = spacing;
    if (nan_ == NanPolicy::Transparent && isFloatType(type_)) {
        forEachRow(*this, [&](int64_t, int64_t, auto row) {
            for (int64_t x = 0; x < dims_[0]; ++x)
                if (std::isnan(double(row(x)))) ++nanCount_;
        });
    }
    if (range) {
        checkRange(*range);
        range_ = *range;
    } else {
        range_ = computeRange(*this);
        checkRange(range_);  // float64 data spanning more than a double holds
    }
}

VolumeView::VolumeView(const void* data, ScalarType type, const Dims& dims)
    : VolumeView(data, type, dims, checkedDenseStrides(dims)) {}

VolumeView::VolumeView(const Volume& v)
    : VolumeView(
          v.bytes(), v.type(), v.dims(), checkedDenseStrides(v.dims()), v.spacing(),
          v.hasRange() ? std::optional<ValueRange>({v.rangeMin(), v.rangeMax()}) : std::nullopt) {}

bool VolumeView::dense() const {
    return strides_ == denseStrides(dims_);
}

double VolumeView::value(int64_t x, int64_t y, int64_t z) const {
    return sampleAt(type_, data_, offset(x, y, z));
}

ValueRange computeRange(const VolumeView& v) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    const bool skipNan = v.nanPolicy() == NanPolicy::Transparent;
    forEachRow(v, [&](int64_t y, int64_t z, auto row) {
        for (int64_t x = 0; x < v.dims()[0]; ++x) {
            const double s = double(row(x));
            if (!std::isfinite(s)) {
                if (skipNan && std::isnan(s)) continue;
                throwNonFinite(s, x, y, z);
            }
            lo = std::min(lo, s);
            hi = std::max(hi, s);
        }
    });
    if (v.voxelCount() == 0 || lo > hi) return {0, 0};  // empty, or every sample NaN
    return {lo, hi};
}

}  // namespace fsw
