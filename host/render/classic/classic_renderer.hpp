// The classic shear-warp renderer (Lacroute): bilinear in-slice resampling, post-
// classification, front-to-back compositing with early ray termination, opacity and colour
// correction for the view-dependent sample distance, optional Blinn-Phong shading from
// central-difference gradients, and a Catmull-Rom or bilinear warp.
#pragma once
#include <array>
#include <memory>

#include "fsw/factorization.hpp"
#include "fsw/render.hpp"
#include "fsw/renderer.hpp"
#include "render/common/slice_placement.hpp"

namespace fsw {

class ClassicRenderer {
  public:
    // Keeps a normalized copy of the volume; per-principal-axis slice stacks, min-max
    // blocks and gradients are built on first use and cached.
    // `threads`: for reading the volume (0 = all cores).
    // With `brick`, the volume is that brick of a bigger one (fsw/brick.hpp): frames are on the
    // whole volume's slice grid, only the brick's own samples are composited, and render()
    // gives the intermediate image (not warped). A brick renders on the CPU only.
    explicit ClassicRenderer(const VolumeView& volume, int threads = 0,
                             const BrickGrid* brick = nullptr);
    ~ClassicRenderer();
    // The bytes it holds: its representation of the volume, caches, the last frame\'s buffers.
    uint64_t memoryBytes() const;
    ClassicRenderer(const ClassicRenderer&) = delete;
    ClassicRenderer& operator=(const ClassicRenderer&) = delete;

    Image render(const TransferFunction& tf, const View& view, const RenderOptions& options,
                 RenderStats* stats = nullptr);
    // The same into `out`, whose buffer is reused when it already has the view's size (no
    // allocation and no fresh pages per frame: for animation loops).
    void render(const TransferFunction& tf, const View& view, const RenderOptions& options,
                Image& out, RenderStats* stats = nullptr);
    // The intermediate (sheared) image of the last render, premultiplied RGBA.
    const Image& intermediate() const;
    const ShearWarp& lastFactorization() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace fsw
