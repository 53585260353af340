// Rendering options shared by every pipeline, and the one-call entry point.
#pragma once
#include <array>
#include <cstdint>
#include <string>

#include "fsw/backend.hpp"
#include "fsw/export.hpp"
#include "fsw/filters.hpp"
#include "fsw/image.hpp"
#include "fsw/preintegration.hpp"
#include "fsw/transfer_function.hpp"
#include "fsw/view.hpp"
#include "fsw/volume.hpp"
#include "fsw/volume_view.hpp"

namespace fsw {

// Spatial: the Fourier pipeline with its K resampling, zoom, shear and gradients done by
// separable spatial filtering (FourierOptions::filter) instead, the thesis's comparison.
enum class Method { Classic, Fourier, Preintegrated, Spatial };
enum class WarpFilter { Bilinear, CatmullRom };

// Parses "classic", "fourier", "preintegrated" or "spatial"; throws InputError naming the
// option and the choices for unknown methods.
FSW_API Method parseMethod(const std::string& name);
// "classic", "fourier", "preintegrated" or "spatial": the names parseMethod takes.
FSW_API const char* methodName(Method m);
FSW_API WarpFilter parseWarpFilter(const std::string& name);

// Blinn-Phong with a headlight (light and eye along the viewing direction), two-sided.
struct FSW_API Shading {
    bool enabled = false;
    double ambient = 0.3, diffuse = 0.7, specular = 0.3, shininess = 24;
};

// Window applied to the volume's spectrum (signed-index forms, design.md §3).
enum class SpectralWindow { Rectangular, Bartlett, Hann, Hamming };
FSW_API SpectralWindow parseSpectralWindow(const std::string& name);  // none|bartlett|hann|hamming
// "none", "bartlett", "hann" or "hamming": the names parseSpectralWindow takes.
FSW_API const char* spectralWindowName(SpectralWindow w);

// Settings of the Fourier-domain shear-warp (thesis ch. 4).
struct FSW_API FourierOptions {
    // Ray sampling distance in voxels along the ray, the same for every view direction.
    // The slice count is rounded up to an FFT-friendly length, so the distance used is at
    // most this (RenderStats::sampleDistance reports it).
    double step = 0.5;
    // Intermediate-image resolution in pixels per voxel (zero-padding zoom), rounded up to
    // FFT-friendly slice sizes; the warp compensates the difference. 0 (auto): the output
    // image's pixels per voxel, between 1 and 8, so the warp does not magnify.
    double zoom = 0;
    SpectralWindow window = SpectralWindow::Rectangular;
    // Zero border in voxels around the volume before the 3D FFT: separates the periodic
    // replicas the DFT implies.
    int border = 1;
    // Double precision throughout (the reference path); float otherwise.
    bool doublePrecision = false;
    // Classification of the samples: point sampling through the opacity-corrected transfer
    // function, or the pre-integration table of the slab between consecutive (ray-aligned)
    // slices (table settings from RenderOptions::preintegrated: lookup, size, integration).
    enum class Classify { Point, Preintegrated };
    Classify classify = Classify::Point;
    // Method::Spatial only: the reconstruction filter (and its derivative) that replaces
    // zero padding, phase shift and the derivative theorem. The border still sets the
    // frame geometry, so both methods sample the same positions.
    Filter filter = Filter::DoC3_4EF;
};

// Settings of the pre-integrated shear-warp (Schulze et al. 2003): slabs between adjacent
// slices classified by a pre-integration table lookup T[s_f][s_b].
struct FSW_API PreintegratedOptions {
    // Nearest or bilinear interpolation between the table's entries.
    TableLookup lookup = TableLookup::Nearest;
    // Where the back slice's interpolated scalars wait for the next slab: two slice-sized
    // buffers (Slice) or one intermediate-image-sized buffer (Image); same image either way.
    enum class Buffer { Slice, Image };
    Buffer buffer = Buffer::Slice;
    // On: the table (built for unit length) is corrected to the view's slab length,
    // a' = 1 - (1 - a)^d, c' = c a' / a. Off: the unit-length table is used as is (the
    // paper's NC; exact only where the slab length is 1).
    bool opacityCorrection = true;
    int tableSize = 256;  // entries per axis
    PreintegrationMethod integration = PreintegrationMethod::Exact;
};

// Every setting of a frame. The defaults render the Fourier method on the CPU; makeRenderer
// and validateOptions check a set of options against its method (fsw/renderer.hpp).
struct FSW_API RenderOptions {
    Method method = Method::Fourier;
    Shading shading;
    WarpFilter warp = WarpFilter::CatmullRom;
    // Early ray termination: rays stop once their accumulated opacity reaches this
    // (1 disables termination); terminated pixels are skipped in later slices.
    double ertThreshold = 0.99;
    // Skip transparent regions (min-max blocks of the volume tested against the transfer
    // function); the image is the same either way (tests prove it), only the time differs.
    bool skipEmpty = true;
    // Worker threads; 0 = all cores.
    int threads = 0;
    // Where compositing and warp run. OpenCL: the device of flat index `device` (see
    // listOpenCLDevices; -1 = the environment variable FSW_DEVICE, else 0).
    Backend backend = Backend::Cpu;
    int device = -1;
    // Bytes the renderer may hold for its caches (0: what the machine has available, as
    // /proc/meminfo, the cgroup and ulimit -v say). The classic and pre-integrated renderers
    // keep the slice stack of each principal axis they have rendered while they fit, and drop
    // the other axes' stacks when a new one would not; a frame whose own stack (with the
    // renderer's copy of the volume) exceeds the budget is refused before allocating
    // (InputError naming both figures). The Fourier method on the CPU in float makes its
    // mixed-domain volumes for as many slices at a time as fit: all of them, else groups of
    // them (the fewest of 1, 2, 4, ... that fit; without a budget, unless all fit at once,
    // leaving a quarter of what is available free; each group costs one K resampling),
    // keeping the k-derivative in half precision where that saves doubling the groups (shaded
    // images within 2e-3 of the float derivative's). A frame that fits no way is refused
    // naming the step or zoom that would fit.
    uint64_t memoryBudget = 0;
    FourierOptions fourier;
    PreintegratedOptions preintegrated;
};

struct FSW_API RenderStats {
    double totalMs = 0, compositeMs = 0, warpMs = 0, preprocessMs = 0;
    int64_t samples = 0;  // samples classified and composited
    int slices = 0;
    int interWidth = 0, interHeight = 0;
    double sampleDistance = 0;  // along the ray, voxel units
    double zoom[2] = {1, 1};    // intermediate pixels per voxel along i and j
};

// Renders a volume with options.method (a fresh renderer each call: for many frames of one
// volume keep a renderer, makeRenderer in fsw/renderer.hpp, to reuse its preprocessing).
// A Volume converts to a VolumeView. Throws as Renderer::render does.
FSW_API Image render(const VolumeView& volume, const TransferFunction& tf, const View& view,
                     const RenderOptions& options = {}, RenderStats* stats = nullptr);

}  // namespace fsw
