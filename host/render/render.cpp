// One-call rendering entry point and option parsing.
#include "fsw/render.hpp"

#include "fsw/error.hpp"

namespace fsw {

Method parseMethod(const std::string& name) {
    if (name == "classic") return Method::Classic;
    if (name == "fourier") return Method::Fourier;
    if (name == "preintegrated") return Method::Preintegrated;
    if (name == "spatial") return Method::Spatial;
    throw InputError("method: unknown method '" + name +
                     "' (expected fourier, classic, preintegrated or spatial)");
}

const char* methodName(Method m) {
    switch (m) {
        case Method::Classic:
            return "classic";
        case Method::Fourier:
            return "fourier";
        case Method::Preintegrated:
            return "preintegrated";
        case Method::Spatial:
            return "spatial";
    }
    return "?";
}

const char* spectralWindowName(SpectralWindow w) {
    switch (w) {
        case SpectralWindow::Rectangular:
            return "none";
        case SpectralWindow::Bartlett:
            return "bartlett";
        case SpectralWindow::Hann:
            return "hann";
        case SpectralWindow::Hamming:
            return "hamming";
    }
    return "?";
}

SpectralWindow parseSpectralWindow(const std::string& name) {
    if (name == "none" || name == "rectangular") return SpectralWindow::Rectangular;
    if (name == "bartlett") return SpectralWindow::Bartlett;
    if (name == "hann") return SpectralWindow::Hann;
    if (name == "hamming") return SpectralWindow::Hamming;
    throw InputError("fourier window: unknown window '" + name +
                     "' (expected none, bartlett, hann or hamming)");
}

WarpFilter parseWarpFilter(const std::string& name) {
    if (name == "bilinear") return WarpFilter::Bilinear;
    if (name == "catmull-rom" || name == "cubic") return WarpFilter::CatmullRom;
    throw InputError("warp: unknown filter '" + name + "' (expected bilinear or catmull-rom)");
}

}  // namespace fsw
