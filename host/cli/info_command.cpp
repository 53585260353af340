// fsw info: dims, type, spacing, value range and a short histogram of a volume.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "volume_options.hpp"

namespace fsw::cli {

std::function<int()> addInfoCommand(CLI::App& app) {
    auto opts = std::make_shared<VolumeOptions>();
    CLI::App* sub =
        app.add_subcommand("info", "Print a volume's dims, type, spacing, range and histogram");
    opts->add(*sub, true);
    return [opts]() {
        const Volume v = opts->load();
        const auto& d = v.dims();
        const auto& s = v.spacing();
        std::printf("volume:  %s\n", opts->describe().c_str());
        std::printf("dims:    %lld x %lld x %lld (%lld voxels, %.1f MiB)\n", (long long)d[0],
                    (long long)d[1], (long long)d[2], (long long)v.voxelCount(),
                    double(v.byteSize()) / (1024.0 * 1024.0));
        std::printf("type:    %s\n", scalarName(v.type()));
        std::printf("spacing: %g x %g x %g\n", s[0], s[1], s[2]);
        std::printf("range:   [%g, %g]\n", v.rangeMin(), v.rangeMax());
        constexpr int kBins = 16;
        const std::vector<uint64_t> hist = v.histogram(kBins);
        const double lo = v.rangeMin(), span = v.rangeMax() - v.rangeMin();
        uint64_t peak = 1;
        for (auto h : hist) peak = std::max(peak, h);
        std::printf("histogram (%d bins over the range, log scale bars):\n", kBins);
        for (int b = 0; b < kBins; ++b) {
            const double from = lo + span * b / kBins;
            const int bar = hist[std::size_t(b)] == 0
                                ? 0
                                : 1 + int(39.0 * std::log1p(double(hist[std::size_t(b)])) /
                                          std::log1p(double(peak)));
            std::printf("  %12.4g %6.2f%% %s\n", from,
                        100.0 * hist[std::size_t(b)] / v.voxelCount(),
                        std::string(std::size_t(bar), '#').c_str());
        }
        return 0;
    };
}

}  // namespace fsw::cli
