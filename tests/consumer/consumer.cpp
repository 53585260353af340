// Renders the Marschner-Lobb volume through the installed library and checks the image.
#include <cstdio>
#include <fsw/classic_renderer.hpp>
#include <fsw/generators.hpp>

int main() {
    const fsw::Volume vol = fsw::MarschnerLobbField::standard(41).sample();
    fsw::View view;
    view.width = view.height = 64;
    const fsw::Image img =
        fsw::render(vol, fsw::TransferFunction::preset("ml-iso"), view, fsw::RenderOptions{});
    double alpha = 0;
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x) alpha += img.at(x, y)[3];
    std::printf("consumer: %dx%d image, mean alpha %.4f\n", img.width(), img.height(),
                alpha / (img.width() * img.height()));
    return alpha > 1.0 ? 0 : 1;
}
