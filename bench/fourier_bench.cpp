// fsw-bench fourier-standard: the thesis's standard setup (Table 6.3): Marschner-Lobb
// extended 41x41x80, view direction (1,1,1), step 0.1, zoom 10, gradients and shading on.
// Prints the per-stage table, the slice count, peak memory and the bare-FFT bound: the same
// count and sizes of transforms as the frame ran, timed alone in the same run with the same
// threads.
#include <cstdio>
#include <memory>

#include "bench_common.hpp"
#include "commands.hpp"
#include "fsw/backend.hpp"
#include "fsw/fourier_renderer.hpp"
#include "fsw/generators.hpp"
#include "fsw/math.hpp"
#include "spectral/fftw_plans.hpp"
#include "spectral/pruned_inverse.hpp"
#include "spectral/spectrum.hpp"
#include "util/parallel.hpp"
#include "util/timer.hpp"

namespace fsw::bench {

namespace {

// A view whose direction in object space is (1, 1, 1).
View diagonalView(int size) {
    const Vec3 z = normalize({1, 1, 1});
    const Vec3 x = normalize(cross({0, 1, 0}, z));
    const Vec3 y = cross(z, x);
    Mat4 r = Mat4::identity();
    for (int c = 0; c < 3; ++c) {
        r.m[0][c] = x[c];
        r.m[1][c] = y[c];
        r.m[2][c] = z[c];
    }
    View v;
    v.matrix = r;
    v.width = v.height = size;
    return v;
}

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

}  // namespace

std::function<int()> addFourierStandardBench(CLI::App& app) {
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
        const Volume vol = MarschnerLobbField::extended().sample();
        const TransferFunction tf = TransferFunction::preset("ml-iso");
        RenderOptions o;
        o.method = Method::Fourier;
        o.shading.enabled = true;
        o.threads = a->threads;
        o.backend = parseBackend(a->backend);
        o.fourier.step = a->step;
        o.fourier.zoom = a->zoom;
        const int threads = resolveThreads(a->threads);
        const View view = diagonalView(a->size);
        FourierRenderer r(vol);
        Timer warm;
        r.render(tf, view, o);  // preprocessing, plans, first K resampling
        const double firstMs = warm.ms();
        const double preMs = r.lastStages().preprocessMs;
        std::vector<double> frames;
        FourierStageTimes best;
        RenderStats rs;
        for (int f = 0; f < std::max(1, a->frames); ++f) {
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
        const double fftMs = o.backend == Backend::Cpu ? bareFftMs(best, Pi, Pj, 2, threads) : 0;
        const double ratio = fftMs > 0 ? frameMs / fftMs : 0;
        const double rss = peakRssMb();
        std::printf("# fourier-standard: ML-extended 41x41x80, direction (1,1,1), step %g, zoom "
                    "%g, shading, %d threads, %s backend, %dx%d output\n",
                    a->step, a->zoom, threads, a->backend.c_str(), a->size, a->size);
        std::printf("# slices %lld kept of %lld, slice %lldx%lld, column passes %lld (x%lld), "
                    "row transforms %lld\n",
                    (long long)best.slices, (long long)best.sliceCount, (long long)best.Iz,
                    (long long)best.Jz, (long long)best.columnPasses,
                    (long long)best.columnsPerPass, (long long)best.rowTransforms);
        std::printf("# samples classified %lld, intermediate image %dx%d\n", (long long)rs.samples,
                    rs.interWidth, rs.interHeight);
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
        std::printf("bench,backend,threads,frame_s,fft_bound_s,ratio,slices,peak_rss_mb,"
                    "first_frame_s\n");
        std::printf("fourier-standard,%s,%d,%.4f,%.4f,%.3f,%lld,%.1f,%.3f\n", a->backend.c_str(),
                    threads, frameMs / 1000, fftMs / 1000, ratio, (long long)best.slices, rss,
                    firstMs / 1000);
        nlohmann::json st = nlohmann::json::object();
        for (const auto& [name, ms] : stages) st[name + "_ms"] = ms;
        nlohmann::json j = {{"bench", "fourier-standard"},
                            {"backend", a->backend},
                            {"threads", threads},
                            {"step", a->step},
                            {"zoom", a->zoom},
                            {"frame_s", frameMs / 1000},
                            {"frames_s", seconds},
                            {"fft_bound_s", fftMs / 1000},
                            {"ratio", ratio},
                            {"slices", best.slices},
                            {"slices_resampled", best.sliceCount},
                            {"slice_size", {best.Iz, best.Jz}},
                            {"column_passes", best.columnPasses},
                            {"row_transforms", best.rowTransforms},
                            {"peak_rss_mb", rss},
                            {"samples", rs.samples},
                            {"intermediate", {rs.interWidth, rs.interHeight}},
                            {"first_frame_s", firstMs / 1000},
                            {"stages", st}};
        writeJson(a->json, j);
        return 0;
    };
}

}  // namespace fsw::bench
