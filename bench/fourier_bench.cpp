// fsw-bench fourier-standard: the thesis's standard setup (Table 6.3): Marschner-Lobb
// extended 41x41x80, view direction (1,1,1), step 0.1, zoom 10, gradients and shading on.
// fsw-bench fourier-volume: the same figures for a volume file (e.g. the bonsai memory goal).
// Both print the per-stage table, the slice count, peak memory and the bare-FFT bound: the
// same count and sizes of transforms as the frame ran, timed alone in the same run with the
// same threads.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "bench_common.hpp"
#include "commands.hpp"
#include "fsw/backend.hpp"
#include "render/fourier/fourier_renderer.hpp"
#include "fsw/volume_io.hpp"
#include "spectral/fftw_plans.hpp"
#include "spectral/pruned_inverse.hpp"
#include "spectral/spectrum.hpp"
#include "standard_setup.hpp"
#include "util/parallel.hpp"
#include "util/timer.hpp"

namespace fsw::bench {

namespace {

// The frame's transforms alone: the K inverse (lines along k of the mixed volumes) and the
// pruned slice inverses (column passes and rows), with the pipeline's threading.
double bareFftMs(const FourierStageTimes& s, int64_t Pi, int64_t Pj, int volumes, int threads) {
    spectral::SpectrumShape shape;
    shape.n = {Pi, Pj, s.sliceCount};
    shape.layout = spectral::Layout::Half;
    spectral::Spectrum<float> mixed(shape);
    Timer tk;
    for (int v = 0; v < volumes; ++v)
        spectral::transformAxes(mixed, 4u, spectral::FftKind::Backward, threads);
    const double kMs = tk.ms();
    const spectral::PrunedSliceInverse<float> inv(s.Iz, s.Jz, s.columnsPerPass);
    const int64_t passes = s.columnPasses;
    const double rowsPerPass = passes > 0 ? double(s.rowTransforms) / double(passes) : 0;
    Timer ts;
    parallelFor(passes, threads, 8, [&](int64_t p0, int64_t p1) {
        spectral::AlignedVector<std::complex<float>> buf(std::size_t(s.columnsPerPass * s.Jz));
        spectral::AlignedVector<std::complex<float>> scratch(std::size_t(s.Iz / 2 + 1));
        spectral::AlignedVector<float> row(std::size_t(s.Iz));
        double owed = 0;
        for (int64_t p = p0; p < p1; ++p) {
            inv.columns(buf.data());
            owed += rowsPerPass;
            for (; owed >= 1; owed -= 1)
                inv.row(buf.data(), int64_t(owed) % s.Jz, scratch.data(), row.data());
        }
    });
    return kMs + ts.ms();
}

// For comparison: the transforms of an unpruned pipeline, one full Iz x Jz C2R per slice and
// channel (what the thesis's pipeline does), timed alone with the same threads.
double fullSliceFftMs(const FourierStageTimes& s, int channels, int threads) {
    spectral::FftDesc d;
    d.kind = spectral::FftKind::C2R;
    d.precision = spectral::Precision::Float;
    d.dims = {s.Iz, s.Jz, 1};
    d.axes = 3;
    d.rigor = spectral::PlanRigor::Measure;
    const auto plan = spectral::getPlan(d);
    const int64_t count = s.slices * channels;
    Timer t;
    parallelFor(count, threads, 4, [&](int64_t c0, int64_t c1) {
        spectral::AlignedVector<std::complex<float>> in(std::size_t((s.Iz / 2 + 1) * s.Jz));
        spectral::AlignedVector<float> out(std::size_t(s.Iz * s.Jz));
        for (int64_t c = c0; c < c1; ++c) plan->execute(in.data(), out.data());
    });
    return t.ms();
}

struct RunSetup {
    std::string bench, description, backend, json;
    int frames = 3;
};

// Renders one warm-up frame and `frames` timed ones, prints the stage table and the
// summary row, writes the JSON.
int runFourier(const RunSetup& run, const Volume& vol, const TransferFunction& tf, const View& view,
               const RenderOptions& o) {
    const int threads = resolveThreads(o.threads);
    FourierRenderer r(vol);
    Timer warm;
    r.render(tf, view, o);  // preprocessing, plans, first K resampling
    const double firstMs = warm.ms();
    const double preMs = r.lastStages().preprocessMs;
    std::vector<double> frames;
    FourierStageTimes best;
    RenderStats rs;
    for (int f = 0; f < std::max(1, run.frames); ++f) {
        r.render(tf, view, o, &rs);
        frames.push_back(r.lastStages().frameMs);
        if (f == 0 || r.lastStages().frameMs < best.frameMs) best = r.lastStages();
    }
    const double frameMs = median(frames);
    std::vector<double> seconds;
    for (double ms : frames) seconds.push_back(ms / 1000);
    const ShearWarp& sw = r.lastFactorization();
    const int64_t Pi = sw.permDims[0] + 2 * o.fourier.border;
    const int64_t Pj = sw.permDims[1] + 2 * o.fourier.border;
    const int volumes = o.shading.enabled ? 2 : 1;
    const double fftMs = o.backend == Backend::Cpu ? bareFftMs(best, Pi, Pj, volumes, threads) : 0;
    const double ratio = fftMs > 0 ? frameMs / fftMs : 0;
    const double fullMs =
        o.backend == Backend::Cpu ? fullSliceFftMs(best, o.shading.enabled ? 4 : 1, threads) : 0;
    const double rss = peakRssMb();
    std::printf("# %s: %s, %d threads, %s backend, %dx%d output\n", run.bench.c_str(),
                run.description.c_str(), threads, run.backend.c_str(), view.width, view.height);
    std::printf(
        "# slices %lld kept of %lld, slice %lldx%lld, column passes %lld (x%lld), "
        "row transforms %lld\n",
        (long long)best.slices, (long long)best.sliceCount, (long long)best.Iz, (long long)best.Jz,
        (long long)best.columnPasses, (long long)best.columnsPerPass,
        (long long)best.rowTransforms);
    std::printf("# samples classified %lld, intermediate image %dx%d, held %.1f MiB\n",
                (long long)rs.samples, rs.interWidth, rs.interHeight,
                double(best.bytes) / (1024.0 * 1024.0));
    std::printf("# per-slice stages are thread time summed over %d threads; the rest wall\n",
                threads);
    std::printf("stage,ms\n");
    const std::vector<std::pair<std::string, double>> stages = {
        {"k_zero_pad", best.kPadMs},        {"k_derive", best.kDeriveMs},
        {"k_inverse_fft", best.kInverseMs}, {"slice_zero_pad", best.slicePadMs},
        {"phase_shift", best.phaseShiftMs}, {"derive", best.deriveMs},
        {"inverse_fft", best.inverseFftMs}, {"slices_wall", best.slicesWallMs},
        {"compositing", best.compositeMs},  {"warp", best.warpMs},
        {"preprocessing", preMs},           {"frame", best.frameMs}};
    for (const auto& [name, ms] : stages) std::printf("%s,%.2f\n", name.c_str(), ms);
    std::printf(
        "# fft_bound_s: this frame's (pruned) transforms alone; unpruned_fft_s: one full "
        "%lldx%lld C2R per slice and channel alone\n",
        (long long)best.Iz, (long long)best.Jz);
    std::printf(
        "bench,backend,threads,frame_s,fft_bound_s,ratio,unpruned_fft_s,slices,"
        "peak_rss_mb,first_frame_s\n");
    std::printf("%s,%s,%d,%.4f,%.4f,%.3f,%.4f,%lld,%.1f,%.3f\n", run.bench.c_str(),
                run.backend.c_str(), threads, frameMs / 1000, fftMs / 1000, ratio, fullMs / 1000,
                (long long)best.slices, rss, firstMs / 1000);
    nlohmann::json st = nlohmann::json::object();
    for (const auto& [name, ms] : stages) st[name + "_ms"] = ms;
    nlohmann::json j = {{"bench", run.bench},
                        {"description", run.description},
                        {"backend", run.backend},
                        {"threads", threads},
                        {"step", o.fourier.step},
                        {"zoom", o.fourier.zoom},
                        {"frame_s", frameMs / 1000},
                        {"frames_s", seconds},
                        {"fft_bound_s", fftMs / 1000},
                        {"ratio", ratio},
                        {"unpruned_fft_s", fullMs / 1000},
                        {"slices", best.slices},
                        {"slices_resampled", best.sliceCount},
                        {"slice_size", {best.Iz, best.Jz}},
                        {"column_passes", best.columnPasses},
                        {"row_transforms", best.rowTransforms},
                        {"peak_rss_mb", rss},
                        {"held_mb", double(best.bytes) / (1024.0 * 1024.0)},
                        {"samples", rs.samples},
                        {"intermediate", {rs.interWidth, rs.interHeight}},
                        {"first_frame_s", firstMs / 1000},
                        {"stages", st}};
    writeJson(run.json, j);
    return 0;
}

}  // namespace

BenchAction addFourierStandardBench(CLI::App& app) {
    struct Args {
        std::string json, backend = "cpu";
        int frames = 3, size = 512, threads = 0;
        double step = 0.1, zoom = 10;
    };
    auto a = std::make_shared<Args>();
    CLI::App* sub = app.add_subcommand(
        "fourier-standard",
        "Fourier shear-warp, thesis standard setup (ML-extended, (1,1,1), step 0.1, zoom 10)");
    sub->add_option("--backend", a->backend, "cpu or opencl")->capture_default_str();
    sub->add_option("--json", a->json, "Write the figures as JSON");
    sub->add_option("--frames", a->frames, "Timed frames after one warm-up frame")
        ->capture_default_str();
    sub->add_option("--threads", a->threads, "Threads (0 = all)")->capture_default_str();
    sub->add_option("--size", a->size, "Output width and height")->capture_default_str();
    sub->add_option("--step", a->step, "Ray sampling distance (voxels)")->capture_default_str();
    sub->add_option("--zoom", a->zoom, "Zero-padding zoom")->capture_default_str();
    return [a]() {
        BenchSetup s = fourierStandardSetup(a->size, a->step, a->zoom);
        s.options.threads = a->threads;
        s.options.backend = parseBackend(a->backend);
        return runFourier({"fourier-standard", s.description, a->backend, a->json, a->frames},
                          s.volume, s.tf, s.view, s.options);
    };
}

BenchAction addFourierVolumeBench(CLI::App& app) {
    struct Args {
        std::string volume, json, backend = "cpu", tf = "linear-ramp";
        int frames = 1, size = 512, threads = 0;
        double step = 0.5, zoom = 2, azimuth = 30, elevation = 20;
        bool noShading = false;
    };
    auto a = std::make_shared<Args>();
    CLI::App* sub = app.add_subcommand(
        "fourier-volume", "Fourier shear-warp on a volume file: stage times and peak memory");
    sub->add_option("volume", a->volume, "Volume file")->required();
    sub->add_option("--backend", a->backend, "cpu or opencl")->capture_default_str();
    sub->add_option("--json", a->json, "Write the figures as JSON");
    sub->add_option("--frames", a->frames, "Timed frames after one warm-up frame")
        ->capture_default_str();
    sub->add_option("--threads", a->threads, "Threads (0 = all)")->capture_default_str();
    sub->add_option("--size", a->size, "Output width and height")->capture_default_str();
    sub->add_option("--step", a->step, "Ray sampling distance (voxels)")->capture_default_str();
    sub->add_option("--zoom", a->zoom, "Zero-padding zoom")->capture_default_str();
    sub->add_option("--azimuth", a->azimuth, "View azimuth (degrees)")->capture_default_str();
    sub->add_option("--elevation", a->elevation, "View elevation (degrees)")->capture_default_str();
    sub->add_option("--tf", a->tf, "linear-ramp (opacity = normalized value) or a preset/file")
        ->capture_default_str();
    sub->add_flag("--no-shading", a->noShading, "Without gradients and shading");
    return [a]() {
        const Volume vol = readVolume(a->volume);
        const TransferFunction tf =
            a->tf == "linear-ramp"
                ? TransferFunction({{0.0, 1, 1, 1, 0.0}, {1.0, 1, 1, 1, 1.0}})
                : TransferFunction::fromSpec(a->tf, vol.rangeMin(), vol.rangeMax());
        RenderOptions o;
        o.method = Method::Fourier;
        o.shading.enabled = !a->noShading;
        o.threads = a->threads;
        o.backend = parseBackend(a->backend);
        o.fourier.step = a->step;
        o.fourier.zoom = a->zoom;
        View view;
        view.azimuth = a->azimuth;
        view.elevation = a->elevation;
        view.width = view.height = a->size;
        const auto& n = vol.dims();
        char d[512];
        std::snprintf(d, sizeof d, "%s %lldx%lldx%lld, az %g el %g, step %g, zoom %g, %s",
                      std::filesystem::path(a->volume).filename().c_str(), (long long)n[0],
                      (long long)n[1], (long long)n[2], a->azimuth, a->elevation, a->step, a->zoom,
                      a->noShading ? "no shading" : "shading");
        return runFourier({"fourier-volume", d, a->backend, a->json, a->frames}, vol, tf, view, o);
    };
}

const BenchRegistration fourierStandardBenchReg("fourier-standard", addFourierStandardBench);
const BenchRegistration fourierVolumeBenchReg("fourier-volume", addFourierVolumeBench);

}  // namespace fsw::bench
