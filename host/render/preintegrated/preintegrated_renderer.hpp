// The pre-integrated shear-warp renderer (Schulze, Kraus, Lang, Ertl 2003): the classic
// shear-warp's slices, but each slab between adjacent slices k and k + 1 is classified as a
// whole by a pre-integration table lookup T[s_f][s_b] of the bilinearly interpolated scalars
// of its front and back slice on the same ray; buffer slices keep the back slice's scalars
// for the next slab, opacity correction adapts the unit-length table to the view's slab
// length, early ray termination and empty-space skipping as in the classic renderer,
// optional headlight shading from the slab's mean gradient, the same warp.
#pragma once
#include <memory>

#include "fsw/factorization.hpp"
#include "fsw/preintegration.hpp"
#include "fsw/render.hpp"
#include "fsw/renderer.hpp"
#include "render/common/slice_placement.hpp"

namespace fsw {

class PreintegratedRenderer {
  public:
    // Keeps a normalized copy of the volume; per-principal-axis slice stacks, min-max
    // blocks and gradients are built on first use and cached, as is the pre-integration
    // table (rebuilt when the transfer function, table size or integration method changes;
    // its opacity-corrected copy when, in addition, the slab length changes).
    // `threads`: for reading the volume (0 = all cores).
    // With `brick`, the volume is that brick of a bigger one (fsw/brick.hpp), as for
    // ClassicRenderer: a slab is the brick's when its slice of lower k has its tap there.
    explicit PreintegratedRenderer(const VolumeView& volume, int threads = 0,
                                   const BrickGrid* brick = nullptr);
    ~PreintegratedRenderer();
    // The bytes it holds: its representation of the volume, caches, the last frame\'s buffers.
    uint64_t memoryBytes() const;
    PreintegratedRenderer(const PreintegratedRenderer&) = delete;
    PreintegratedRenderer& operator=(const PreintegratedRenderer&) = delete;

    // Renders with options.preintegrated (options.method is not consulted).
    Image render(const TransferFunction& tf, const View& view, const RenderOptions& options,
                 RenderStats* stats = nullptr);
    // The same into `out`, whose buffer is reused when it already has the view's size (no
    // allocation and no fresh pages per frame: for animation loops).
    void render(const TransferFunction& tf, const View& view, const RenderOptions& options,
                Image& out, RenderStats* stats = nullptr);
    // The intermediate (sheared) image of the last render, premultiplied RGBA.
    const Image& intermediate() const;
    const ShearWarp& lastFactorization() const;
    // The table the last render looked up (after opacity correction, when enabled).
    const PreintegrationTable& lastTable() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace fsw
