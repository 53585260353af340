#include "scene.hpp"

#include <algorithm>
#include <cmath>

namespace fsw::viewer {

Scene::Scene(Volume volume, std::string name) : volume_(std::move(volume)), name_(std::move(name)) {
    if (!volume_.hasRange()) volume_.updateRange();
    histogram_ = volume_.histogram(256, int64_t(1) << 24);
}

Scene::Slot& Scene::slot(Method method) {
    std::lock_guard<std::mutex> guard(slotsLock_);
    auto& s = slots_[method];
    if (!s) s = std::make_unique<Slot>();
    return *s;
}

Renderer& Scene::ready(Slot& s, const RenderOptions& options, const TransferFunction& tf) {
    if (!s.renderer)
        s.renderer = makeRenderer(volume_, options);
    else
        s.renderer->setOptions(options);
    if (!s.prepared && (options.method == Method::Classic || options.method == Method::Preintegrated)) {
        Image image;
        const double along[3][2] = {{0, 0}, {90, 0}, {0, 90}};  // z, x, y toward the viewer
        for (const auto& [azimuth, elevation] : along) {
            View v;
            v.azimuth = azimuth;
            v.elevation = elevation;
            v.width = v.height = 16;
            s.renderer->render(tf, v, image);
        }
    }
    s.prepared = true;
    return *s.renderer;
}

void Scene::prepare(const RenderOptions& options, const TransferFunction& tf) {
    Slot& s = slot(options.method);
    std::lock_guard<std::mutex> guard(s.lock);
    ready(s, options, tf);
}

void Scene::render(const RenderOptions& options, const TransferFunction& tf, const View& view,
                   Image& out, RenderStats* stats, const RenderControl* control) {
    Slot& s = slot(options.method);
    std::lock_guard<std::mutex> guard(s.lock);
    ready(s, options, tf).render(tf, view, out, stats, control);
}

}  // namespace fsw::viewer
