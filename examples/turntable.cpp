// A turntable: one renderer kept across 36 frames (its preprocessing done once), rendering
// into one reused image; writes every ninth frame and prints the mean frame time.
//   turntable [VOLUME_FILE] [OUTPUT_DIR]   (default: the built-in Marschner-Lobb volume)
#include <cstdio>
#include <fsw/fsw.hpp>
#include <string>

int main(int argc, char** argv) {
    const std::string dir = argc > 2 ? argv[2] : ".";
    try {
        const fsw::Volume volume = argc > 1 && std::string(argv[1]) != "-"
                                       ? fsw::readVolume(argv[1])
                                       : fsw::MarschnerLobbField::standard(41).sample();
        fsw::RenderOptions options;
        options.method = fsw::Method::Classic;  // the interactive method
        options.shading.enabled = true;
        std::unique_ptr<fsw::Renderer> renderer = fsw::makeRenderer(volume, options);
        const fsw::TransferFunction tf = fsw::TransferFunction::preset("iso-solid");
        fsw::View view;
        view.width = view.height = 256;
        view.elevation = 15;
        fsw::Image frame;  // reused: no allocation per frame
        double totalMs = 0;
        for (int i = 0; i < 36; ++i) {
            view.azimuth = i * 10.0;
            fsw::RenderStats stats;
            renderer->render(tf, view, frame, &stats);
            totalMs += stats.totalMs;
            if (i % 9 == 0)
                fsw::writeImage(dir + "/turntable_" + std::to_string(i) + ".png", frame);
        }
        std::printf("turntable: 36 frames of %dx%d, %.2f ms per frame (fsw %s)\n", view.width,
                    view.height, totalMs / 36, fsw::libraryVersionString());
    } catch (const fsw::Error& e) {
        std::fprintf(stderr, "turntable: %s\n", e.what());
        return 1;
    }
    return 0;
}
