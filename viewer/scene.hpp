// The volume `fsw view` shows, its histogram, and one renderer per method, made on first use
// and kept (moving between methods costs no second preprocessing). Shared by every page the
// server has open; a renderer is used by one frame at a time (its lock).
#pragma once
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "fsw/renderer.hpp"
#include "fsw/volume.hpp"

namespace fsw::viewer {

class Scene {
  public:
    Scene(Volume volume, std::string name);

    const Volume& volume() const { return volume_; }
    const std::string& name() const { return name_; }
    // Counts of the normalized values in 256 bins (a sample of at most 2^24 voxels).
    const std::vector<uint64_t>& histogram() const { return histogram_; }

    // Makes the renderer of options.method now (its preprocessing), if not made yet; the
    // slice renderers (classic, pre-integrated) also build their slice stacks for all three
    // principal axes (a frame along each), so that a turn never waits for one (100-250 ms
    // each for the engine's 256x256x128). render() does the same on a method's first use.
    void prepare(const RenderOptions& options, const TransferFunction& tf);
    // Renders with the renderer of options.method (made and prepared, or given these
    // options, first). The renderer is locked for the call. Throws as Renderer::render does.
    void render(const RenderOptions& options, const TransferFunction& tf, const View& view,
                Image& out, RenderStats* stats, const RenderControl* control);

  private:
    struct Slot {
        std::mutex lock;
        std::unique_ptr<Renderer> renderer;
        bool prepared = false;
    };
    Slot& slot(Method method);
    // The slot's renderer with these options, made and prepared if it was not (slot locked).
    Renderer& ready(Slot& slot, const RenderOptions& options, const TransferFunction& tf);

    Volume volume_;
    std::string name_;
    std::vector<uint64_t> histogram_;
    std::mutex slotsLock_;
    std::map<Method, std::unique_ptr<Slot>> slots_;
};

}  // namespace fsw::viewer
