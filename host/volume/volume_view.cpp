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

void checkStrides(const Strides& s) {
    for (int a = 0; a < 3; ++a)
        if (s[a] <= 0) {
            std::ostringstream m;
            m << "volume view: stride "
              << "xyz"[a] << " is " << s[a] << " (expected a positive number of elements)";
            throw InputError(m.str());
        }
}

void checkRange(const ValueRange& r) {
    if (!std::isfinite(r.lo) || !std::isfinite(r.hi) || r.lo > r.hi) {
        std::ostringstream m;
        m << "volume view: value range [" << r.lo << ", " << r.hi << "] (expected finite lo <= hi)";
        throw InputError(m.str());
    }
}

}  // namespace

Strides denseStrides(const Dims& d) {
    return {1, d[0], d[0] * d[1]};
}

VolumeView::VolumeView(const void* data, ScalarType type, const Dims& dims, const Strides& strides,
                       const Vec3d& spacing, std::optional<ValueRange> range)
    : data_(data), type_(type), dims_(dims), strides_(strides) {
    if (!data) throw InputError("volume view: the data pointer is null");
    // Sizes only: the memory is the caller's, nothing is allocated for it.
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
    checkStrides(strides);
    for (int a = 0; a < 3; ++a)
        if (!(spacing[a] > 0) || !std::isfinite(spacing[a])) {
            std::ostringstream m;
            m << "volume view: spacing "
              << "xyz"[a] << " is " << spacing[a] << " (expected a positive finite number)";
            throw InputError(m.str());
        }
    spacing_ = spacing;
    if (range) {
        checkRange(*range);
        range_ = *range;
    } else {
        range_ = computeRange(*this);
    }
}

VolumeView::VolumeView(const void* data, ScalarType type, const Dims& dims, const Vec3d& spacing,
                       std::optional<ValueRange> range)
    : VolumeView(data, type, dims, denseStrides(dims), spacing, range) {}

VolumeView::VolumeView(const Volume& v)
    : VolumeView(
          v.bytes(), v.type(), v.dims(), denseStrides(v.dims()), v.spacing(),
          v.hasRange() ? std::optional<ValueRange>({v.rangeMin(), v.rangeMax()}) : std::nullopt) {}

bool VolumeView::dense() const {
    return strides_ == denseStrides(dims_);
}

double VolumeView::value(int64_t x, int64_t y, int64_t z) const {
    return sampleAt(type_, data_, offset(x, y, z));
}

ValueRange computeRange(const VolumeView& v) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    forEachRow(v, [&](int64_t y, int64_t z, auto row) {
        for (int64_t x = 0; x < v.dims()[0]; ++x) {
            const double s = double(row(x));
            if (!std::isfinite(s)) throwNonFinite(s, x, y, z);
            lo = std::min(lo, s);
            hi = std::max(hi, s);
        }
    });
    if (v.voxelCount() == 0) return {0, 0};
    return {lo, hi};
}

}  // namespace fsw
