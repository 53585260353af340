// fsw-bench preintegrated: the setup of Schulze et al. 2003, Table 1: the standard (classic)
// shear-warp and the pre-integrated one for {nearest, bilinear lookup} x {no, with opacity
// correction} x {slice-sized, image-sized buffer slices}, on Engine, Brainsmall and Bonsai
// (and box-filtered downsamples of them), linear opacity ramp over the data range, 512x512,
// 180 degrees about the vertical axis in 2-degree steps (first frame excluded: it builds the
// slice stacks and the table). Mean and median ms/frame and the PI / standard ratio.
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
#include "render/preintegrated/preintegrated_renderer.hpp"
#include "fsw/volume_io.hpp"
#include "util/parallel.hpp"
#include "util/timer.hpp"

namespace fsw::bench {

namespace {

struct Dataset {
    std::string name;
    Volume volume;
};

// Fraction of voxels the linear ramp leaves fully transparent (normalized value 0).
double transparentFraction(const Volume& v) {
    const std::vector<float> f = v.normalizedFloats();
    int64_t n = 0;
    for (float x : f) n += x <= 0.0f;
    return f.empty() ? 0.0 : double(n) / double(f.size());
}

struct Row {
    std::string dataset, dims, variant;
    double meanMs = 0, medianMs = 0, compositeMs = 0, ratio = 0;
    int64_t samples = 0;
};

}  // namespace

BenchAction addPreintegratedBench(CLI::App& app) {
    struct Args {
        std::string json, backend = "cpu", data, only;
        int frames = 90, size = 512, threads = 0, tableSize = 256;
    };
    auto a = std::make_shared<Args>();
    CLI::App* sub = app.add_subcommand(
        "preintegrated",
        "Pre-integrated vs standard shear-warp (Schulze et al. 2003, Table 1): ms/frame");
    sub->add_option("--backend", a->backend, "cpu or opencl")->capture_default_str();
    sub->add_option("--json", a->json, "Write the figures as JSON");
    sub->add_option("--frames", a->frames, "Frames (2-degree steps; the first is not timed)")
        ->capture_default_str();
    sub->add_option("--size", a->size, "Output width and height")->capture_default_str();
    sub->add_option("--threads", a->threads, "Threads (0 = all)")->capture_default_str();
    sub->add_option("--table-size", a->tableSize, "Pre-integration table entries per axis")
        ->capture_default_str();
    sub->add_option("--data", a->data,
                    "Directory of engine.nii.gz and bonsai.nii.gz "
                    "(default: ../shared/data)");
    sub->add_option("--dataset", a->only, "Only datasets whose name contains this");
    return [a]() {
        const Backend backend = parseBackend(a->backend);
        if (a->frames < 2) throw InputError("--frames: at least 2 (the first is not timed)");
        // Datasets; missing files are skipped with a message.
        std::vector<Dataset> sets;
        auto want = [&](const std::string& n) {
            return a->only.empty() || n.find(a->only) != std::string::npos;
        };
        const std::string engine = findShared("engine.nii.gz", a->data);
        if (engine.empty()) {
            std::fprintf(stderr, "preintegrated bench: engine.nii.gz not found, skipped\n");
        } else {
            Volume v = readVolume(engine);
            if (want("engine-" + dimsText({128, 128, 55})))
                sets.push_back(
                    {"engine-" + dimsText({128, 128, 55}), downsample(v, {128, 128, 55})});
            if (want("engine-" + dimsText(v.dims())))
                sets.push_back({"engine-" + dimsText(v.dims()), std::move(v)});
        }
        if (!std::filesystem::exists(kBrainsmall)) {
            std::fprintf(stderr, "preintegrated bench: %s not found, skipped\n", kBrainsmall);
        } else {
            Volume v = readVolume(kBrainsmall);
            if (want("brainsmall-" + dimsText(v.dims())))
                sets.push_back({"brainsmall-" + dimsText(v.dims()), std::move(v)});
        }
        const std::string bonsai = findShared("bonsai.nii.gz", a->data);
        if (bonsai.empty()) {
            std::fprintf(stderr, "preintegrated bench: bonsai.nii.gz not found, skipped\n");
        } else {
            Volume v = readVolume(bonsai);
            if (want("bonsai-" + dimsText({128, 128, 128})))
                sets.push_back(
                    {"bonsai-" + dimsText({128, 128, 128}), downsample(v, {128, 128, 128})});
            if (want("bonsai-" + dimsText(v.dims())))
                sets.push_back({"bonsai-" + dimsText(v.dims()), std::move(v)});
        }
        if (sets.empty()) {
            std::fprintf(stderr, "preintegrated bench: no dataset found\n");
            return 2;
        }
        const TransferFunction tf({{0.0, 1, 1, 1, 0.0}, {1.0, 1, 1, 1, 1.0}});  // linear ramp
        RenderOptions base;
        base.threads = a->threads;
        base.backend = backend;
        base.preintegrated.tableSize = a->tableSize;

        struct Variant {
            std::string name;
            bool pi;
            TableLookup lookup;
            bool oc;
            PreintegratedOptions::Buffer buffer;
        };
        std::vector<Variant> variants{
            {"standard", false, TableLookup::Nearest, true, PreintegratedOptions::Buffer::Slice}};
        for (const TableLookup lk : {TableLookup::Nearest, TableLookup::Bilinear})
            for (const bool oc : {false, true})
                for (const auto buf :
                     {PreintegratedOptions::Buffer::Slice, PreintegratedOptions::Buffer::Image})
                    variants.push_back(
                        {std::string("PI-") + (lk == TableLookup::Nearest ? "NN" : "BL") + "-" +
                             (oc ? "OC" : "NC") + "-" +
                             (buf == PreintegratedOptions::Buffer::Slice ? "SB" : "IB"),
                         true, lk, oc, buf});

        std::vector<Row> rows;
        std::printf(
            "bench,backend,dataset,dims,transparent,variant,frames,mean_ms,median_ms,"
            "composite_median_ms,ratio_mean\n");
        for (const Dataset& ds : sets) {
            const double transparent = transparentFraction(ds.volume);
            // One renderer per variant (each keeps its own slice stacks and tables, so no
            // variant profits from another's cached opacity correction), frames interleaved
            // round robin so that a changing machine load hits every variant alike.
            ClassicRenderer classic(ds.volume);
            std::vector<std::unique_ptr<PreintegratedRenderer>> pre;
            for (std::size_t v = 1; v < variants.size(); ++v)
                pre.push_back(std::make_unique<PreintegratedRenderer>(ds.volume));
            std::vector<std::vector<double>> ms(variants.size()), comp(variants.size());
            std::vector<int64_t> samples(variants.size(), 0);
            for (int f = 0; f < a->frames; ++f) {
                View view;
                view.azimuth = 2.0 * f;
                view.width = view.height = a->size;
                for (std::size_t v = 0; v < variants.size(); ++v) {
                    const Variant& var = variants[v];
                    RenderOptions o = base;
                    o.preintegrated.lookup = var.lookup;
                    o.preintegrated.opacityCorrection = var.oc;
                    o.preintegrated.buffer = var.buffer;
                    RenderStats st;
                    Timer t;
                    if (var.pi)
                        pre[v - 1]->render(tf, view, o, &st);
                    else
                        classic.render(tf, view, o, &st);
                    if (f > 0) {  // the first frame builds stacks and tables
                        ms[v].push_back(t.ms());
                        comp[v].push_back(st.compositeMs);
                        samples[v] += st.samples;
                    }
                }
            }
            const double standardMean = mean(ms[0]);
            for (std::size_t v = 0; v < variants.size(); ++v) {
                Row r{ds.name,
                      dimsText(ds.volume.dims()),
                      variants[v].name,
                      mean(ms[v]),
                      median(ms[v]),
                      median(comp[v]),
                      standardMean > 0 ? mean(ms[v]) / standardMean : 0,
                      samples[v] / int64_t(ms[v].size())};
                std::printf("preintegrated,%s,%s,%s,%.3f,%s,%zu,%.3f,%.3f,%.3f,%.3f\n",
                            a->backend.c_str(), r.dataset.c_str(), r.dims.c_str(), transparent,
                            r.variant.c_str(), ms[v].size(), r.meanMs, r.medianMs, r.compositeMs,
                            r.ratio);
                rows.push_back(r);
            }
            std::fflush(stdout);
        }
        nlohmann::json jr = nlohmann::json::array();
        for (const Row& r : rows)
            jr.push_back({{"dataset", r.dataset},
                          {"dims", r.dims},
                          {"variant", r.variant},
                          {"mean_ms", r.meanMs},
                          {"median_ms", r.medianMs},
                          {"composite_median_ms", r.compositeMs},
                          {"ratio_mean", r.ratio},
                          {"samples_per_frame", r.samples}});
        double load[3] = {0, 0, 0};
        if (getloadavg(load, 3) < 1) load[0] = -1;
        nlohmann::json j = {{"bench", "preintegrated"},
                            {"backend", a->backend},
                            {"threads", resolveThreads(a->threads)},
                            {"size", a->size},
                            {"frames", a->frames - 1},
                            {"table_size", a->tableSize},
                            {"tf", "linear-ramp"},
                            {"load_average_1min", load[0]},
                            {"rows", jr},
                            {"peak_rss_mb", peakRssMb()}};
        writeJson(a->json, j);
        return 0;
    };
}

const BenchRegistration preintegratedBenchReg("preintegrated", addPreintegratedBench);

}  // namespace fsw::bench
