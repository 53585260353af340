// Renders the Marschner-Lobb volume through the installed library and checks the image, the
// version and that a library error is caught by its type across the library boundary.
#include <cstdio>
#include <cstring>
#include <fsw/fsw.hpp>

int main() {
    if (std::strcmp(fsw::libraryVersionString(), FSW_VERSION_STRING) != 0) {
        std::printf("consumer: headers %s, library %s\n", FSW_VERSION_STRING,
                    fsw::libraryVersionString());
        return 1;
    }
    const fsw::Volume vol = fsw::MarschnerLobbField::standard(41).sample();
    fsw::View view;
    view.width = view.height = 64;
    const fsw::Image img = fsw::render(vol, fsw::TransferFunction::preset("ml-iso"), view);
    double alpha = 0;
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x) alpha += img.at(x, y)[3];
    std::printf("consumer: %dx%d image, mean alpha %.4f\n", img.width(), img.height(),
                alpha / (img.width() * img.height()));
    try {
        fsw::RenderOptions bad;
        bad.fourier.step = -1;
        fsw::makeRenderer(vol, bad);
        return 1;
    } catch (const fsw::InputError& e) {
        std::printf("consumer: refused as expected: %s\n", e.what());
    }
    return alpha > 1.0 ? 0 : 1;
}
