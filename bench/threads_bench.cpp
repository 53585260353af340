// fsw-bench threads: speed-up over the thread count (thesis Fig. 6.10) for the Fourier
// standard setup and the classic renderer (brainsmall at 512x512): one warm-up frame per
// thread count, then timed frames round robin over the thread counts (so a changing machine
// load hits every count alike); median ms/frame, speed-up against 1 thread, efficiency.
// Counts above the hardware threads show oversubscription; "effective" is how many distinct
// threads a parallel loop at that count really ran on (TBB caps its workers at the hardware
// threads unless told otherwise).
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "bench_common.hpp"
#include "commands.hpp"
#include "render/classic/classic_renderer.hpp"
#include "fsw/error.hpp"
#include "render/fourier/fourier_renderer.hpp"
#include "plot.hpp"
#include "standard_setup.hpp"
#include "util/parallel.hpp"
#include "util/timer.hpp"

namespace fsw::bench {

namespace {

// Distinct threads a parallelFor with `threads` runs its chunks on (chunks that sleep, so
// every thread the loop can have takes some).
int effectiveThreads(int threads) {
    std::mutex m;
    std::set<std::thread::id> ids;
    parallelFor(int64_t(threads) * 8, threads, 1, [&](int64_t c0, int64_t c1) {
        for (int64_t c = c0; c < c1; ++c) {
            std::this_thread::sleep_for(std::chrono::milliseconds(3));
            std::lock_guard<std::mutex> lock(m);
            ids.insert(std::this_thread::get_id());
        }
    });
    return int(ids.size());
}

struct Series {
    std::string renderer, setup;
    std::vector<std::vector<double>> ms;  // per thread count, the timed frames
    std::vector<double> warmMs;           // the warm-up frame per thread count
};

}  // namespace

BenchAction addThreadsBench(CLI::App& app) {
    struct Args {
        std::string json, csv, plot, classicVolume;
        int max = 0, frames = 3, classicFrames = 15, size = 512;
        double step = 0.1, zoom = 10;
    };
    auto a = std::make_shared<Args>();
    CLI::App* sub = app.add_subcommand(
        "threads",
        "Speed-up over threads (thesis Fig. 6.10): Fourier standard setup and classic renderer");
    sub->add_option("--max", a->max, "Thread counts 1..N (0 = the hardware threads)")
        ->capture_default_str();
    sub->add_option("--frames", a->frames, "Timed Fourier frames per thread count")
        ->capture_default_str();
    sub->add_option("--classic-frames", a->classicFrames, "Timed classic frames per thread count")
        ->capture_default_str();
    sub->add_option("--size", a->size, "Output width and height")->capture_default_str();
    sub->add_option("--step", a->step, "Fourier ray sampling distance (voxels)")
        ->capture_default_str();
    sub->add_option("--zoom", a->zoom, "Fourier zero-padding zoom")->capture_default_str();
    sub->add_option("--classic-volume", a->classicVolume,
                    "Classic renderer's volume (default: brainsmall.den, else Marschner-Lobb)");
    sub->add_option("--json", a->json, "Write the figures as JSON");
    sub->add_option("--csv", a->csv, "Write the table as CSV");
    sub->add_option("--plot", a->plot, "Write a PNG plot of the speed-up (python3-matplotlib)");
    return [a]() {
        const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
        const int maxThreads = a->max > 0 ? a->max : int(hw);
        if (a->frames < 1 || a->classicFrames < 1)
            throw InputError("--frames, --classic-frames: at least 1");
        const double loadStart = loadAverage();
        BenchSetup fs = fourierStandardSetup(a->size, a->step, a->zoom);
        BenchSetup cs = classicSetup(a->size, a->classicVolume);
        FourierRenderer fourier(fs.volume);
        ClassicRenderer classic(cs.volume);
        Series fser{"fourier", fs.description, {}, {}}, cser{"classic", cs.description, {}, {}};
        fser.ms.resize(std::size_t(maxThreads));
        cser.ms.resize(std::size_t(maxThreads));
        auto classicView = [&](int f) {
            View v = cs.view;
            v.azimuth = 2.0 * f;  // the classic bench's turn, the same views for every count
            return v;
        };
        std::vector<int> effective;
        // Warm-up: preprocessing and FFTW plans (per thread count) out of the timed frames.
        for (int t = 1; t <= maxThreads; ++t) {
            effective.push_back(effectiveThreads(t));
            RenderOptions o = fs.options;
            o.threads = t;
            Timer tf;
            fourier.render(fs.tf, fs.view, o);
            fser.warmMs.push_back(tf.ms());
            RenderOptions c = cs.options;
            c.threads = t;
            Timer tc;
            classic.render(cs.tf, classicView(0), c);
            cser.warmMs.push_back(tc.ms());
            std::fprintf(stderr, "threads bench: warm-up %d/%d done\n", t, maxThreads);
        }
        const int rounds = std::max(a->frames, a->classicFrames);
        for (int f = 0; f < rounds; ++f)
            for (int t = 1; t <= maxThreads; ++t) {
                if (f < a->frames) {
                    RenderOptions o = fs.options;
                    o.threads = t;
                    fourier.render(fs.tf, fs.view, o);
                    fser.ms[std::size_t(t - 1)].push_back(fourier.lastStages().frameMs);
                }
                if (f < a->classicFrames) {
                    RenderOptions c = cs.options;
                    c.threads = t;
                    Timer tc;
                    classic.render(cs.tf, classicView(1 + f), c);
                    cser.ms[std::size_t(t - 1)].push_back(tc.ms());
                }
            }
        const double loadEnd = loadAverage();

        std::ostringstream csv;
        csv << "renderer,threads,effective_threads,frames,median_ms,min_ms,speedup,efficiency\n";
        nlohmann::json jr = nlohmann::json::array();
        std::printf("# threads: %u hardware threads, load average %.2f at start, %.2f at end\n", hw,
                    loadStart, loadEnd);
        for (const Series* s : {&fser, &cser}) {
            std::printf("# %s: %s\n", s->renderer.c_str(), s->setup.c_str());
            const double base = median(s->ms[0]);
            for (int t = 1; t <= maxThreads; ++t) {
                const std::vector<double>& v = s->ms[std::size_t(t - 1)];
                const double med = median(v), mn = *std::min_element(v.begin(), v.end());
                const double speedup = med > 0 ? base / med : 0;
                char line[256];
                std::snprintf(line, sizeof line, "%s,%d,%d,%zu,%.3f,%.3f,%.3f,%.3f\n",
                              s->renderer.c_str(), t, effective[std::size_t(t - 1)], v.size(), med,
                              mn, speedup, speedup / t);
                csv << line;
                jr.push_back({{"renderer", s->renderer},
                              {"threads", t},
                              {"effective_threads", effective[std::size_t(t - 1)]},
                              {"frames_ms", v},
                              {"warmup_ms", s->warmMs[std::size_t(t - 1)]},
                              {"median_ms", med},
                              {"min_ms", mn},
                              {"speedup", speedup},
                              {"efficiency", speedup / t}});
            }
        }
        std::printf("%s", csv.str().c_str());
        if (!a->csv.empty()) {
            std::ofstream f(a->csv);
            if (!f) throw InputError("--csv: cannot write " + a->csv);
            f << csv.str();
            std::printf("wrote %s\n", a->csv.c_str());
        }
        nlohmann::json j = {{"bench", "threads"},
                            {"hardware_threads", hw},
                            {"max_threads", maxThreads},
                            {"fourier_setup", fser.setup},
                            {"classic_setup", cser.setup},
                            {"fourier_frames", a->frames},
                            {"classic_frames", a->classicFrames},
                            {"load_average_start", loadStart},
                            {"load_average_end", loadEnd},
                            {"rows", jr},
                            {"peak_rss_mb", peakRssMb()}};
        writeJson(a->json, j);
        char title[200];
        std::snprintf(title, sizeof title,
                      "Speed-up over threads (%u hardware threads, load %.1f-%.1f)", hw, loadStart,
                      loadEnd);
        plotPng(a->plot, csv.str(), R"PY(rows = list(csv.DictReader(open(sys.argv[1])))
fig, ax = plt.subplots(figsize=(6.5, 4.5))
threads = sorted({int(r["threads"]) for r in rows})
ax.plot(threads, threads, "k--", linewidth=1, label="ideal")
labels = {"fourier": "Fourier (standard setup)", "classic": "classic (" + sys.argv[5] + ")"}
for name in ("fourier", "classic"):
    rs = [r for r in rows if r["renderer"] == name]
    ax.plot([int(r["threads"]) for r in rs], [float(r["speedup"]) for r in rs], marker="o",
            label=labels[name])
hw = int(sys.argv[4])
if hw < max(threads):
    ax.axvline(hw + 0.5, color="grey", linewidth=0.8)
    ax.text(hw + 0.6, 0.97, "oversubscribed", color="grey", fontsize=8, va="top",
            transform=ax.get_xaxis_transform())
ax.set_xlabel("threads")
ax.set_ylabel("speed-up (median frame, 1 thread = 1)")
ax.set_xticks(threads)
ax.set_title(sys.argv[3], fontsize=10)
ax.grid(alpha=0.3)
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=120))PY",
                {title, std::to_string(hw), cs.name});
        return 0;
    };
}

const BenchRegistration threadsBenchReg("threads", addThreadsBench);

}  // namespace fsw::bench
