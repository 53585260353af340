// The renderers' own copies of a view: normalized floats and 8-bit codes, dense.
#include "volume/view_samples.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "fsw/error.hpp"
#include "util/parallel.hpp"

namespace fsw {

void throwNonFinite(double value, int64_t x, int64_t y, int64_t z) {
    std::ostringstream s;
    s << "float data holds " << (std::isnan(value) ? "NaN" : "Inf") << " at voxel (" << x << ", "
      << y << ", " << z << ") (expected finite values)";
    throw InputError(s.str());
}

std::vector<float> normalizedSamples(const VolumeView& v, int threads) {
    const Dims& d = v.dims();
    std::vector<float> out(std::size_t(v.voxelCount()), 0.0f);
    const double lo = v.range().lo, span = v.range().hi - v.range().lo;
    const double inv = span > 0 ? 1.0 / span : 0.0;
    const bool checkFinite = isFloatType(v.type());
    const bool nanIsEmpty = v.nanPolicy() == NanPolicy::Transparent;
    // Per slice, the row-major index of its first bad voxel (each slice has one writer); the
    // first bad slice names the voxel, whichever thread saw it.
    std::vector<int64_t> firstBad(std::size_t(d[2]), -1);
    parallelFor(d[2], threads, 1, [&](int64_t z0, int64_t z1) {
        forEachRowOf(v, z0, z1, [&](int64_t y, int64_t z, auto row) {
            float* o = out.data() + std::size_t((z * d[1] + y) * d[0]);
            for (int64_t x = 0; x < d[0]; ++x) {
                const double s = double(row(x));
                if (checkFinite && !std::isfinite(s)) {
                    o[x] = 0;  // NaN under Transparent: the range's low end
                    if (nanIsEmpty && std::isnan(s)) continue;
                    if (firstBad[std::size_t(z)] < 0) firstBad[std::size_t(z)] = y * d[0] + x;
                    continue;
                }
                // Clamped far outside [0, 1] only, where a float cannot hold it (a tiny span).
                o[x] = span > 0 ? float(std::clamp((s - lo) * inv, -1e30, 1e30)) : 0.0f;
            }
        });
    });
    for (int64_t z = 0; z < d[2]; ++z)
        if (const int64_t i = firstBad[std::size_t(z)]; i >= 0)
            throwNonFinite(v.value(i % d[0], i / d[0], z), i % d[0], i / d[0], z);
    return out;
}

std::vector<uint8_t> denseCodes(const VolumeView& v, int threads) {
    if (v.type() != ScalarType::UInt8) return {};
    const Dims& d = v.dims();
    std::vector<uint8_t> out(std::size_t(v.voxelCount()));
    parallelFor(d[2], threads, 1, [&](int64_t z0, int64_t z1) {
        forEachRowOf(v, z0, z1, [&](int64_t y, int64_t z, auto row) {
            uint8_t* o = out.data() + std::size_t((z * d[1] + y) * d[0]);
            for (int64_t x = 0; x < d[0]; ++x) o[x] = uint8_t(row(x));
        });
    });
    return out;
}

}  // namespace fsw
