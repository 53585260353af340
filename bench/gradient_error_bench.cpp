// fsw-bench gradient-error: thesis Fig. 6.12. Marschner-Lobb and Marschner-Lobb extended
// rendered (step 0.05, zoom 10, iso 0.5, view direction (1,1,1)) by the Fourier method and
// by the spatial method with every Möller filter; the angular error of the estimated against
// the analytic gradient at the surface: mean, 95th percentile, and an error image per method
// (intermediate-image pixels; grey 255 = 20 degrees or more; dark blue: no surface). CSV on stdout,
// --json, --plot,
// --images DIR (the error images and their montage).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include "bench_common.hpp"
#include "commands.hpp"
#include "research/gradient_error.hpp"
#include "fsw/image.hpp"
#include "montage.hpp"
#include "plot.hpp"

namespace fsw::bench {

namespace {

// Grey = angle / 20 degrees (clamped), dark blue where no ray reached the surface.
Image errorImage(const experiments::GradientErrorRow& r) {
    Image im(r.width, r.height);
    for (int y = 0; y < r.height; ++y)
        for (int x = 0; x < r.width; ++x) {
            const float a = r.degrees[std::size_t(y) * std::size_t(r.width) + std::size_t(x)];
            float* p = im.at(x, y);  // the intermediate image's layout
            if (std::isnan(a)) {
                p[0] = 0.05f, p[1] = 0.05f, p[2] = 0.25f;
            } else {
                const float g = std::min(1.0f, a / 20.0f);
                p[0] = p[1] = p[2] = g;
            }
            p[3] = 1;
        }
    return im;
}

void plotErrors(const std::string& png, const std::string& csv) {
    plotPng(png, csv, R"PY(rows = list(csv.DictReader(open(sys.argv[1])))
fields = list(dict.fromkeys(r["field"] for r in rows))
fig, axes = plt.subplots(1, len(fields), figsize=(5.5 * len(fields), 4), squeeze=False)
for ax, field in zip(axes[0], fields):
    rs = [r for r in rows if r["field"] == field]
    x = range(len(rs))
    ax.bar([i - 0.2 for i in x], [float(r["mean_deg"]) for r in rs], 0.4, label="mean")
    ax.bar([i + 0.2 for i in x], [float(r["p95_deg"]) for r in rs], 0.4, label="95th percentile")
    ax.set_xticks(list(x))
    ax.set_xticklabels([r["label"] for r in rs], rotation=40, ha="right", fontsize=8)
    ax.set_ylabel("angular error at the surface (degrees)")
    ax.set_title(field)
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(fontsize=8)
fig.suptitle(sys.argv[3], fontsize=10)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=120))PY",
            {"Gradient error at the iso-surface, FD vs spatial filters (thesis Fig. 6.12)"});
}

}  // namespace

BenchAction addGradientErrorBench(CLI::App& app) {
    struct Args {
        double step = 0.05, zoom = 10, iso = 0.5;
        int threads = 0;
        std::string json, plot, images, fields = "ml,ml-extended";
    };
    auto a = std::make_shared<Args>();
    CLI::App* sub = app.add_subcommand(
        "gradient-error",
        "Thesis Fig. 6.12: angular gradient error at the ML iso-surface, FD vs every filter");
    sub->add_option("--step", a->step, "Ray sampling distance (voxels)")->capture_default_str();
    sub->add_option("--zoom", a->zoom, "Zoom (intermediate pixels per voxel)")
        ->capture_default_str();
    sub->add_option("--iso", a->iso, "Iso value")->capture_default_str();
    sub->add_option("--fields", a->fields, "Comma list of ml, ml-extended")->capture_default_str();
    sub->add_option("--threads", a->threads, "Threads (0 = all)")->capture_default_str();
    sub->add_option("--json", a->json, "Write the figures as JSON");
    sub->add_option("--plot", a->plot, "Write a PNG bar chart (python3-matplotlib)");
    sub->add_option("--images", a->images, "Write the error images and their montage here");
    return [a]() {
        std::vector<std::string> fields;
        {
            std::stringstream ss(a->fields);
            for (std::string f; std::getline(ss, f, ',');) {
                if (f != "ml" && f != "ml-extended")
                    throw InputError("--fields: '" + f + "' (expected ml or ml-extended)");
                fields.push_back(f);
            }
        }
        if (!a->images.empty()) std::filesystem::create_directories(a->images);
        experiments::GradientErrorOptions o;
        o.step = a->step;
        o.zoom = a->zoom;
        o.iso = a->iso;
        o.threads = a->threads;
        std::ostringstream csv;
        csv << "bench,field,method,label,mean_deg,p95_deg,max_deg,count,frame_ms\n";
        nlohmann::json j = {{"bench", "gradient-error"},
                            {"step", a->step},
                            {"zoom", a->zoom},
                            {"iso", a->iso},
                            {"view", "direction (1,1,1), 256x256"},
                            {"rows", nlohmann::json::array()}};
        std::vector<std::vector<MontageCell>> cells;
        std::vector<std::string> columns;
        for (const std::string& field : fields) {
            const MarschnerLobbField ml =
                field == "ml" ? MarschnerLobbField::standard(41) : MarschnerLobbField::extended();
            const auto rows = experiments::gradientError(ml, o);
            cells.emplace_back();
            columns.clear();
            for (const auto& r : rows) {
                char line[256];
                std::snprintf(line, sizeof line,
                              "gradient-error,%s,%s,%s,%.3f,%.3f,%.3f,%lld,%.1f\n", field.c_str(),
                              r.method.c_str(), r.label.c_str(), r.error.mean, r.error.p95,
                              r.error.max, (long long)r.error.count, r.frameMs);
                csv << line;
                j["rows"].push_back({{"field", field},
                                     {"method", r.method},
                                     {"label", r.label},
                                     {"mean_deg", r.error.mean},
                                     {"p95_deg", r.error.p95},
                                     {"max_deg", r.error.max},
                                     {"count", r.error.count},
                                     {"frame_ms", r.frameMs}});
                columns.push_back(r.label);
                if (!a->images.empty()) {
                    const std::string path =
                        a->images + "/gradient-error-" + field + "-" + r.method + ".png";
                    writeImage(path, errorImage(r));
                    char cap[96];
                    std::snprintf(cap, sizeof cap, "mean %.1f, p95 %.1f deg", r.error.mean,
                                  r.error.p95);
                    cells.back().push_back({path, cap});
                }
            }
            const double fd = rows.back().error.mean;
            double best = 1e300;
            for (std::size_t q = 0; q + 1 < rows.size(); ++q)
                best = std::min(best, rows[q].error.mean);
            j["fd_lowest_mean_" + field] = fd < best;
        }
        std::fputs(csv.str().c_str(), stdout);
        writeJson(a->json, j);
        plotErrors(a->plot, csv.str());
        if (!a->images.empty())
            writeMontage(a->images + "/gradient-error-montage.png",
                         "Angular gradient error (grey 255 = 20 degrees; blue: no surface)", fields,
                         columns, cells);
        return 0;
    };
}

const BenchRegistration gradientErrorBenchReg("gradient-error", addGradientErrorBench);

}  // namespace fsw::bench
