// Reading a VolumeView's samples: typed rows through the strides, and the normalized floats
// and 8-bit codes the renderers keep as their own representation.
#pragma once
#include <cstdint>
#include <cstring>
#include <vector>

#include "fsw/volume_view.hpp"

namespace fsw {

// Calls fn(T()) with T the C++ type of `type` (uint8_t, uint16_t, int16_t, float, int8_t,
// int32_t, uint32_t, double) and returns its result.
template <typename Fn>
decltype(auto) withScalarType(ScalarType type, Fn&& fn) {
    switch (type) {
        case ScalarType::UInt8:
            return fn(uint8_t());
        case ScalarType::UInt16:
            return fn(uint16_t());
        case ScalarType::Int16:
            return fn(int16_t());
        case ScalarType::Float32:
            return fn(float());
        case ScalarType::Int8:
            return fn(int8_t());
        case ScalarType::Int32:
            return fn(int32_t());
        case ScalarType::UInt32:
            return fn(uint32_t());
        case ScalarType::Float64:
            return fn(double());
    }
    return fn(uint8_t());
}

// One sample of `type` at element offset `i` from `data`.
inline double sampleAt(ScalarType type, const void* data, int64_t i) {
    return withScalarType(type, [&](auto tag) {
        using T = decltype(tag);
        T v;
        std::memcpy(&v, static_cast<const uint8_t*>(data) + std::size_t(i) * sizeof(T), sizeof(T));
        return double(v);
    });
}

// Calls fn(y, z, row) for every row of the view, z slowest, where row(x) returns the sample
// (x, y, z) in its own type; x is strided by strides()[0].
template <typename Fn>
void forEachRowOf(const VolumeView& v, int64_t z0, int64_t z1, Fn&& fn) {
    const Dims& d = v.dims();
    const Strides& s = v.strides();
    auto walk = [&](auto tag) {
        using T = decltype(tag);
        const T* base = static_cast<const T*>(v.data());
        for (int64_t z = z0; z < z1; ++z)
            for (int64_t y = 0; y < d[1]; ++y) {
                const T* r = base + y * s[1] + z * s[2];
                const int64_t sx = s[0];
                fn(y, z, [r, sx](int64_t x) {
                    T t;
                    std::memcpy(&t, r + x * sx, sizeof(T));  // caller memory may be unaligned
                    return t;
                });
            }
    };
    withScalarType(v.type(), walk);
}
template <typename Fn>
void forEachRow(const VolumeView& v, Fn&& fn) {
    forEachRowOf(v, 0, v.dims()[2], fn);
}

// Throws InputError: float data holding NaN or Inf at voxel (x, y, z).
[[noreturn]] void throwNonFinite(double value, int64_t x, int64_t y, int64_t z);

// The view normalized by its range to [0, 1] floats, x fastest and dense:
// (v - lo) / (hi - lo), all 0 when hi == lo. Refuses NaN or Inf (throwNonFinite) whether
// the range was given or computed, except NaN under NanPolicy::Transparent, which becomes 0
// (the range's low end). Parallel over z on `threads` (0 = all cores).
std::vector<float> normalizedSamples(const VolumeView& v, int threads = 0);

// An 8-bit view's codes, dense and x fastest (empty for other types).
std::vector<uint8_t> denseCodes(const VolumeView& v, int threads = 0);

}  // namespace fsw
