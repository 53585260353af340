// Gradient angular error at an iso-surface: FD against the spatial filters.
#include "research/gradient_error.hpp"

#include "fsw/math.hpp"
#include "util/timer.hpp"

namespace fsw::experiments {

std::vector<GradientErrorRow> gradientError(const Field& field,
                                            const GradientErrorOptions& options) {
    const View view = options.view ? *options.view : viewAlong({1, 1, 1}, 256, 256);
    // A thin opacity triangle around the iso value (the ml-iso preset at 0.5): hits lie on the
    // iso-surface, not on the faces of the volume where a solid would be cut.
    const double v = options.iso, w = 0.025;
    const TransferFunction tf({{0.0, 0.9, 0.85, 0.7, 0.0},
                               {v - w, 0.9, 0.85, 0.7, 0.0},
                               {v, 0.9, 0.85, 0.7, 1.0},
                               {v + w, 0.9, 0.85, 0.7, 0.0},
                               {1.0, 0.9, 0.85, 0.7, 0.0}});
    RenderOptions o;
    o.shading.enabled = true;
    o.ertThreshold = 1.0;  // every ray reaches its surface crossing
    o.threads = options.threads;
    o.fourier.step = options.step;
    o.fourier.zoom = options.zoom;
    FourierRenderer renderer(field.sample());
    renderer.recordSurfaceHits(0.5);
    std::vector<GradientErrorRow> rows;
    auto run = [&](const std::string& method, const std::string& label) {
        Timer t;
        renderer.render(tf, view, o);
        GradientErrorRow row;
        row.frameMs = t.ms();
        row.method = method;
        row.label = label;
        row.error = renderer.gradientError(field);
        row.degrees = renderer.surfaceAngles(field);
        row.width = renderer.intermediate().width();
        row.height = renderer.intermediate().height();
        rows.push_back(std::move(row));
    };
    o.method = Method::Spatial;
    for (Filter f : options.filters) {
        o.fourier.filter = f;
        run(filterName(f), filterDisplayName(f));
    }
    o.method = Method::Fourier;
    run("fd", "FD Method");
    return rows;
}

}  // namespace fsw::experiments
