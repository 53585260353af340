// fsw::Renderer: one interface for every method (fourier, classic, pre-integrated, spatial)
// on every backend, made by makeRenderer(). A renderer keeps its own preprocessed
// representation of the volume (normalized samples, slice stacks, spectra) and its caches
// between frames; it never keeps the caller's voxels or a pointer to them.
//
//   auto r = fsw::makeRenderer(view, options);         // validates options, reads the volume
//   r->render(tf, camera, image);                      // into a reused image
//   fsw::Image img = r->render(tf, camera);            // or a fresh one
//
// Threads: distinct renderers may render at the same time from different threads (on the
// CPU and on OpenCL, also sharing one device). One renderer is not re-entrant: its calls
// must not overlap (it is safe to move it between threads between calls).
// Errors: InputError for bad options, a bad volume or a request that cannot fit in memory;
// Cancelled when RenderControl::cancel stopped a render; Error for anything else (OpenCL
// failures name the call, the CL error and the device).
#pragma once
#include <atomic>
#include <functional>
#include <memory>

#include "fsw/error.hpp"
#include "fsw/export.hpp"
#include "fsw/render.hpp"
#include "fsw/volume_view.hpp"

namespace fsw {

// Thrown by a render stopped through RenderControl::cancel.
class FSW_API Cancelled : public Error {
  public:
    using Error::Error;
};

// Progress and cancellation of one render() call.
struct RenderControl {
    // Called on the thread that called render() with the fraction done, in [0, 1] and never
    // decreasing, at least once per slice batch of a Fourier or spatial frame and with 1 when
    // the frame is done. It must not call the renderer.
    std::function<void(double)> progress;
    // When set and it turns true, render() stops at its next check and throws Cancelled; the
    // output image then holds no frame (its contents are unspecified) and the renderer stays
    // usable. The Fourier and spatial methods check before and after their preprocessing and
    // once per slice batch (so a frame stops within tens of milliseconds, tests/api), the
    // classic and pre-integrated methods (a frame takes milliseconds) when the frame starts.
    const std::atomic<bool>* cancel = nullptr;
};

class FSW_API Renderer {
  public:
    virtual ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    // Renders into `out`, resized to the view's size; on the CPU its buffer is reused when it
    // already has the view's size (no allocation per frame in an animation loop; the OpenCL
    // backends read the frame back into a new image). Throws as said above.
    virtual void render(const TransferFunction& tf, const View& view, Image& out,
                        RenderStats* stats = nullptr, const RenderControl* control = nullptr) = 0;
    // The same into a new image.
    Image render(const TransferFunction& tf, const View& view, RenderStats* stats = nullptr,
                 const RenderControl* control = nullptr);

    // Reads the volume again: after the caller changed the data behind the view (or to render
    // another volume). Caches that depend on the data are dropped.
    virtual void invalidate(const VolumeView& volume) = 0;

    const RenderOptions& options() const { return options_; }
    // Replaces the options; validated as by makeRenderer. The method must stay the one the
    // renderer was made for; the backend and device may change. Caches that still apply are
    // kept.
    void setOptions(const RenderOptions& options);
    Method method() const { return options_.method; }
    Backend backend() const { return options_.backend; }

    // The intermediate (sheared, unwarped) image of the last render, premultiplied RGBA.
    virtual const Image& intermediate() const = 0;
    // Bytes a frame of this view would hold beyond the preprocessed volume (the Fourier and
    // spatial methods estimate it before allocating and refuse what cannot fit).
    virtual uint64_t estimateFrameBytes(const View& view) const = 0;
    // Throws InputError naming the view size when estimateFrameBytes(view) + extraBytes
    // (the caller's own copies of the image) exceeds the available memory; render() checks
    // it before allocating the frame.
    void checkFrameMemory(const View& view, uint64_t extraBytes) const;
    // The bytes the renderer holds now: its own representation of the volume (normalized
    // samples, slice stacks, spectra), caches, the last frame's buffers.
    virtual uint64_t memoryBytes() const = 0;

  protected:
    explicit Renderer(const RenderOptions& options) : options_(options) {}
    // checkFrameMemory's first step: a method whose frame holds more than its images (the
    // Fourier and spatial methods: spectra, K-resampled volumes) throws here, naming the step
    // or zoom that would fit, when the images alone would fit. The default does nothing.
    virtual void checkVolumeMemory(const View& view, uint64_t extraBytes) const;

  private:
    RenderOptions options_;
};

// Checks options against the method and backend they are for. Throws InputError naming the
// field, its value and what is accepted, e.g. "RenderOptions::fourier.step is -1 (expected a
// number of voxels in (0, 64])", or an option group that the method does not use
// ("RenderOptions::fourier applies to Method::Fourier and Method::Spatial, not
// Method::Classic"; a group equal to its defaults is never refused).
FSW_API void validateOptions(const RenderOptions& options);

// A renderer of options.method on options.backend for the volume (read once, see VolumeView).
// Throws InputError for bad options (validateOptions), an empty view, or an OpenCL backend
// where no such device exists.
FSW_API std::unique_ptr<Renderer> makeRenderer(const VolumeView& volume,
                                               const RenderOptions& options = {});

}  // namespace fsw
