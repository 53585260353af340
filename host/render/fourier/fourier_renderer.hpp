// The Fourier-domain shear-warp renderer (thesis ch. 4): the volume's spectrum is resampled
// along the principal axis to a view-independent ray sampling distance, each slice is zoomed
// by zero padding, sheared by a phase shift and differentiated by the derivative theorem,
// transformed back, classified, shaded and composited front to back; a Catmull-Rom warp
// makes the final image.
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "fsw/factorization.hpp"
#include "fsw/generators.hpp"
#include "fsw/render.hpp"
#include "fsw/renderer.hpp"

namespace fsw {

// Time per stage of the last frame (ms). Per-slice stages are thread time summed over the
// worker threads; the others are wall time.
struct FourierStageTimes {
    double preprocessMs = 0;  // border + 3D FFT + window (only when (re)built this frame)
    double reindexMs = 0;     // spectrum re-indexed to the principal axis (when it changed)
    double kPadMs = 0, kDeriveMs = 0, kInverseMs = 0;
    double slicePadMs = 0, phaseShiftMs = 0, deriveMs = 0, inverseFftMs = 0;
    double slicesWallMs = 0;  // wall time of all per-slice stages together
    double compositeMs = 0, warpMs = 0, frameMs = 0;
    int64_t slices = 0, sliceCount = 0;  // slices kept; Kr (after K resampling)
    int64_t Iz = 0, Jz = 0;              // zoomed slice size
    int64_t columnPasses = 0;            // pruned first passes (each: Iz/2+1 -> Pi/2+1 columns)
    int64_t columnsPerPass = 0;
    int64_t rowTransforms = 0;  // C2R rows of length Iz
    uint64_t bytes = 0;         // spectra and buffers held by the renderer
    // A view-order frame (view_order.hpp: CPU, float, the Fourier method) in this many groups
    // of slices; 0: the frame of fourier_volume.hpp. preprocessMs is then the view-order
    // spectrum's (when made this frame); kInverseMs the groups' K resampling.
    int sliceGroups = 0;
    bool halfDerivative = false;  // its k-derivative was kept in half precision
};

// Where a ray of the intermediate image reached the surface: the first sample at which its
// accumulated opacity crossed the threshold (FourierRenderer::recordSurfaceHits), with the
// Fourier-domain gradient there, in (i, j, k) voxel-index units.
struct SurfaceHit {
    float k = -1;  // slice position (original voxel units along k); < 0: no hit
    float gradient[3] = {0, 0, 0};
};

// Angular error of estimated against analytic gradients, in degrees.
struct AngularError {
    double mean = 0, p95 = 0, max = 0;
    int64_t count = 0;
};

// Also renders Method::Spatial: the same pipeline with the Fourier-domain resampling and
// gradients replaced by separable spatial filtering (FourierOptions::filter), the thesis's
// comparison (Table 6.4); CPU only.
class FourierRenderer {
  public:
    // `threads`: for reading the volume (0 = all cores).
    explicit FourierRenderer(const VolumeView& volume, int threads = 0);
    ~FourierRenderer();
    // The bytes it holds: its representation of the volume, caches, the last frame\'s buffers.
    uint64_t memoryBytes() const;
    FourierRenderer(const FourierRenderer&) = delete;
    FourierRenderer& operator=(const FourierRenderer&) = delete;

    // Preprocessing is cached for the volume, border, window and precision; it is redone
    // only when they change. Throws InputError for bad options or a request that cannot
    // fit in memory (naming the size it would need).
    Image render(const TransferFunction& tf, const View& view, const RenderOptions& options,
                 RenderStats* stats = nullptr);
    // The same into `out` (its buffer reused when it has the view's size); `control`: progress
    // per slice batch, cancel checked per batch (throws Cancelled).
    void render(const TransferFunction& tf, const View& view, const RenderOptions& options,
                Image& out, RenderStats* stats = nullptr, const RenderControl* control = nullptr);

    const Image& intermediate() const;
    const ShearWarp& lastFactorization() const;
    const FourierStageTimes& lastStages() const;

    // Records, for the next renders with shading, the surface hit of every intermediate
    // pixel (opacity crossing `alphaThreshold`, e.g. 0.5 for an iso-surface); 0 stops.
    void recordSurfaceHits(double alphaThreshold);
    // The last render's hits, intermediate-image sized (row major), empty when not recorded.
    const std::vector<SurfaceHit>& surfaceHits() const;
    // The analytic gradient at each recorded hit against the Fourier-domain one: the
    // thesis's gradient quality measure (Fig. 6.12). `field` must be the rendered volume's.
    AngularError gradientError(const Field& field) const;
    // The same per intermediate pixel (row major, degrees; NaN: no hit or a zero gradient).
    std::vector<float> surfaceAngles(const Field& field) const;

    // The bytes a frame with these options would hold (spectra, mixed volumes, buffers).
    uint64_t estimateBytes(const View& view, const RenderOptions& options) const;
    // (CPU float Fourier frames: the view-order frame of view_order.hpp in one group, its
    // k-derivative in float.) The same for a view-order frame in `groups` groups of slices,
    // its k-derivative in half precision or not: the renderer takes the fewest of 1, 2, 4, ...
    // groups that fit.
    uint64_t estimateViewOrderBytes(const View& view, const RenderOptions& options, int groups = 1,
                                    bool halfDerivative = false) const;
    // The bytes the frame it would render now takes, less what it holds and reuses: the
    // view-order frame's in the groups it would take (CPU float Fourier frames), else
    // estimateBytes's; the leanest's when none fits.
    uint64_t frameBytes(const View& view, const RenderOptions& options) const;
    // Throws InputError when such a frame, with `extraBytes` besides, would exceed the memory
    // budget or what is available (the view-order frame's in its leanest groups, where it is
    // allowed), naming the step or zoom that would fit.
    void checkFits(const View& view, const RenderOptions& options, uint64_t extraBytes) const;

    // The renderer's state; its frame stages (fourier_renderer.cpp) work on it.
    struct Impl;

  private:
    std::unique_ptr<Impl> impl_;
};

}  // namespace fsw
