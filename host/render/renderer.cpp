// makeRenderer and the Renderer behind it: one class template over the three pipelines
// (the Fourier pipeline renders the spatial method too), which checks the options and the
// view, runs the cancel check and progress, and turns failures from below into fsw errors.
#include "fsw/renderer.hpp"

#include <new>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "fsw/factorization.hpp"
#include "render/classic/classic_renderer.hpp"
#include "render/common/guarded.hpp"
#include "render/common/options_check.hpp"
#include "render/common/render_control.hpp"
#include "render/fourier/fourier_renderer.hpp"
#include "render/preintegrated/preintegrated_renderer.hpp"
#include "util/memory.hpp"

namespace fsw {

Renderer::~Renderer() = default;

Image Renderer::render(const TransferFunction& tf, const View& view, RenderStats* stats,
                       const RenderControl* control) {
    Image out;  // empty: the render below checks the frame's memory before allocating it
    render(tf, view, out, stats, control);
    return out;
}

void Renderer::checkVolumeMemory(const View&, uint64_t) const {}

void Renderer::checkFrameMemory(const View& view, uint64_t extraBytes) const {
    checkVolumeMemory(view, extraBytes);
    const uint64_t need = estimateFrameBytes(view) + extraBytes;
    std::ostringstream what;
    what << "View size " << view.width << "x" << view.height << ": the frame (intermediate and "
         << "output images" << (extraBytes ? ", the caller's copies" : "") << ")";
    checkMemory(need, what.str());
}

void Renderer::setOptions(const RenderOptions& options) {
    validateOptions(options);
    if (options.method != options_.method)
        throw InputError(std::string("RenderOptions::method: this renderer renders ") +
                         methodName(options_.method) + ", not " + methodName(options.method) +
                         " (make another with makeRenderer)");
    if (options.backend == Backend::OpenCL) resolveOpenCLDevice(options.device);
    options_ = options;
}

namespace {

// Renderers read the view when made and when invalidated: it must hold data.
void requireData(const VolumeView& volume, const char* who) {
    if (volume.empty()) throw InputError(std::string(who) + ": the volume view is empty (no data)");
}

template <class Pipeline>
class PipelineRenderer final : public Renderer {
  public:
    PipelineRenderer(const VolumeView& volume, const RenderOptions& options)
        : Renderer(options), dims_(volume.dims()), spacing_(volume.spacing()) {
        guarded("reading the volume",
                [&] { pipeline_ = std::make_unique<Pipeline>(volume, options.threads); });
    }

    void render(const TransferFunction& tf, const View& view, Image& out, RenderStats* stats,
                const RenderControl* control) override {
        checkView(view);
        checkCancel(control);
        // Before the output image is (re)allocated.
        if (out.width() != view.width || out.height() != view.height) checkFrameMemory(view, 0);
        guarded("rendering", [&] {
            if constexpr (std::is_same_v<Pipeline, FourierRenderer>)
                pipeline_->render(tf, view, options(), out, stats, control);
            else
                pipeline_->render(tf, view, options(), out, stats);
        });
        reportProgress(control, 1.0);
    }

    void invalidate(const VolumeView& volume) override {
        requireData(volume, "Renderer::invalidate");
        std::unique_ptr<Pipeline> fresh;
        guarded("reading the volume",
                [&] { fresh = std::make_unique<Pipeline>(volume, options().threads); });
        pipeline_ = std::move(fresh);  // the old one stays if the new one failed
        dims_ = volume.dims();
        spacing_ = volume.spacing();
    }

    const Image& intermediate() const override { return pipeline_->intermediate(); }

  protected:
    void checkVolumeMemory(const View& view, uint64_t extraBytes) const override {
        if constexpr (std::is_same_v<Pipeline, FourierRenderer>) {
            const uint64_t output =
                uint64_t(view.width) * uint64_t(view.height) * 4 * sizeof(float);
            if (output + extraBytes <= availableMemoryBytes())
                pipeline_->checkFits(view, options(), output + extraBytes);
        }
    }

  public:
    uint64_t memoryBytes() const override { return pipeline_->memoryBytes(); }

    uint64_t estimateFrameBytes(const View& view) const override {
        checkView(view);
        if constexpr (std::is_same_v<Pipeline, FourierRenderer>) {
            // The pipeline's figure covers its spectra, slices and intermediate image; the
            // output image comes on top.
            return pipeline_->frameBytes(view, options()) +
                   uint64_t(view.width) * uint64_t(view.height) * 4 * sizeof(float);
        } else {
            const ShearWarp sw = factorize(viewMatrix(view, dims_, spacing_), dims_, spacing_);
            const uint64_t inter = uint64_t(sw.interWidth) * uint64_t(sw.interHeight);
            return (inter + uint64_t(view.width) * uint64_t(view.height)) * 4 * sizeof(float);
        }
    }

  private:
    Dims dims_;
    Vec3d spacing_;
    std::unique_ptr<Pipeline> pipeline_;
};

}  // namespace

std::unique_ptr<Renderer> makeRenderer(const VolumeView& volume, const RenderOptions& options) {
    validateOptions(options);
    requireData(volume, "makeRenderer");
    if (options.backend == Backend::OpenCL) resolveOpenCLDevice(options.device);
    switch (options.method) {
        case Method::Classic:
            return std::make_unique<PipelineRenderer<ClassicRenderer>>(volume, options);
        case Method::Preintegrated:
            return std::make_unique<PipelineRenderer<PreintegratedRenderer>>(volume, options);
        case Method::Fourier:
        case Method::Spatial:
            return std::make_unique<PipelineRenderer<FourierRenderer>>(volume, options);
    }
    throw InputError("RenderOptions::method: unknown method");
}

Image render(const VolumeView& volume, const TransferFunction& tf, const View& view,
             const RenderOptions& options, RenderStats* stats) {
    return makeRenderer(volume, options)->render(tf, view, stats);
}

}  // namespace fsw
