// fsw-bench classic: 90 frames rotating 180 degrees about the vertical axis in 2-degree
// steps at 512x512 (first frame excluded from the statistics), mean and median ms/frame.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "bench_common.hpp"
#include "commands.hpp"
#include "render/classic/classic_renderer.hpp"
#include "fsw/generators.hpp"
#include "fsw/volume_io.hpp"
#include "util/parallel.hpp"
#include "util/timer.hpp"

namespace fsw::bench {

namespace {
const char* kBrainsmall = "/usr/share/doc/libvolpack1-dev/examples/brainsmall.den";
}

BenchAction addClassicBench(CLI::App& app) {
    struct Args {
        std::string volume, json, tf = "linear-ramp";
        int frames = 90, size = 512, threads = 0;
        bool shading = false;
    };
    auto a = std::make_shared<Args>();
    CLI::App* sub =
        app.add_subcommand("classic", "Classic shear-warp: ms/frame over a 180-degree turn");
    sub->add_option(
        "volume", a->volume,
        "Volume file (default: brainsmall.den from libvolpack1-dev, else Marschner-Lobb)");
    sub->add_option("--json", a->json, "Write the figures as JSON");
    sub->add_option("--frames", a->frames, "Frames (2-degree steps)")->capture_default_str();
    sub->add_option("--size", a->size, "Output width and height")->capture_default_str();
    sub->add_option("--threads", a->threads, "Threads (0 = all)")->capture_default_str();
    sub->add_option("--tf", a->tf, "linear-ramp (opacity = normalized value) or a preset/file")
        ->capture_default_str();
    sub->add_flag("--shading", a->shading, "Enable shading");
    return [a]() {
        std::string path = a->volume;
        if (path.empty() && std::filesystem::exists(kBrainsmall)) path = kBrainsmall;
        const Volume vol =
            path.empty() ? MarschnerLobbField::standard(41).sample() : readVolume(path);
        const TransferFunction tf =
            a->tf == "linear-ramp"
                ? TransferFunction({{0.0, 1, 1, 1, 0.0}, {1.0, 1, 1, 1, 1.0}})
                : TransferFunction::fromSpec(a->tf, vol.rangeMin(), vol.rangeMax());
        Timer setup;
        ClassicRenderer r(vol);
        const double setupMs = setup.ms();
        RenderOptions o;
        o.threads = a->threads;
        o.shading.enabled = a->shading;
        std::vector<double> ms, compMs, warpMs;
        RenderStats st;
        Image image;  // kept between frames, as an animation loop would
        for (int f = 0; f < a->frames; ++f) {
            View view;
            view.azimuth = 2.0 * f;
            view.width = view.height = a->size;
            Timer t;
            r.render(tf, view, o, image, &st);
            if (f > 0) {
                ms.push_back(t.ms());
                compMs.push_back(st.compositeMs);
                warpMs.push_back(st.warpMs);
            }
        }
        const auto& d = vol.dims();
        const std::string name =
            path.empty() ? "marschner-lobb-41" : std::filesystem::path(path).filename().string();
        std::printf(
            "bench,volume,dims,frames,threads,mean_ms,median_ms,composite_ms,warp_ms,setup_ms\n");
        std::printf("classic,%s,%lldx%lldx%lld,%zu,%d,%.3f,%.3f,%.3f,%.3f,%.1f\n", name.c_str(),
                    (long long)d[0], (long long)d[1], (long long)d[2], ms.size(),
                    resolveThreads(a->threads), mean(ms), median(ms), median(compMs),
                    median(warpMs), setupMs);
        nlohmann::json j = {{"bench", "classic"},
                            {"volume", name},
                            {"dims", {d[0], d[1], d[2]}},
                            {"frames", ms.size()},
                            {"mean_ms", mean(ms)},
                            {"median_ms", median(ms)},
                            {"threads", resolveThreads(a->threads)},
                            {"size", a->size},
                            {"shading", a->shading},
                            {"setup_ms", setupMs},
                            {"composite_median_ms", median(compMs)},
                            {"warp_median_ms", median(warpMs)},
                            {"peak_rss_mb", peakRssMb()}};
        writeJson(a->json, j);
        return 0;
    };
}

const BenchRegistration classicBenchReg("classic", addClassicBench);

}  // namespace fsw::bench
