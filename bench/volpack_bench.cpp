// fsw-bench volpack: Lacroute's VolPack against fsw's classic and pre-integrated shear-warp on
// the same 8-bit volumes (Brainsmall, Bonsai downsampled to 128^3, Engine), the same linear
// opacity ramp (opacity = normalized value, no shading, white), the same view (VolPack's
// matrices set from fsw's View: rotation, scale, pixel centres), the same thresholds
// (VP_MIN_VOXEL_OPACITY / a TF cut at it, VP_MAX_RAY_OPACITY = ertThreshold), the same
// image size and a bilinear warp like VolPack's: 180 degrees about the vertical axis in
// 2-degree steps. Each renderer renders the whole turn in a row (as an animation would), in
// --rounds rounds whose order rotates; the images are compared in a pass of their own, not
// timed. VolPack's classification (vpClassifyVolume:
// classification and run-length encoding) is reported apart from its frames, as are fsw's
// slice stacks and tables (warm-up frames at 0 and 90 degrees, not timed). Prints mean and
// median ms/frame, fsw / VolPack ratios and the rmse of the alpha and grey channels against
// VolPack; --images writes fsw classic | fsw pre-integrated | VolPack side by side. CSV
// setup_ms: VolPack's vpClassifyVolume; fsw's constructor and warm-up frames. CSV frames: the timed
// frames (--frames x --rounds; VolPack's on its fastest CPU).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>

#include "bench_common.hpp"
#include "bench_data.hpp"
#include "commands.hpp"
#include "render/classic/classic_renderer.hpp"
#include "fsw/error.hpp"
#include "fsw/image.hpp"
#include "render/preintegrated/preintegrated_renderer.hpp"
#include "fsw/volume_io.hpp"
#include "util/parallel.hpp"
#include "util/timer.hpp"
#include "volpack_renderer.hpp"

namespace fsw::bench {

namespace {

struct Dataset {
    std::string name;
    Volume volume;  // UInt8, range [0, 255]: what both VolPack and fsw render
};

// The volume quantized to 8 bits over its value range (VolPack takes 8-bit scalars), as a
// UInt8 volume whose normalization range is [0, 255], so value q normalizes to q / 255.
Volume quantize(const Volume& v) {
    const std::vector<float> f = v.normalizedFloats();
    Volume q(v.dims(), ScalarType::UInt8, v.spacing());
    uint8_t* b = q.bytes();
    for (std::size_t i = 0; i < f.size(); ++i)
        b[i] = uint8_t(std::lround(std::clamp(f[i], 0.0f, 1.0f) * 255.0f));
    q.setRange(0, 255);
    return q;
}

// Per-channel rmse (grey: the premultiplied red channel) and the largest alpha difference.
struct Diff {
    double alpha = 0, grey = 0, maxAlpha = 0;
};
Diff difference(const Image& a, const Image& b) {
    Diff d;
    const std::vector<float>&pa = a.pixels(), &pb = b.pixels();
    if (pa.size() != pb.size() || pa.empty()) return {-1, -1, -1};
    double sa = 0, sg = 0;
    for (std::size_t i = 0; i < pa.size(); i += 4) {
        const double ea = pa[i + 3] - pb[i + 3], eg = pa[i] - pb[i];
        sa += ea * ea;
        sg += eg * eg;
        d.maxAlpha = std::max(d.maxAlpha, std::abs(ea));
    }
    const double n = double(pa.size() / 4);
    d.alpha = std::sqrt(sa / n);
    d.grey = std::sqrt(sg / n);
    return d;
}

// Images side by side over black.
Image sideBySide(const std::vector<const Image*>& imgs) {
    int w = 0, h = 0;
    for (const Image* im : imgs) {
        w += im->width();
        h = std::max(h, im->height());
    }
    Image out(w, h);
    int x0 = 0;
    for (const Image* im : imgs) {
        for (int y = 0; y < im->height(); ++y)
            for (int x = 0; x < im->width(); ++x) std::copy_n(im->at(x, y), 4, out.at(x0 + x, y));
        x0 += im->width();
    }
    return overBackground(out, {0, 0, 0});
}

struct Series {
    std::vector<double> ms, compositeMs, warpMs;
    std::vector<Diff> diff;  // against VolPack
    double setupMs = 0;
};

}  // namespace

BenchAction addVolpackBench(CLI::App& app) {
    struct Args {
        std::string json, data, only, images, warp = "bilinear";
        int frames = 90, rounds = 2, size = 512, threads = 0;
        double minOpacity = 0, ert = 0.99;
    };
    auto a = std::make_shared<Args>();
    CLI::App* sub = app.add_subcommand(
        "volpack", "VolPack vs fsw classic and pre-integrated shear-warp: ms/frame, images");
    sub->add_option("--json", a->json, "Write the figures as JSON");
    sub->add_option("--frames", a->frames, "Frames (2-degree steps)")->capture_default_str();
    sub->add_option("--rounds", a->rounds,
                    "Timed turns per renderer (each renderer's turn in a row, the order rotating)")
        ->capture_default_str();
    sub->add_option("--size", a->size, "Output width and height")->capture_default_str();
    sub->add_option("--threads", a->threads, "fsw threads (0 = all; VolPack uses one)")
        ->capture_default_str();
    sub->add_option("--images", a->images,
                    "Directory for PNGs of frame 0 and frames/2: fsw classic | fsw "
                    "pre-integrated | VolPack");
    sub->add_option("--min-opacity", a->minOpacity,
                    "VP_MIN_VOXEL_OPACITY; fsw's ramp is cut to 0 at and below it")
        ->capture_default_str();
    sub->add_option("--ert", a->ert, "Early ray termination (VP_MAX_RAY_OPACITY, fsw --ert)")
        ->capture_default_str();
    sub->add_option("--warp", a->warp, "fsw's warp filter (VolPack's is bilinear)")
        ->capture_default_str();
    sub->add_option("--data", a->data,
                    "Directory of engine.nii.gz and bonsai.nii.gz (default: ../shared/data)");
    sub->add_option("--dataset", a->only, "Only datasets whose name contains this");
    return [a]() {
        if (a->frames < 1) throw InputError("--frames: at least 1");
        if (a->rounds < 1 || a->rounds > 100) throw InputError("--rounds: 1 to 100");
        if (a->size < 16 || a->size > 8192) throw InputError("--size: 16 to 8192 pixels");
        if (!(a->minOpacity >= 0 && a->minOpacity < 1))
            throw InputError("--min-opacity: in [0, 1)");
        if (!(a->ert > 0 && a->ert <= 1)) throw InputError("--ert: in (0, 1]");
        const WarpFilter warp = parseWarpFilter(a->warp);
        if (!a->images.empty()) {
            std::error_code ec;
            std::filesystem::create_directories(a->images, ec);
            if (ec) throw InputError("--images: cannot create " + a->images + ": " + ec.message());
        }
        const double loadStart = loadAverage();
        std::vector<int> cpus = allowedCpus();

        // Datasets; missing files are skipped with a message naming them.
        std::vector<Dataset> sets;
        auto want = [&](const std::string& n) {
            return a->only.empty() || n.find(a->only) != std::string::npos;
        };
        if (!std::filesystem::exists(kBrainsmall)) {
            std::fprintf(stderr, "volpack bench: %s not found (libvolpack1-dev), skipped\n",
                         kBrainsmall);
        } else if (want("brainsmall")) {
            Volume v = readVolume(kBrainsmall);
            sets.push_back({"brainsmall-" + dimsText(v.dims()), quantize(v)});
        }
        if (want("bonsai")) {
            const std::string bonsai = findShared("bonsai.nii.gz", a->data);
            if (bonsai.empty())
                std::fprintf(stderr, "volpack bench: bonsai.nii.gz not found, skipped\n");
            else
                sets.push_back({"bonsai-128x128x128",
                                quantize(downsample(readVolume(bonsai), {128, 128, 128}))});
        }
        if (want("engine")) {
            const std::string engine = findShared("engine.nii.gz", a->data);
            if (engine.empty()) {
                std::fprintf(stderr, "volpack bench: engine.nii.gz not found, skipped\n");
            } else {
                Volume v = readVolume(engine);
                sets.push_back({"engine-" + dimsText(v.dims()), quantize(v)});
            }
        }
        if (sets.empty()) {
            std::fprintf(stderr, "volpack bench: no dataset found\n");
            return 2;
        }

        // The same classification on both sides: opacity = value / 255, 0 at and below the
        // minimum voxel opacity (VolPack drops those voxels; fsw's ramp is cut there).
        std::array<float, 256> opacity{};
        for (int v = 0; v < 256; ++v) opacity[std::size_t(v)] = float(v) / 255.0f;
        std::vector<TFPoint> points{{0.0, 1, 1, 1, 0.0}, {1.0, 1, 1, 1, 1.0}};
        if (a->minOpacity > 0) {
            const double t = a->minOpacity, eps = 1.0 / 4096;
            points = {{0.0, 1, 1, 1, 0.0},
                      {t, 1, 1, 1, 0.0},
                      {std::min(1.0, t + eps), 1, 1, 1, std::min(1.0, t + eps)},
                      {1.0, 1, 1, 1, 1.0}};
        }
        const TransferFunction tf(points);
        RenderOptions opt;
        opt.threads = a->threads;
        opt.ertThreshold = a->ert;
        opt.warp = warp;
        const int threads = resolveThreads(a->threads);

        std::printf(
            "bench,dataset,dims,renderer,threads,frames,mean_ms,median_ms,ratio_mean,"
            "ratio_median,composite_median_ms,warp_median_ms,setup_ms,rmse_alpha,rmse_grey,"
            "max_alpha_diff,load_1min\n");
        nlohmann::json rows = nlohmann::json::array();
        for (const Dataset& ds : sets) {
            const Volume& vol = ds.volume;
            std::vector<uint8_t> voxels(vol.bytes(), vol.bytes() + vol.byteSize());
            VolPackRenderer vp(std::move(voxels), vol.dims(), vol.spacing(), opacity, a->minOpacity,
                               a->ert);
            Series sv, sc, sp;
            std::vector<Series> svOn(cpus.size());  // VolPack's frames by CPU
            sv.setupMs = vp.classifyMs();
            Timer setup;
            ClassicRenderer classic(vol);
            sc.setupMs = setup.ms();
            setup.reset();
            PreintegratedRenderer pre(vol);
            sp.setupMs = setup.ms();
            // Both render into images they keep (VolPack into its own buffer, fsw into ic and
            // ip), so no frame pays for a fresh 512^2 allocation and its page faults.
            Image ic, ip;
            // Warm-up, not timed: fsw builds the slice stacks of both principal axes the turn
            // uses (and the pre-integration table); VolPack has its three RLE volumes already.
            for (const double az : {0.0, 90.0}) {
                View view;
                view.azimuth = az;
                view.width = view.height = a->size;
                Timer t;
                classic.render(tf, view, opt, ic);
                sc.setupMs += t.ms();
                t.reset();
                pre.render(tf, view, opt, ip);
                sp.setupMs += t.ms();
                vp.render(view);
            }
            const double load = loadAverage();
            auto viewAt = [&](int f) {
                View view;
                view.azimuth = 2.0 * f;
                view.width = view.height = a->size;
                return view;
            };
            // Timed: each renderer renders the whole turn in a row, as an animation would (its
            // own data warm from the frame before, the others' not in the way), in rounds
            // whose order rotates so that the machine's drift falls on all three alike.
            // VolPack (one thread) renders its turn on each CPU of the process in turn, pinned:
            // this machine's CPUs need not be equally fast, and its reference is its fastest.
            auto turnVolPack = [&] {
                for (std::size_t c = 0; c < cpus.size(); ++c) {
                    const PinnedToCpu pin(cpus[c]);
                    if (!pin.pinned()) cpus[c] = -1;  // reported as unpinned
                    for (int f = 0; f < a->frames; ++f) {
                        Timer t;
                        vp.render(viewAt(f));
                        svOn[c].ms.push_back(t.ms());
                    }
                }
            };
            auto turnFsw = [&](auto& renderer, Image& img, Series& s) {
                for (int f = 0; f < a->frames; ++f) {
                    RenderStats st;
                    Timer t;
                    renderer.render(tf, viewAt(f), opt, img, &st);
                    s.ms.push_back(t.ms());
                    s.compositeMs.push_back(st.compositeMs);
                    s.warpMs.push_back(st.warpMs);
                }
            };
            for (int round = 0; round < a->rounds; ++round)
                for (int r = 0; r < 3; ++r) switch ((round + r) % 3) {
                        case 0:
                            turnVolPack();
                            break;
                        case 1:
                            turnFsw(classic, ic, sc);
                            break;
                        default:
                            turnFsw(pre, ip, sp);
                            break;
                    }
            // VolPack's reference: its figures on the CPU where its mean frame was fastest.
            std::size_t fastest = 0;
            for (std::size_t c = 1; c < cpus.size(); ++c)
                if (mean(svOn[c].ms) < mean(svOn[fastest].ms)) fastest = c;
            sv.ms = svOn[fastest].ms;
            // How much slower its slowest CPU was: fsw's threads run on all of them, so a slow one
            // paces fsw's frames too (two threads on CPUs 1.6x apart take 1.6 / 2.6 of the fast
            // CPU's one-thread time, not 1 / 2).
            double slowestMs = mean(sv.ms);
            for (std::size_t c = 0; c < cpus.size(); ++c)
                if (!svOn[c].ms.empty()) slowestMs = std::max(slowestMs, mean(svOn[c].ms));
            nlohmann::json volpackByCpu = nlohmann::json::array();
            for (std::size_t c = 0; c < cpus.size(); ++c)
                volpackByCpu.push_back({{"cpu", cpus[c]},
                                        {"mean_ms", mean(svOn[c].ms)},
                                        {"median_ms", median(svOn[c].ms)}});
            // Not timed: the three images of every frame compared.
            for (int f = 0; f < a->frames; ++f) {
                const View view = viewAt(f);
                vp.render(view);
                classic.render(tf, view, opt, ic);
                pre.render(tf, view, opt, ip);
                const Image iv = vp.image();
                sc.diff.push_back(difference(ic, iv));
                sp.diff.push_back(difference(ip, iv));
                if (!a->images.empty() && (f == 0 || f == a->frames / 2)) {
                    char name[64];
                    std::snprintf(name, sizeof name, "-f%03d.png", f);
                    const std::string path =
                        (std::filesystem::path(a->images) / ("volpack-" + ds.name + name)).string();
                    writeImage(path, sideBySide({&ic, &ip, &iv}));
                    std::fprintf(stderr, "wrote %s (fsw classic | fsw pre-integrated | VolPack)\n",
                                 path.c_str());
                }
            }
            const double vMean = mean(sv.ms), vMedian = median(sv.ms);
            const std::string dims = dimsText(vol.dims());
            auto row = [&](const char* renderer, const Series& s, int nThreads) {
                Diff d;
                for (const Diff& x : s.diff) {
                    d.alpha += x.alpha / double(s.diff.size());
                    d.grey += x.grey / double(s.diff.size());
                    d.maxAlpha = std::max(d.maxAlpha, x.maxAlpha);
                }
                const double m = mean(s.ms), md = median(s.ms);
                const double comp = median(s.compositeMs), warp = median(s.warpMs);
                std::printf(
                    "volpack,%s,%s,%s,%d,%zu,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.5f,%.5f,%.4f,"
                    "%.2f\n",
                    ds.name.c_str(), dims.c_str(), renderer, nThreads, s.ms.size(), m, md,
                    vMean > 0 ? m / vMean : 0, vMedian > 0 ? md / vMedian : 0, comp, warp,
                    s.setupMs, d.alpha, d.grey, d.maxAlpha, load);
                rows.push_back({{"dataset", ds.name},
                                {"dims", dims},
                                {"renderer", renderer},
                                {"threads", nThreads},
                                {"frames", s.ms.size()},
                                {"mean_ms", m},
                                {"median_ms", md},
                                {"ratio_mean", vMean > 0 ? m / vMean : 0},
                                {"ratio_median", vMedian > 0 ? md / vMedian : 0},
                                {"composite_median_ms", comp},
                                {"warp_median_ms", warp},
                                {"setup_ms", s.setupMs},
                                {"rmse_alpha_vs_volpack", d.alpha},
                                {"rmse_grey_vs_volpack", d.grey},
                                {"max_alpha_diff_vs_volpack", d.maxAlpha},
                                {"load_1min", load}});
            };
            row("volpack", sv, 1);
            rows.back()["cpu"] = cpus[fastest];
            rows.back()["by_cpu"] = volpackByCpu;
            row("fsw-classic", sc, threads);
            row("fsw-preintegrated", sp, threads);
            std::fflush(stdout);
            std::fprintf(stderr,
                         "%s: VolPack vpClassifyVolume (classification, run-length encoding) "
                         "%.1f ms; ms/frame VolPack %.3f (CPU %d, the fastest of %zu; %.2fx that "
                         "on the slowest), fsw classic %.3f (%.2fx), fsw pre-integrated %.3f "
                         "(%.2fx); load %.2f\n",
                         ds.name.c_str(), sv.setupMs, vMean, cpus[fastest], cpus.size(),
                         vMean > 0 ? slowestMs / vMean : 0, mean(sc.ms), mean(sc.ms) / vMean,
                         mean(sp.ms), mean(sp.ms) / vMean, load);
        }
        // Goals: fsw classic <= 0.5 x VolPack, fsw pre-integrated <= 1.0 x VolPack (mean).
        bool classicGoal = true, piGoal = true;
        for (const auto& r : rows) {
            if (r["renderer"] == "fsw-classic") classicGoal &= r["ratio_mean"] <= 0.5;
            if (r["renderer"] == "fsw-preintegrated") piGoal &= r["ratio_mean"] <= 1.0;
        }
        std::fprintf(stderr,
                     "volpack bench: fsw classic <= 0.5x VolPack: %s; fsw pre-integrated <= "
                     "1.0x VolPack: %s (%d fsw threads, VolPack 1)\n",
                     classicGoal ? "met" : "NOT met", piGoal ? "met" : "NOT met", threads);
        nlohmann::json j = {{"bench", "volpack"},
                            {"threads", threads},
                            {"volpack_threads", 1},
                            {"size", a->size},
                            {"frames", a->frames},
                            {"tf", "linear-ramp"},
                            {"min_voxel_opacity", a->minOpacity},
                            {"ert", a->ert},
                            {"warp", a->warp},
                            {"shading", false},
                            {"load_average_1min_start", loadStart},
                            {"load_average_1min_end", loadAverage()},
                            {"goal_classic_half_of_volpack", classicGoal},
                            {"goal_preintegrated_at_most_volpack", piGoal},
                            {"rows", rows},
                            {"peak_rss_mb", peakRssMb()}};
        writeJson(a->json, j);
        return 0;
    };
}

const BenchRegistration volpackBenchReg("volpack", addVolpackBench);

}  // namespace fsw::bench
