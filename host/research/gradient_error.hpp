// The thesis's gradient-quality experiment (Fig. 6.12): an iso-surface of an analytic field
// rendered with shading by the Fourier-domain method (FD: derivative theorem) and by the
// spatial method with every Möller filter (analytic derivative kernels), each gradient at the
// surface compared with the field's analytic gradient. Shared by `fsw-bench gradient-error`
// and the tests.
//
// The surface: where a ray's accumulated opacity first reaches 0.5 under a thin opacity
// triangle iso +- 0.025 (the ml-iso preset at 0.5); both methods use the same frame
// (slices, zoom, positions), so they are compared at the same samples.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "render/fourier/fourier_renderer.hpp"
#include "fsw/generators.hpp"
#include "fsw/view.hpp"

namespace fsw::experiments {

struct GradientErrorOptions {
    double step = 0.05;  // ray sampling distance (voxels)
    double zoom = 10;    // intermediate pixels per voxel
    double iso = 0.5;
    std::optional<View> view;  // default: direction (1, 1, 1) at 256 x 256 (viewAlong)
    int threads = 0;
    std::vector<Filter> filters{kAllFilters.begin(), kAllFilters.end()};
};

struct GradientErrorRow {
    std::string method;  // filter CLI name or "fd"
    std::string label;   // thesis name or "FD Method"
    AngularError error;
    double frameMs = 0;
    // Angle per intermediate pixel (degrees, NaN where no surface), width x height.
    std::vector<float> degrees;
    int width = 0, height = 0;
};

// The rows: every filter of options.filters, then FD (last).
std::vector<GradientErrorRow> gradientError(const Field& field,
                                            const GradientErrorOptions& options = {});

}  // namespace fsw::experiments
