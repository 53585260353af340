// Lacroute's VolPack (libvolpack1-dev) behind fsw's conventions, for fsw-bench volpack: an
// 8-bit volume classified once into VolPack's run-length-encoded volumes (one per principal
// axis), rendered with vpRenderClassifiedVolume for an fsw::View (same rotation, scale,
// pixel centres and orientation as fsw's viewMatrix), unshaded (every voxel white), into a
// grey + alpha image returned as an fsw::Image.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "fsw/image.hpp"
#include "fsw/view.hpp"
#include "fsw/volume.hpp"

namespace fsw::bench {

class VolPackRenderer {
  public:
    // `voxels`: dims[0] * dims[1] * dims[2] bytes, x fastest; `opacity[v]`: opacity of value
    // v (per unit voxel, VolPack corrects it for the view); voxels whose opacity is <=
    // `minOpacity` are dropped when classifying (VP_MIN_VOXEL_OPACITY); rays stop at
    // `maxRayOpacity` (VP_MAX_RAY_OPACITY). Classifies at once (classifyMs()). Throws
    // fsw::Error with VolPack's message when VolPack refuses.
    VolPackRenderer(std::vector<uint8_t> voxels, const Dims& dims, const Vec3d& spacing,
                    const std::array<float, 256>& opacity, double minOpacity, double maxRayOpacity);
    ~VolPackRenderer();
    VolPackRenderer(const VolPackRenderer&) = delete;
    VolPackRenderer& operator=(const VolPackRenderer&) = delete;

    // vpClassifyVolume's time (classification and run-length encoding).
    double classifyMs() const { return classifyMs_; }

    // Renders one frame into the internal 8-bit buffer (view.matrix, when set, replaces the
    // rotation as in fsw).
    void render(const View& view);
    // The last frame as premultiplied RGBA (grey in r, g, b), rows top down like fsw's.
    Image image() const;

  private:
    struct Context;
    std::unique_ptr<Context> ctx_;
    std::vector<uint8_t> scalars_, raw_;  // the scalars; VolPack's voxels built from them
    Dims dims_;
    Vec3d spacing_;
    std::array<float, 256> opacity_{};
    float colour_ = 0;             // the shading table: one entry
    std::vector<uint8_t> pixels_;  // grey, alpha per pixel; row 0 = VolPack's y = 0
    int width_ = 0, height_ = 0;
    double classifyMs_ = 0;
};

}  // namespace fsw::bench
