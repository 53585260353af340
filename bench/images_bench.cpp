// fsw-bench images: Marschner-Lobb, Marschner-Lobb extended and a real volume rendered by
// every method next to the reference, as one labelled montage PNG (plus each image). The
// analytic fields' reference is the brute-force ray caster on the analytic function; a real
// volume has no analytic truth, so its reference is the Fourier method in double precision
// at a four times finer step (band-limited interpolation of the samples) — a yardstick for
// the others, not for FD itself. The rmse of each image against its row's reference is in
// the caption, CSV and JSON.
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <sstream>

#include "bench_common.hpp"
#include "commands.hpp"
#include "render/classic/classic_renderer.hpp"
#include "render/fourier/fourier_renderer.hpp"
#include "fsw/image.hpp"
#include "render/preintegrated/preintegrated_renderer.hpp"
#include "fsw/reference_raycaster.hpp"
#include "montage.hpp"
#include "standard_setup.hpp"

namespace fsw::bench {

BenchAction addImagesBench(CLI::App& app) {
    struct Args {
        int size = 256, threads = 0;
        double step = 0.25;
        std::string out = "out/images", volume = kBrainsmallPath, json;
        double iso = 0.3;
    };
    auto a = std::make_shared<Args>();
    CLI::App* sub = app.add_subcommand(
        "images",
        "ML, ML-extended and a real volume by every method next to the reference: montage");
    sub->add_option("--out", a->out, "Directory for the images and montage.png")
        ->capture_default_str();
    sub->add_option("--volume", a->volume, "The real volume (any format fsw reads)")
        ->capture_default_str();
    sub->add_option("--iso", a->iso, "Iso value for the real volume (normalized)")
        ->capture_default_str();
    sub->add_option("--size", a->size, "Image width and height")->capture_default_str();
    sub->add_option("--step", a->step, "Fourier and spatial ray sampling distance")
        ->capture_default_str();
    sub->add_option("--threads", a->threads, "Threads (0 = all)")->capture_default_str();
    sub->add_option("--json", a->json, "Write the figures as JSON");
    return [a]() {
        if (!std::filesystem::exists(a->volume))
            throw InputError("--volume: " + a->volume + ": no such file");
        std::filesystem::create_directories(a->out);
        struct Method {
            std::string name, title;
            std::function<void(RenderOptions&)> set;
        };
        const std::vector<Method> methods = {
            {"classic", "classic", [](RenderOptions& o) { o.method = fsw::Method::Classic; }},
            {"preintegrated", "pre-integrated",
             [](RenderOptions& o) { o.method = fsw::Method::Preintegrated; }},
            {"fourier", "Fourier (FD)", [](RenderOptions& o) { o.method = fsw::Method::Fourier; }},
            {"spatial-do-c1-3ef", "spatial DO C1 3EF",
             [](RenderOptions& o) {
                 o.method = fsw::Method::Spatial;
                 o.fourier.filter = Filter::DoC1_3EF;
             }},
            {"spatial-do-c3-4ef", "spatial DO C3 4EF",
             [](RenderOptions& o) {
                 o.method = fsw::Method::Spatial;
                 o.fourier.filter = Filter::DoC3_4EF;
             }},
        };
        struct Row {
            std::string name, label;
            Volume volume;
            std::unique_ptr<Field> field;  // null: no analytic reference
            TransferFunction tf;
        };
        std::vector<Row> rows;
        rows.push_back({"ml", "Marschner-Lobb 41^3", MarschnerLobbField::standard(41).sample(),
                        std::make_unique<MarschnerLobbField>(MarschnerLobbField::standard(41)),
                        TransferFunction::preset("ml-iso")});
        rows.push_back({"ml-extended", "ML extended 41x41x80",
                        MarschnerLobbField::extended().sample(),
                        std::make_unique<MarschnerLobbField>(MarschnerLobbField::extended()),
                        TransferFunction::preset("ml-iso")});
        {
            Volume v = readVolume(a->volume);
            const std::string name = std::filesystem::path(a->volume).stem().string();
            rows.push_back({name, name, std::move(v), nullptr, TransferFunction::isoSolid(a->iso)});
        }
        View view;
        view.azimuth = 35;
        view.elevation = 25;
        view.width = view.height = a->size;
        RenderOptions base;
        base.shading.enabled = true;
        base.threads = a->threads;
        base.fourier.step = a->step;
        std::vector<std::string> columns{"reference"};
        for (const Method& m : methods) columns.push_back(m.title);
        std::vector<std::vector<MontageCell>> cells;
        std::vector<std::string> rowLabels;
        nlohmann::json j = {
            {"bench", "images"}, {"size", a->size}, {"rows", nlohmann::json::array()}};
        std::printf("bench,volume,method,rmse_vs_reference,ms\n");
        for (const Row& row : rows) {
            rowLabels.push_back(row.label);
            cells.emplace_back();
            Image ref;
            std::string refCaption;
            if (row.field) {
                ReferenceOptions ro;
                ro.step = 0.02;
                ro.shading = base.shading;
                ro.threads = a->threads;
                ref = renderReference(*row.field, row.tf, view, ro);
                refCaption = "analytic, step 0.02";
            } else {
                RenderOptions o = base;
                o.method = fsw::Method::Fourier;
                o.fourier.doublePrecision = true;
                o.fourier.step = a->step / 4;
                FourierRenderer r(row.volume);
                ref = r.render(row.tf, view, o);
                refCaption = "FD double, step " + std::to_string(a->step / 4).substr(0, 6);
            }
            const std::string refPath = a->out + "/" + row.name + "-reference.png";
            writeImage(refPath, overBackground(ref, {0, 0, 0}));
            cells.back().push_back({refPath, refCaption});
            ClassicRenderer classic(row.volume);
            PreintegratedRenderer pre(row.volume);
            FourierRenderer fourier(row.volume);
            for (const Method& m : methods) {
                RenderOptions o = base;
                m.set(o);
                RenderStats st;
                const Image im =
                    o.method == fsw::Method::Classic         ? classic.render(row.tf, view, o, &st)
                    : o.method == fsw::Method::Preintegrated ? pre.render(row.tf, view, o, &st)
                                                             : fourier.render(row.tf, view, o, &st);
                const double rmse = compareImages(im, ref).rmse;
                const std::string path = a->out + "/" + row.name + "-" + m.name + ".png";
                writeImage(path, overBackground(im, {0, 0, 0}));
                char cap[64];
                std::snprintf(cap, sizeof cap, "rmse %.4f", rmse);
                cells.back().push_back({path, cap});
                std::printf("images,%s,%s,%.5f,%.1f\n", row.name.c_str(), m.name.c_str(), rmse,
                            st.totalMs);
                j["rows"].push_back({{"volume", row.name},
                                     {"method", m.name},
                                     {"rmse_vs_reference", rmse},
                                     {"reference", refCaption},
                                     {"ms", st.totalMs}});
            }
        }
        writeMontage(
            a->out + "/montage.png",
            "Every method next to the reference (shading; rmse against the row's reference)",
            rowLabels, columns, cells);
        writeJson(a->json, j);
        return 0;
    };
}

const BenchRegistration imagesBenchReg("images", addImagesBench);

}  // namespace fsw::bench
