// Renders a volume that lives in the caller's memory, with every method, without copying it
// into an fsw::Volume: fill a buffer, wrap it in a VolumeView, render, write PNGs.
//   render_from_memory [OUTPUT_DIR]
#include <cmath>
#include <cstdio>
#include <fsw/fsw.hpp>
#include <string>
#include <vector>

int main(int argc, char** argv) {
    const std::string dir = argc > 1 ? argv[1] : ".";
    // A simulation's field, stored z fastest (as a Fortran array f(z, y, x) would be).
    const int64_t n = 48;
    std::vector<float> field(std::size_t(n * n * n));
    for (int64_t x = 0; x < n; ++x)
        for (int64_t y = 0; y < n; ++y)
            for (int64_t z = 0; z < n; ++z) {
                const double r = std::hypot(x - 24.0, y - 24.0, z - 24.0);
                field[std::size_t((x * n + y) * n + z)] = float(std::cos(r / 3.0) / (1 + r / 8));
            }
    try {
        // Strides in elements for x, y, z: no copy, whatever the order.
        const fsw::VolumeView volume(field.data(), fsw::ScalarType::Float32, {n, n, n},
                                     fsw::Strides{n * n, n, 1});
        const fsw::TransferFunction tf = fsw::TransferFunction::preset("ct-bone");
        fsw::View view;
        view.azimuth = 30;
        view.elevation = 20;
        view.width = view.height = 256;
        for (const char* name : {"fourier", "classic", "preintegrated", "spatial"}) {
            fsw::RenderOptions options;
            options.method = fsw::parseMethod(name);
            options.shading.enabled = true;
            std::unique_ptr<fsw::Renderer> renderer = fsw::makeRenderer(volume, options);
            fsw::RenderStats stats;
            const fsw::Image image = renderer->render(tf, view, &stats);
            const std::string path = dir + "/from_memory_" + name + ".png";
            fsw::writeImage(path, fsw::overBackground(image, {0, 0, 0}));
            std::printf("%-13s %6.1f ms  %8lld samples  -> %s\n", name, stats.totalMs,
                        static_cast<long long>(stats.samples), path.c_str());
            if (stats.samples == 0) return 1;  // nothing was rendered
        }
    } catch (const fsw::Error& e) {
        std::fprintf(stderr, "render_from_memory: %s\n", e.what());
        return 1;
    }
    return 0;
}
