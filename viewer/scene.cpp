#include "scene.hpp"

#include <algorithm>
#include <cmath>

namespace fsw::viewer {

namespace {

std::vector<uint64_t> histogramOf(const Volume& v) {
    std::vector<uint64_t> bins(256, 0);
    const int64_t n = v.voxelCount();
    const int64_t stride = std::max<int64_t>(1, n >> 24);
    const double lo = v.rangeMin(), span = v.rangeMax() - v.rangeMin();
    for (int64_t i = 0; i < n; i += stride) {
        const double s = span > 0 ? (v.valueAt(i) - lo) / span : 0.0;
        bins[std::size_t(std::clamp(int(s * 255.0 + 0.5), 0, 255))]++;
    }
    return bins;
}

}  // namespace

Scene::Scene(Volume volume, std::string name) : volume_(std::move(volume)), name_(std::move(name)) {
    if (!volume_.hasRange()) volume_.updateRange();
    histogram_ = histogramOf(volume_);
}

Scene::Slot& Scene::slot(Method method) {
    std::lock_guard<std::mutex> guard(slotsLock_);
    auto& s = slots_[method];
    if (!s) s = std::make_unique<Slot>();
    return *s;
}

void Scene::prepare(const RenderOptions& options, const TransferFunction& tf) {
    Slot& s = slot(options.method);
    std::lock_guard<std::mutex> guard(s.lock);
    if (s.prepared) return;
    if (!s.renderer)
        s.renderer = makeRenderer(volume_, options);
    else
        s.renderer->setOptions(options);
    if (options.method == Method::Classic || options.method == Method::Preintegrated) {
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
}

void Scene::render(const RenderOptions& options, const TransferFunction& tf, const View& view,
                   Image& out, RenderStats* stats, const RenderControl* control) {
    Slot& s = slot(options.method);
    std::lock_guard<std::mutex> guard(s.lock);
    if (!s.renderer)
        s.renderer = makeRenderer(volume_, options);
    else
        s.renderer->setOptions(options);
    s.renderer->render(tf, view, out, stats, control);
}

}  // namespace fsw::viewer
