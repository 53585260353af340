// The benchmark setups several fsw-bench subcommands share: the thesis's Fourier standard
// setup (Table 6.3: Marschner-Lobb extended 41x41x80, view direction (1,1,1), step 0.1,
// zoom 10, gradients and shading) and the classic renderer's brainsmall at 512x512 with the
// linear opacity ramp (Marschner-Lobb 41^3 where libvolpack1-dev's examples are missing).
#pragma once
#include <cstdio>
#include <filesystem>
#include <string>

#include "fsw/generators.hpp"
#include "fsw/math.hpp"
#include "fsw/render.hpp"
#include "fsw/volume_io.hpp"

namespace fsw::bench {

inline const char* kBrainsmallPath = "/usr/share/doc/libvolpack1-dev/examples/brainsmall.den";

// Opacity = normalized value, white.
inline TransferFunction linearRamp() {
    return TransferFunction({{0.0, 1, 1, 1, 0.0}, {1.0, 1, 1, 1, 1.0}});
}

struct BenchSetup {
    std::string name, description;
    Volume volume;
    TransferFunction tf;
    View view;
    RenderOptions options;
};

// The Fourier standard setup (step and zoom overridable, e.g. for a quick run).
inline BenchSetup fourierStandardSetup(int size = 512, double step = 0.1, double zoom = 10) {
    BenchSetup s;
    s.name = "ml-extended-41x41x80";
    char d[160];
    std::snprintf(d, sizeof d, "ML-extended 41x41x80, direction (1,1,1), step %g, zoom %g, shading",
                  step, zoom);
    s.description = d;
    s.volume = MarschnerLobbField::extended().sample();
    s.tf = TransferFunction::preset("ml-iso");
    s.view = viewAlong({1, 1, 1}, size, size);
    s.options.method = Method::Fourier;
    s.options.shading.enabled = true;
    s.options.fourier.step = step;
    s.options.fourier.zoom = zoom;
    return s;
}

// The classic renderer's setup: `path` (default brainsmall.den when installed, else
// Marschner-Lobb 41^3), linear ramp, azimuth 0 (callers turn it), no shading.
inline BenchSetup classicSetup(int size = 512, std::string path = {}) {
    if (path.empty() && std::filesystem::exists(kBrainsmallPath)) path = kBrainsmallPath;
    BenchSetup s;
    s.volume = path.empty() ? MarschnerLobbField::standard(41).sample() : readVolume(path);
    s.name = path.empty() ? "marschner-lobb-41" : std::filesystem::path(path).filename().string();
    const Dims& n = s.volume.dims();
    s.description = s.name + " " + std::to_string(n[0]) + "x" + std::to_string(n[1]) + "x" +
                    std::to_string(n[2]) + ", linear ramp, " + std::to_string(size) + "x" +
                    std::to_string(size);
    s.tf = linearRamp();
    s.view.width = s.view.height = size;
    s.options.method = Method::Classic;
    return s;
}

}  // namespace fsw::bench
