// Volume container: storage, typed access, range and normalization.
#include "fsw/volume.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <type_traits>

#include "fsw/error.hpp"
#include "fsw/volume_view.hpp"
#include "util/memory.hpp"
#include "volume/view_samples.hpp"

namespace fsw {

std::size_t scalarSize(ScalarType t) {
    return withScalarType(t, [](auto tag) { return sizeof(tag); });
}

const char* scalarName(ScalarType t) {
    switch (t) {
        case ScalarType::UInt8:
            return "uint8";
        case ScalarType::UInt16:
            return "uint16";
        case ScalarType::Int16:
            return "int16";
        case ScalarType::Float32:
            return "float32";
        case ScalarType::Int8:
            return "int8";
        case ScalarType::Int32:
            return "int32";
        case ScalarType::UInt32:
            return "uint32";
        case ScalarType::Float64:
            return "float64";
    }
    return "?";
}

bool isFloatType(ScalarType t) {
    return t == ScalarType::Float32 || t == ScalarType::Float64;
}

ScalarType parseScalarType(const std::string& name, const std::string& what) {
    std::string n = name;
    std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return std::tolower(c); });
    if (n == "uint8" || n == "uchar" || n == "unsigned char" || n == "uint8_t" || n == "u8")
        return ScalarType::UInt8;
    if (n == "uint16" || n == "ushort" || n == "unsigned short" || n == "uint16_t" || n == "u16")
        return ScalarType::UInt16;
    if (n == "int16" || n == "short" || n == "signed short" || n == "int16_t" || n == "i16")
        return ScalarType::Int16;
    if (n == "float32" || n == "float" || n == "f32") return ScalarType::Float32;
    if (n == "int8" || n == "char" || n == "signed char" || n == "schar" || n == "int8_t" ||
        n == "i8")
        return ScalarType::Int8;
    if (n == "int32" || n == "int" || n == "signed int" || n == "int32_t" || n == "i32")
        return ScalarType::Int32;
    if (n == "uint32" || n == "uint" || n == "unsigned int" || n == "uint32_t" || n == "u32")
        return ScalarType::UInt32;
    if (n == "float64" || n == "double" || n == "f64") return ScalarType::Float64;
    throw InputError(what + ": unsupported scalar type '" + name +
                     "' (expected uint8, uint16, int16, float32, int8, int32, uint32 or float64)");
}

void checkVolumeSize(const Dims& dims, std::size_t bytesPerVoxel, const std::string& what) {
    for (int a = 0; a < 3; ++a) {
        if (dims[a] <= 0) {
            std::ostringstream s;
            s << what << ": dimension "
              << "xyz"[a] << " is " << dims[a] << " (expected a positive size)";
            throw InputError(s.str());
        }
    }
    // Overflow-safe product.
    uint64_t n = 1;
    for (int a = 0; a < 3; ++a) {
        if (uint64_t(dims[a]) > uint64_t(kMaxVoxels) / n) {
            std::ostringstream s;
            s << what << ": dims " << dims[0] << "x" << dims[1] << "x" << dims[2]
              << " exceed the limit of " << kMaxVoxels << " voxels";
            throw InputError(s.str());
        }
        n *= uint64_t(dims[a]);
    }
    const uint64_t bytes = n * bytesPerVoxel;
    const uint64_t avail = availableMemoryBytes();
    if (bytes > avail) {
        std::ostringstream s;
        s << what << ": dims " << dims[0] << "x" << dims[1] << "x" << dims[2] << " need "
          << bytes / (1024 * 1024) << " MiB but only " << avail / (1024 * 1024)
          << " MiB of memory are available";
        throw InputError(s.str());
    }
}

Volume::Volume(const Dims& dims, ScalarType type, const Vec3d& spacing) : dims_(dims), type_(type) {
    checkVolumeSize(dims, scalarSize(type), "volume");
    setSpacing(spacing);
    data_.resize(std::size_t(voxelCount()) * scalarSize(type));  // zero pages, untouched
}

void Volume::setSpacing(const Vec3d& s) {
    for (int a = 0; a < 3; ++a) {
        if (!(s[a] > 0) || !std::isfinite(s[a])) {
            std::ostringstream m;
            m << "volume spacing "
              << "xyz"[a] << " is " << s[a] << " (expected a positive finite number)";
            throw InputError(m.str());
        }
    }
    spacing_ = s;
}

double Volume::valueAt(int64_t i) const {
    return sampleAt(type_, data_.data(), i);
}

void Volume::setValueAt(int64_t i, double v) {
    uint8_t* p = bytes();
    withScalarType(type_, [&](auto tag) {
        using T = decltype(tag);
        T x;
        if constexpr (std::is_floating_point_v<T>) {
            x = T(v);
        } else {
            // Rounded to the nearest integer and clamped to the type's range (NaN gives 0).
            const double lo = double(std::numeric_limits<T>::lowest());
            const double hi = double(std::numeric_limits<T>::max());
            x = std::isnan(v) ? T(0) : T(std::clamp(std::round(v), lo, hi));
        }
        std::memcpy(p + std::size_t(i) * sizeof(T), &x, sizeof(T));
    });
}

void Volume::setRange(double lo, double hi) {
    if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi) {
        std::ostringstream s;
        s << "volume range [" << lo << ", " << hi << "] (expected finite lo <= hi)";
        throw InputError(s.str());
    }
    rangeMin_ = lo;
    rangeMax_ = hi;
    rangeState_ = RangeState::Given;
}

void Volume::updateRange() {
    // The view's scan (a given range only skips the view's own): NaN/Inf named by voxel.
    ValueRange r;
    if (voxelCount() > 0)
        r = computeRange(VolumeView(data_.data(), type_, dims_, denseStrides(dims_), spacing_,
                                    ValueRange{0, 0}));
    rangeMin_ = r.lo;
    rangeMax_ = r.hi;
    rangeState_ = RangeState::Computed;
}

int64_t Volume::fillNan() {
    if (!isFloatType(type_) || voxelCount() == 0) {
        updateRange();
        return 0;
    }
    const VolumeView view(data_.data(), type_, dims_, denseStrides(dims_), spacing_, std::nullopt,
                          NanPolicy::Transparent);  // range of the finite samples; Inf refused
    const int64_t count = view.nanCount();
    if (count > 0) {
        const double fill = view.range().lo;
        const int64_t n = voxelCount();
        for (int64_t i = 0; i < n; ++i)
            if (std::isnan(valueAt(i))) setValueAt(i, fill);
    }
    updateRange();
    return count;
}

float Volume::normalized(int64_t x, int64_t y, int64_t z) const {
    const double d = rangeMax_ - rangeMin_;
    if (d <= 0) return 0.0f;
    return float((value(x, y, z) - rangeMin_) / d);
}

std::vector<float> Volume::normalizedFloats() const {
    const int64_t n = voxelCount();
    std::vector<float> out(std::size_t(n), 0.0f);
    const double d = rangeMax_ - rangeMin_;
    if (d <= 0) return out;
    const double inv = 1.0 / d;
    for (int64_t i = 0; i < n; ++i) out[std::size_t(i)] = float((valueAt(i) - rangeMin_) * inv);
    return out;
}

std::vector<uint64_t> Volume::histogram(int bins, int64_t maxSamples) const {
    if (bins < 1 || maxSamples < 0)
        throw InputError("Volume::histogram: " + std::to_string(bins) + " bins, " +
                         std::to_string(maxSamples) +
                         " samples (expected bins >= 1 and samples >= 0, 0 = all)");
    std::vector<uint64_t> counts(std::size_t(bins), 0);
    const int64_t n = voxelCount();
    const int64_t stride = maxSamples > 0 ? std::max<int64_t>(1, (n + maxSamples - 1) / maxSamples) : 1;
    const double span = rangeMax_ - rangeMin_;
    for (int64_t i = 0; i < n; i += stride) {
        const double t = span > 0 ? (valueAt(i) - rangeMin_) / span : 0.0;
        counts[std::size_t(std::clamp(int(t * bins), 0, bins - 1))]++;
    }
    return counts;
}

}  // namespace fsw
