// fsw-bench zoom-error and shift-error: the thesis's slice-resampling quality figures (Figs.
// 6.6 and 6.9) on the z = 0 slice of ML extended, every Möller filter vs the Fourier method
// (host/filters/experiments.hpp). CSV on stdout, --json FILE, --plot FILE.png (matplotlib).
#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "research/experiments.hpp"
#include "fsw/error.hpp"
#include "plot.hpp"

namespace fsw::bench {

namespace {

using experiments::ErrorTable;

Boundary parseBoundary(const std::string& s) {
    if (s == "zero") return Boundary::Zero;
    if (s == "clamp") return Boundary::Clamp;
    throw InputError("--boundary: '" + s + "' (expected zero or clamp)");
}

void printCsv(const ErrorTable& t) {
    std::printf("%s,image_length", t.parameter.c_str());
    for (const auto& m : t.methods) std::printf(",%s", m.c_str());
    std::printf("\n");
    for (std::size_t r = 0; r < t.rms.size(); ++r) {
        std::printf("%g,%lld", t.parameters[r], (long long)t.lengths[r]);
        for (double v : t.rms[r]) std::printf(",%.6e", v);
        std::printf("\n");
    }
}

// Rows where the Fourier method is not the lowest (ties within 1e-12 count as lowest).
int fdNotLowest(const ErrorTable& t) {
    int bad = 0;
    for (const auto& row : t.rms)
        for (std::size_t m = 0; m + 1 < row.size(); ++m)
            if (row[t.fdIndex()] > row[m] + 1e-12) {
                ++bad;
                break;
            }
    return bad;
}

void writeJsonFile(const std::string& path, const ErrorTable& t, const nlohmann::json& settings) {
    if (path.empty()) return;
    nlohmann::json j;
    j["experiment"] = t.experiment;
    j["settings"] = settings;
    j["methods"] = t.methods;
    j["labels"] = t.labels;
    j["rows"] = nlohmann::json::array();
    for (std::size_t r = 0; r < t.rms.size(); ++r) {
        nlohmann::json row;
        row[t.parameter] = t.parameters[r];
        row["image_length"] = t.lengths[r];
        for (std::size_t m = 0; m < t.methods.size(); ++m) row["rms"][t.methods[m]] = t.rms[r][m];
        j["rows"].push_back(row);
    }
    j["rows_where_fd_is_not_lowest"] = fdNotLowest(t);
    std::ofstream f(path);
    if (!f) throw InputError("--json: cannot write " + path);
    f << j.dump(2) << "\n";
    std::fprintf(stderr, "wrote %s\n", path.c_str());
}

// Draws the table with python3-matplotlib (x: image length for zoom, shift for shift);
// skips with a note on stderr when matplotlib is missing.
void plot(const std::string& png, const ErrorTable& t, const std::string& title) {
    if (png.empty()) return;
    std::ostringstream f;
    const bool zoom = t.parameter == "zoom";
    f << (zoom ? "Image Length" : "Samples Shifted");
    for (const auto& l : t.labels) f << "," << l;
    f << "\n";
    for (std::size_t r = 0; r < t.rms.size(); ++r) {
        f << (zoom ? double(t.lengths[r]) : t.parameters[r]);
        for (double v : t.rms[r]) f << "," << v;
        f << "\n";
    }
    plotPng(png, f.str(), R"(rows = list(csv.reader(open(sys.argv[1])))
head, data = rows[0], [[float(v) for v in r] for r in rows[1:]]
x = [r[0] for r in data]
fig, ax = plt.subplots(figsize=(7, 4.5))
for c in range(1, len(head)):
    ax.plot(x, [r[c] for r in data], marker="o", markersize=3, label=head[c],
            linewidth=2.5 if head[c].startswith("FD") else 1.2)
ax.set_xlabel(head[0])
ax.set_ylabel("RMS")
ax.set_title(sys.argv[3])
ax.grid(alpha=0.3)
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=120))",
            {title});
}

// Runs an experiment; its argument errors (a frame that leaves no samples, too few steps)
// become InputError (exit code 2).
template <typename F>
ErrorTable run(F&& experiment) {
    try {
        return experiment();
    } catch (const std::invalid_argument& e) {
        throw InputError(e.what());
    }
}

}  // namespace

BenchAction addZoomErrorBench(CLI::App& app) {
    struct Args {
        std::string json, plot, boundary = "zero", frameUnit = "fine";
        int frame = 15;
    };
    auto a = std::make_shared<Args>();
    CLI::App* sub = app.add_subcommand(
        "zoom-error",
        "Thesis Fig. 6.6: RMS of zooming the ML-extended z = 0 slice by 2..10, filters vs FD");
    sub->add_option("--json", a->json, "Write the figures as JSON");
    sub->add_option("--plot", a->plot, "Write a PNG plot (python3-matplotlib)");
    sub->add_option("--frame", a->frame, "Frame excluded from the RMS")->capture_default_str();
    sub->add_option("--frame-unit", a->frameUnit,
                    "fine (zoomed samples, the thesis) or original (slice samples)")
        ->capture_default_str();
    sub->add_option("--boundary", a->boundary, "Filters outside the slice: zero or clamp")
        ->capture_default_str();
    return [a]() {
        experiments::ZoomErrorOptions o;
        o.frame = a->frame;
        o.boundary = parseBoundary(a->boundary);
        if (a->frameUnit == "fine")
            o.frameUnit = experiments::FrameUnit::Fine;
        else if (a->frameUnit == "original")
            o.frameUnit = experiments::FrameUnit::Original;
        else
            throw InputError("--frame-unit: '" + a->frameUnit + "' (expected fine or original)");
        const ErrorTable t = run([&] { return experiments::zoomError(o); });
        printCsv(t);
        writeJsonFile(a->json, t,
                      {{"slice", "ML extended 41x41, z = 0 (voxel k = 20)"},
                       {"frame", a->frame},
                       {"frame_unit", a->frameUnit},
                       {"boundary", a->boundary},
                       {"rms", "over the samples inside the frame"}});
        plot(a->plot, t,
             "Zoom of the ML-extended z = 0 slice (frame " + std::to_string(a->frame) + " " +
                 a->frameUnit + ", " + a->boundary + " boundary)");
        return 0;
    };
}

BenchAction addShiftErrorBench(CLI::App& app) {
    struct Args {
        std::string json, plot, boundary = "zero";
        int frame = 7, steps = 21;
    };
    auto a = std::make_shared<Args>();
    CLI::App* sub = app.add_subcommand(
        "shift-error",
        "Thesis Fig. 6.9: RMS of sub-sample shifts of the ML-extended z = 0 slice, filters vs FD");
    sub->add_option("--json", a->json, "Write the figures as JSON");
    sub->add_option("--plot", a->plot, "Write a PNG plot (python3-matplotlib)");
    sub->add_option("--steps", a->steps, "Shifts i / (steps - 1) in x and y, i < steps")
        ->capture_default_str();
    sub->add_option("--frame", a->frame, "Frame (samples) excluded from the RMS")
        ->capture_default_str();
    sub->add_option("--boundary", a->boundary, "Filters outside the slice: zero or clamp")
        ->capture_default_str();
    return [a]() {
        experiments::ShiftErrorOptions o;
        o.steps = a->steps;
        o.frame = a->frame;
        o.boundary = parseBoundary(a->boundary);
        const ErrorTable t = run([&] { return experiments::shiftError(o); });
        printCsv(t);
        writeJsonFile(a->json, t,
                      {{"slice", "ML extended 41x41, z = 0 (voxel k = 20)"},
                       {"frame", a->frame},
                       {"boundary", a->boundary},
                       {"shift", "in x and in y, samples"},
                       {"rms", "over the samples inside the frame"}});
        plot(a->plot, t,
             "Shift of the ML-extended z = 0 slice (frame " + std::to_string(a->frame) + ", " +
                 a->boundary + " boundary)");
        return 0;
    };
}

const BenchRegistration zoomErrorBenchReg("zoom-error", addZoomErrorBench);
const BenchRegistration shiftErrorBenchReg("shift-error", addShiftErrorBench);

}  // namespace fsw::bench
