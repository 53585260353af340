// Benchmark datasets shared by fsw-bench subcommands: locating ../shared/data files and
// box-filtered downsamples of a volume.
#pragma once
#include <algorithm>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "fsw/volume.hpp"

namespace fsw::bench {

inline const char* const kBrainsmall = "/usr/share/doc/libvolpack1-dev/examples/brainsmall.den";

// ../shared/data/<name> from the repository root (the working directory), else from the
// executable's directory (build/fsw-bench -> ../../shared/data), else under `dataDir`.
// Empty when none exists.
inline std::string findShared(const std::string& name, const std::string& dataDir) {
    namespace fs = std::filesystem;
    std::vector<fs::path> candidates;
    if (!dataDir.empty()) candidates.push_back(fs::path(dataDir) / name);
    candidates.push_back(fs::path("../shared/data") / name);
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        candidates.push_back(exe.parent_path().parent_path().parent_path() / "shared/data" / name);
        candidates.push_back(exe.parent_path().parent_path() / "shared/data" / name);
    }
    for (const fs::path& p : candidates)
        if (fs::exists(p, ec)) return p.string();
    return {};
}

// Box-filter downsample to `to` voxels per axis (each output voxel averages the input voxels
// whose index falls in its share of the axis); the physical extent and the value range are
// kept, so the same normalized TF applies.
inline Volume downsample(const Volume& v, const Dims& to) {
    const Dims& n = v.dims();
    Vec3d sp = v.spacing();
    for (int a = 0; a < 3; ++a) sp[a] *= double(n[a]) / double(to[a]);
    Volume out(to, ScalarType::Float32, sp);
    auto span = [&](int a, int64_t t, int64_t& lo, int64_t& hi) {
        lo = t * n[a] / to[a];
        hi = std::max(lo + 1, (t + 1) * n[a] / to[a]);
    };
    for (int64_t z = 0; z < to[2]; ++z) {
        int64_t z0, z1;
        span(2, z, z0, z1);
        for (int64_t y = 0; y < to[1]; ++y) {
            int64_t y0, y1;
            span(1, y, y0, y1);
            for (int64_t x = 0; x < to[0]; ++x) {
                int64_t x0, x1;
                span(0, x, x0, x1);
                double s = 0;
                for (int64_t k = z0; k < z1; ++k)
                    for (int64_t j = y0; j < y1; ++j)
                        for (int64_t i = x0; i < x1; ++i) s += v.value(i, j, k);
                out.setValueAt(out.index(x, y, z), s / double((z1 - z0) * (y1 - y0) * (x1 - x0)));
            }
        }
    }
    out.setRange(v.rangeMin(), v.rangeMax());
    return out;
}

inline std::string dimsText(const Dims& d) {
    return std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]);
}

}  // namespace fsw::bench
