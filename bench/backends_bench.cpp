// fsw-bench backends: every pipeline on the CPU and on OpenCL (RenderOptions::backend), the
// same work on both: the classic and the pre-integrated renderer (brainsmall, linear ramp,
// 512x512, a turn in 2-degree steps), the Fourier renderer (the standard setup; its first
// OpenCL frame, which bakes the clFFT plans and builds the kernels, reported apart), and the
// pre-integration table builders. Median ms, the CPU / OpenCL ratio (> 1: OpenCL faster),
// the largest |CPU - OpenCL| over the images or tables (that it is the same work), and for
// the OpenCL Fourier pipeline its frame time over its own inverse-FFT time (clFFT).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>

#include "bench_common.hpp"
#include "classify/preintegration_opencl.hpp"
#include "commands.hpp"
#include "fsw/backend.hpp"
#include "fsw/preintegration.hpp"
#include "render/classic/classic_renderer.hpp"
#include "render/fourier/fourier_renderer.hpp"
#include "render/preintegrated/preintegrated_renderer.hpp"
#include "standard_setup.hpp"
#include "testing/renderer_traits.hpp"
#include "util/parallel.hpp"
#include "util/timer.hpp"

namespace fsw::bench {

namespace {

struct Row {
    std::string pipeline, setup;
    std::vector<double> cpuMs, openclMs;
    double cpuFirstMs = 0, openclFirstMs = 0, maxDiff = 0;
    nlohmann::json extra = nlohmann::json::object();
};

// Renders frame 0 (untimed in the median: caches, tables, kernel builds) and `frames` more on
// both backends, interleaved, each backend with its own renderer (the comparison the tests
// make, testing/renderer_traits.hpp); the views turn by 2 degrees a frame when `turn`.
// `perFrame(comparison, frame, row)` adds the renderer's own figures.
template <typename Renderer, typename PerFrame>
Row compareRenderers(const BenchSetup& s, int frames, bool turn, int device, PerFrame perFrame) {
    using Traits = test::RendererTraits<Renderer>;
    Row row;
    row.pipeline = Traits::name;
    row.setup = s.description;
    Renderer cpu(s.volume), gpu(s.volume);
    RenderOptions o = s.options;
    o.method = Traits::method;
    o.device = device;
    for (int f = 0; f <= frames; ++f) {
        View v = s.view;
        if (turn) v.azimuth += 2.0 * f;
        const test::BackendComparison<Renderer> c =
            test::renderOnBothBackends(cpu, gpu, s.tf, v, o);
        if (f == 0) {
            row.cpuFirstMs = c.cpu.ms;
            row.openclFirstMs = c.opencl.ms;
        } else {
            row.cpuMs.push_back(c.cpu.ms);
            row.openclMs.push_back(c.opencl.ms);
        }
        row.maxDiff = std::max(row.maxDiff, c.image.maxError);
        perFrame(c, f, row);
        std::fprintf(stderr, "backends bench: %s frame %d/%d: cpu %.1f ms, opencl %.1f ms\n",
                     Traits::name, f, frames, c.cpu.ms, c.opencl.ms);
    }
    return row;
}

template <typename Renderer>
Row compareRenderers(const BenchSetup& s, int frames, bool turn, int device) {
    return compareRenderers<Renderer>(s, frames, turn, device,
                                      [](const test::BackendComparison<Renderer>&, int, Row&) {});
}

}  // namespace

BenchAction addBackendsBench(CLI::App& app) {
    struct Args {
        std::string json;
        bool quick = false;
        int device = -1, threads = 0;
    };
    auto a = std::make_shared<Args>();
    CLI::App* sub = app.add_subcommand(
        "backends", "Every pipeline on the CPU vs OpenCL: ms, CPU/OpenCL ratio, max difference");
    sub->add_option("--json", a->json, "Write the figures as JSON");
    sub->add_flag("--quick", a->quick,
                  "Fewer frames, Fourier at step 0.2 / zoom 5, 128-entry tables (~2 minutes)");
    sub->add_option("--device", a->device, "OpenCL device (-1 = FSW_DEVICE or 0)")
        ->capture_default_str();
    sub->add_option("--threads", a->threads, "CPU threads (0 = all)")->capture_default_str();
    return [a]() {
        const int device = resolveOpenCLDevice(a->device);  // InputError when there is none
        DeviceInfo info;
        for (const DeviceInfo& d : listOpenCLDevices())
            if (d.index == device) info = d;
        const double loadStart = loadAverage();
        const int frames = a->quick ? 3 : 10, fourierFrames = a->quick ? 1 : 2;
        std::vector<Row> rows;

        BenchSetup cs = classicSetup(512);
        cs.options.threads = a->threads;
        rows.push_back(compareRenderers<ClassicRenderer>(cs, frames, true, device));
        BenchSetup ps = cs;
        ps.description += ", PI-NN-OC-SB";
        rows.push_back(compareRenderers<PreintegratedRenderer>(ps, frames, true, device));

        // Fourier: one fixed view (the standard setup), per-stage times of the OpenCL frames.
        BenchSetup fs = a->quick ? fourierStandardSetup(512, 0.2, 5) : fourierStandardSetup();
        fs.options.threads = a->threads;
        {
            std::vector<double> fftMs, synthMs, compMs;
            FourierStageTimes last;
            Row r = compareRenderers<FourierRenderer>(
                fs, fourierFrames, false, device,
                [&](const test::BackendComparison<FourierRenderer>& c, int f, Row& row) {
                    const FourierStageTimes& st = c.opencl.record;
                    if (f == 0) {
                        row.extra["opencl_first_k_inverse_fft_ms"] = st.kInverseMs;
                        row.extra["opencl_first_inverse_fft_ms"] = st.inverseFftMs;
                    } else {
                        fftMs.push_back(st.inverseFftMs + st.kInverseMs);
                        synthMs.push_back(st.slicePadMs);
                        compMs.push_back(st.compositeMs);
                    }
                    last = st;
                });
            const double fft = median(fftMs);
            r.extra["opencl_fft_ms"] = fft;
            r.extra["opencl_synthesize_ms"] = median(synthMs);
            r.extra["opencl_composite_ms"] = median(compMs);
            r.extra["opencl_frame_over_fft"] = fft > 0 ? median(r.openclMs) / fft : 0;
            r.extra["slices"] = last.slices;
            r.extra["slice_size"] = {last.Iz, last.Jz};
            rows.push_back(r);
        }

        // Pre-integration tables, unit length, the ct-bone preset (several pieces).
        const TransferFunction tableTf = TransferFunction::preset("ct-bone");
        const int tableSize = a->quick ? 128 : 256, reps = a->quick ? 2 : 3;
        for (const PreintegrationMethod m :
             {PreintegrationMethod::Exact, PreintegrationMethod::Fast}) {
            const char* name = m == PreintegrationMethod::Exact ? "exact" : "fast";
            Row r;
            r.pipeline = std::string("table-") + name;
            r.setup = "ct-bone, " + std::to_string(tableSize) + "^2 entries, length 1";
            for (int f = 0; f <= reps; ++f) {
                Timer tc;
                const PreintegrationTable ct =
                    buildPreintegrationTable(tableTf, 1.0, tableSize, m, a->threads);
                const double cms = tc.ms();
                Timer tg;
                const PreintegrationTable gt =
                    buildPreintegrationTableOpenCL(device, tableTf, 1.0, tableSize, m);
                const double gms = tg.ms();
                if (f == 0) {
                    r.cpuFirstMs = cms;
                    r.openclFirstMs = gms;
                } else {
                    r.cpuMs.push_back(cms);
                    r.openclMs.push_back(gms);
                }
                r.maxDiff = std::max(r.maxDiff, test::tableDifference(ct, gt));
            }
            rows.push_back(r);
        }
        const double loadEnd = loadAverage();

        std::printf(
            "# backends: CPU (%d threads) vs OpenCL device %d '%s' (%s, %s), load %.2f "
            "at start, %.2f at end\n",
            resolveThreads(a->threads), device, info.name.c_str(), info.platform.c_str(),
            info.type.c_str(), loadStart, loadEnd);
        std::printf(
            "# first: the first frame/build (caches, kernel builds, clFFT plans), not in "
            "the medians; ratio = cpu / opencl\n");
        std::printf(
            "pipeline,setup,frames,cpu_ms,opencl_ms,ratio,cpu_first_ms,opencl_first_ms,"
            "max_abs_diff\n");
        nlohmann::json jr = nlohmann::json::array();
        for (const Row& r : rows) {
            const double c = median(r.cpuMs), g = median(r.openclMs), ratio = g > 0 ? c / g : 0;
            std::printf("%s,\"%s\",%zu,%.3f,%.3f,%.3f,%.3f,%.3f,%.3g\n", r.pipeline.c_str(),
                        r.setup.c_str(), r.cpuMs.size(), c, g, ratio, r.cpuFirstMs, r.openclFirstMs,
                        r.maxDiff);
            nlohmann::json j = {{"pipeline", r.pipeline},
                                {"setup", r.setup},
                                {"frames", r.cpuMs.size()},
                                {"cpu_ms", c},
                                {"opencl_ms", g},
                                {"ratio", ratio},
                                {"cpu_frames_ms", r.cpuMs},
                                {"opencl_frames_ms", r.openclMs},
                                {"cpu_first_ms", r.cpuFirstMs},
                                {"opencl_first_ms", r.openclFirstMs},
                                {"max_abs_diff", r.maxDiff}};
            j.update(r.extra);
            jr.push_back(j);
        }
        for (const Row& r : rows)
            if (r.pipeline == "fourier")
                std::printf(
                    "# fourier on OpenCL: frame %.1f ms, inverse FFTs (clFFT) %.1f ms: "
                    "frame / FFT = %.2f\n",
                    median(r.openclMs), r.extra["opencl_fft_ms"].get<double>(),
                    r.extra["opencl_frame_over_fft"].get<double>());
        nlohmann::json j = {{"bench", "backends"},
                            {"quick", a->quick},
                            {"cpu_threads", resolveThreads(a->threads)},
                            {"device",
                             {{"index", device},
                              {"name", info.name},
                              {"platform", info.platform},
                              {"type", info.type},
                              {"fp64", info.fp64},
                              {"compute_units", info.computeUnits}}},
                            {"load_average_start", loadStart},
                            {"load_average_end", loadEnd},
                            {"rows", jr},
                            {"peak_rss_mb", peakRssMb()}};
        writeJson(a->json, j);
        return 0;
    };
}

const BenchRegistration backendsBenchReg("backends", addBackendsBench);

}  // namespace fsw::bench
