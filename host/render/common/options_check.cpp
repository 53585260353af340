// validateOptions: each field against its accepted range, each option group against the
// methods that use it, each method against its backends.
#include "render/common/options_check.hpp"

#include <cmath>
#include <sstream>

#include "fsw/error.hpp"
#include "fsw/renderer.hpp"
#include "fsw/view.hpp"

namespace fsw {

namespace {

constexpr int kMaxThreads = 256;

template <typename T>
[[noreturn]] void refuse(const char* field, T value, const char* expected) {
    std::ostringstream m;
    m << "RenderOptions::" << field << " is " << value << " (expected " << expected << ")";
    throw InputError(m.str());
}

void checkCommon(const RenderOptions& o) {
    if (!(o.ertThreshold > 0 && o.ertThreshold <= 1))
        refuse("ertThreshold", o.ertThreshold, "a number in (0, 1]; 1 disables termination");
    if (o.threads < 0 || o.threads > kMaxThreads)
        refuse("threads", o.threads, "0 (all cores) to 256");
    if (o.device < -1) refuse("device", o.device, "-1 (FSW_DEVICE, else 0) or a device index");
    const Shading& s = o.shading;
    for (auto [name, v] : {std::pair<const char*, double>{"shading.ambient", s.ambient},
                           {"shading.diffuse", s.diffuse},
                           {"shading.specular", s.specular}})
        if (!(v >= 0 && v <= 10)) refuse(name, v, "a number in [0, 10]");
    if (!(s.shininess > 0 && s.shininess <= 1e4))
        refuse("shading.shininess", s.shininess, "a number in (0, 1e4]");
}

void checkFourier(const FourierOptions& f) {
    if (!(f.step > 0 && f.step <= 64))
        refuse("fourier.step", f.step, "a number of voxels in (0, 64]");
    if (!(f.zoom == 0 || (f.zoom >= 1 && f.zoom <= 64)))
        refuse("fourier.zoom", f.zoom, "0 (automatic) or 1..64 pixels per voxel");
    if (f.border < 0 || f.border > 64) refuse("fourier.border", f.border, "0..64 voxels");
}

void checkPreintegrated(const PreintegratedOptions& p) {
    if (p.tableSize < 2 || p.tableSize > 4096)
        refuse("preintegrated.tableSize", p.tableSize, "2..4096 entries per axis");
}

bool sameFourier(const FourierOptions& a, const FourierOptions& b) {
    return a.step == b.step && a.zoom == b.zoom && a.window == b.window && a.border == b.border &&
           a.doublePrecision == b.doublePrecision && a.classify == b.classify;
}

bool sameTable(const PreintegratedOptions& a, const PreintegratedOptions& b) {
    return a.lookup == b.lookup && a.tableSize == b.tableSize && a.integration == b.integration;
}

// Option groups set away from their defaults that the method does not use.
void checkGroups(const RenderOptions& o) {
    const FourierOptions f0;
    const PreintegratedOptions p0;
    const bool fourierLike = o.method == Method::Fourier || o.method == Method::Spatial;
    const std::string m =
        std::string("Method::") + (o.method == Method::Fourier   ? "Fourier"
                                   : o.method == Method::Spatial ? "Spatial"
                                   : o.method == Method::Classic ? "Classic"
                                                                 : "Preintegrated");
    if (!fourierLike && !sameFourier(o.fourier, f0))
        throw InputError(
            "RenderOptions::fourier applies to Method::Fourier and Method::Spatial, "
            "not " +
            m + " (leave it at its defaults)");
    if (o.method == Method::Spatial && o.fourier.window != f0.window)
        throw InputError(
            "RenderOptions::fourier.window applies to Method::Fourier only (the "
            "spatial filters have no spectrum to window)");
    if (o.method != Method::Spatial && o.fourier.filter != f0.filter)
        throw InputError("RenderOptions::fourier.filter applies to Method::Spatial only, not " + m);
    const bool slabs = fourierLike && o.fourier.classify == FourierOptions::Classify::Preintegrated;
    if (o.method == Method::Classic &&
        (!sameTable(o.preintegrated, p0) || o.preintegrated.buffer != p0.buffer ||
         o.preintegrated.opacityCorrection != p0.opacityCorrection))
        throw InputError(
            "RenderOptions::preintegrated applies to Method::Preintegrated (and the "
            "table settings to fourier.classify = Preintegrated), not " +
            m);
    if (fourierLike) {
        if (!slabs && !sameTable(o.preintegrated, p0))
            throw InputError("RenderOptions::preintegrated table settings apply to " + m +
                             " only with fourier.classify = Preintegrated");
        if (o.preintegrated.buffer != p0.buffer ||
            o.preintegrated.opacityCorrection != p0.opacityCorrection)
            throw InputError(
                "RenderOptions::preintegrated.buffer and opacityCorrection apply to "
                "Method::Preintegrated only, not " +
                m);
    }
}

}  // namespace

void checkFourierBackend(const RenderOptions& o) {
    if (o.backend != Backend::OpenCL) return;
    if (o.method == Method::Spatial)
        throw InputError("Method::Spatial: not yet on OpenCL (use Backend::Cpu)");
    if (o.fourier.doublePrecision)
        throw InputError(
            "RenderOptions::fourier.doublePrecision: the Fourier method on OpenCL "
            "runs in float only (use Backend::Cpu for the double reference path)");
    if (o.fourier.classify == FourierOptions::Classify::Preintegrated)
        throw InputError(
            "RenderOptions::fourier.classify = Preintegrated: not yet on OpenCL for "
            "the Fourier method (use Backend::Cpu)");
}

void checkView(const View& v) {
    if (v.width < 1 || v.width > 16384 || v.height < 1 || v.height > 16384) {
        std::ostringstream m;
        m << "View size is " << v.width << "x" << v.height << " (expected 1..16384 each)";
        throw InputError(m.str());
    }
    viewRotation(v);  // refuses non-finite angles, or a non-finite View::matrix where set
    if (!(v.zoom >= 1e-6 && v.zoom <= 1e6)) {
        std::ostringstream m;
        m << "View::zoom is " << v.zoom << " (expected a magnification in [1e-6, 1e6])";
        throw InputError(m.str());
    }
}

void validateOptions(const RenderOptions& o) {
    checkCommon(o);
    checkFourier(o.fourier);
    checkPreintegrated(o.preintegrated);
    checkGroups(o);
    if (o.method == Method::Fourier || o.method == Method::Spatial) checkFourierBackend(o);
}

}  // namespace fsw
