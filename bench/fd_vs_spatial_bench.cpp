// fsw-bench fd-vs-spatial: thesis Table 6.4. Frame time of the Fourier-domain pipeline (FD)
// against its spatial-domain twin (--method spatial) with filters of extent 2, 4 and 6 on
// the thesis standard setup (ML extended 41x41x80, direction (1,1,1), step 0.1, zoom 10,
// shading), same frame geometry and row pruning; median of --frames frames after one warm-up
// frame. Figure of merit: FD / DO C3 4EF (the thesis's goal: <= 0.5).
#include <cstdio>
#include <memory>
#include <sstream>

#include "bench_common.hpp"
#include "commands.hpp"
#include "render/fourier/fourier_renderer.hpp"
#include "plot.hpp"
#include "standard_setup.hpp"
#include "util/parallel.hpp"
#include "util/timer.hpp"

namespace fsw::bench {

BenchAction addFdVsSpatialBench(CLI::App& app) {
    struct Args {
        int frames = 3, threads = 0, size = 512;
        double step = 0.1, zoom = 10;
        std::string json, plot;
    };
    auto a = std::make_shared<Args>();
    CLI::App* sub = app.add_subcommand(
        "fd-vs-spatial", "Thesis Table 6.4: frame time of FD vs spatial filters of extent 2, 4, 6");
    sub->add_option("--frames", a->frames, "Timed frames per method (median)")
        ->capture_default_str();
    sub->add_option("--threads", a->threads, "Threads (0 = all)")->capture_default_str();
    sub->add_option("--step", a->step, "Ray sampling distance")->capture_default_str();
    sub->add_option("--zoom", a->zoom, "Zoom")->capture_default_str();
    sub->add_option("--size", a->size, "Output width and height")->capture_default_str();
    sub->add_option("--json", a->json, "Write the figures as JSON");
    sub->add_option("--plot", a->plot, "Write a PNG bar chart (python3-matplotlib)");
    return [a]() {
        if (a->frames < 1) throw InputError("--frames: expected at least 1");
        BenchSetup s = fourierStandardSetup(a->size, a->step, a->zoom);
        s.options.threads = a->threads;
        FourierRenderer r(s.volume);
        struct Row {
            std::string method, label;
            int extent;
            double ms, sliceMs, compositeMs;
            int64_t samples;
        };
        std::vector<Row> rows;
        auto time = [&](const RenderOptions& o, const std::string& method, const std::string& label,
                        int extent) {
            r.render(s.tf, s.view, o);  // warm-up: preprocessing, plans, buffers
            std::vector<double> ms, slices, comp;
            RenderStats st;
            for (int f = 0; f < a->frames; ++f) {
                Timer t;
                r.render(s.tf, s.view, o, &st);
                ms.push_back(t.ms());
                slices.push_back(r.lastStages().slicesWallMs);
                comp.push_back(r.lastStages().compositeMs);
            }
            rows.push_back(
                {method, label, extent, median(ms), median(slices), median(comp), st.samples});
        };
        RenderOptions o = s.options;
        time(o, "fd", "FD Method", 0);
        o.method = Method::Spatial;
        for (Filter f : kAllFilters) {
            o.fourier.filter = f;
            time(o, filterName(f), filterDisplayName(f, true), filterSupport(f));
        }
        double c3 = 0;
        for (const Row& row : rows)
            if (row.method == filterName(Filter::DoC3_4EF)) c3 = row.ms;
        const double ratio = rows[0].ms / c3;
        std::ostringstream csv;
        csv << "bench,method,label,extent,frame_ms,slices_wall_ms,composite_ms,samples,fd_over_"
               "this\n";
        nlohmann::json j = {{"bench", "fd-vs-spatial"},
                            {"setup", s.description},
                            {"threads", resolveThreads(a->threads)},
                            {"frames", a->frames},
                            {"rows", nlohmann::json::array()}};
        for (const Row& row : rows) {
            char line[256];
            std::snprintf(line, sizeof line, "fd-vs-spatial,%s,%s,%d,%.1f,%.1f,%.1f,%lld,%.3f\n",
                          row.method.c_str(), row.label.c_str(), row.extent, row.ms, row.sliceMs,
                          row.compositeMs, (long long)row.samples, rows[0].ms / row.ms);
            csv << line;
            j["rows"].push_back({{"method", row.method},
                                 {"label", row.label},
                                 {"extent", row.extent},
                                 {"frame_ms", row.ms},
                                 {"slices_wall_ms", row.sliceMs},
                                 {"composite_ms", row.compositeMs},
                                 {"samples", row.samples}});
        }
        j["fd_over_do_c3_4ef"] = ratio;
        j["goal_fd_over_do_c3_4ef"] = 0.5;
        j["goal_met"] = ratio <= 0.5;
        j["peak_rss_mb"] = peakRssMb();
        std::fputs(csv.str().c_str(), stdout);
        std::printf("fd / do-c3-4ef = %.3f (goal <= 0.5: %s)\n", ratio,
                    ratio <= 0.5 ? "met" : "NOT met");
        writeJson(a->json, j);
        plotPng(a->plot, csv.str(), R"PY(rows = list(csv.DictReader(open(sys.argv[1])))
fig, ax = plt.subplots(figsize=(7, 4))
x = range(len(rows))
ax.bar(x, [float(r["frame_ms"]) for r in rows],
       color=["tab:red" if r["method"] == "fd" else "tab:blue" for r in rows])
ax.set_xticks(list(x))
ax.set_xticklabels([r["label"] + ("" if r["method"] == "fd" else " (" + r["extent"] + ")")
                    for r in rows], rotation=35, ha="right", fontsize=8)
ax.set_ylabel("ms / frame")
ax.set_title(sys.argv[3], fontsize=9)
ax.grid(True, axis="y", alpha=0.3)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=120))PY",
                {"FD vs spatial filters (extent), " + s.description});
        return 0;
    };
}

const BenchRegistration fdVsSpatialBenchReg("fd-vs-spatial", addFdVsSpatialBench);

}  // namespace fsw::bench
