// Classic shear-warp: bilinear slices composited front to back onto the intermediate
// image, then warped. Rows of the intermediate image are independent (each thread owns
// whole rows and walks all slices for them), so the image does not depend on the thread
// count.
#include "fsw/classic_renderer.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>

#include "classify/classification_lut.hpp"
#include "classify/shading.hpp"
#include "render/classic_opencl.hpp"
#include "render/slice_placement.hpp"
#include "render/slice_stack.hpp"
#include "render/warp.hpp"
#include "util/parallel.hpp"
#include "util/timer.hpp"

namespace fsw {

struct ClassicRenderer::Impl {
    Dims dims;
    Vec3d spacing;
    std::vector<float> normalized;
    std::array<std::unique_ptr<SliceStack>, 3> stacks;  // by principal axis
    Image inter;
    ShearWarp sw;
    std::unique_ptr<ClassicOpenCL> gpu;  // the OpenCL backend, created on first use

    ClassicOpenCL& openCL(int requestedDevice) {
        const int device = resolveOpenCLDevice(requestedDevice);
        if (!gpu || gpu->device() != device) gpu = std::make_unique<ClassicOpenCL>(device);
        return *gpu;
    }

    SliceStack& stack(const ShearWarp& f, bool gradients, int threads) {
        auto& s = stacks[std::size_t(f.principalAxis)];
        if (!s)
            s = std::make_unique<SliceStack>(SliceStack::build(normalized, dims, f.perm, threads));
        if (gradients) s->buildGradients(threads);
        return *s;
    }
};

ClassicRenderer::ClassicRenderer(const Volume& volume) : impl_(std::make_unique<Impl>()) {
    impl_->dims = volume.dims();
    impl_->spacing = volume.spacing();
    impl_->normalized = volume.normalizedFloats();
}

ClassicRenderer::~ClassicRenderer() = default;

const Image& ClassicRenderer::intermediate() const {
    return impl_->inter;
}
const ShearWarp& ClassicRenderer::lastFactorization() const {
    return impl_->sw;
}

Image ClassicRenderer::render(const TransferFunction& tf, const View& view,
                              const RenderOptions& opt, RenderStats* stats) {
    Timer total;
    const int threads = resolveThreads(opt.threads);
    const Mat4 M = viewMatrix(view, impl_->dims, impl_->spacing);
    const ShearWarp sw = factorize(M, impl_->dims, impl_->spacing);
    impl_->sw = sw;
    ClassicOpenCL* gpu = opt.backend == Backend::OpenCL ? &impl_->openCL(opt.device) : nullptr;
    Timer pre;
    const SliceStack& S = impl_->stack(sw, opt.shading.enabled, threads);
    const double preMs = pre.ms();

    // Opacity is per unit length of the finest spacing.
    const double dref = std::min({impl_->spacing[0], impl_->spacing[1], impl_->spacing[2]});
    const ClassificationLut lut(tf, sw.sampleDistancePhysical() / dref);
    const bool shade = opt.shading.enabled;
    const int W = sw.interWidth, H = sw.interHeight;
    const int I = S.I, J = S.J, K = S.K;
    const SlicePlacements placements(sw, K);
    const std::vector<AxisPlacement>&pi = placements.i, &pj = placements.j;
    Image& inter = impl_->inter;
    if (gpu) {
        const std::vector<SlicePlacement> sp = placements.forDevice(I, J);
        Image out = gpu->render(S, sp, sw, lut, view, opt, inter, stats);
        if (stats) {
            stats->preprocessMs += preMs;
            stats->totalMs = total.ms();
        }
        return out;
    }

    const HeadlightShader shader(opt.shading, normalMatrix(sw.mPrime));
    const float ert = float(opt.ertThreshold);
    const bool terminate = opt.ertThreshold < 1.0;
    inter = Image(W, H);
    std::atomic<int64_t> samples{0};

    Timer comp;
    parallelFor(H, threads, 2, [&](int64_t v0, int64_t v1) {
        OpaqueLinks links;
        int64_t localSamples = 0;
        for (int64_t vv = v0; vv < v1; ++vv) {
            const int v = int(vv);
            float* row = inter.at(0, v);
            links.reset(W);
            for (int kk = 0; kk < K; ++kk) {
                const int k = sw.frontIsK0 ? kk : K - 1 - kk;
                const AxisPlacement& PJ = pj[std::size_t(k)];
                if (v < PJ.first(J) || v > PJ.last(J)) continue;
                const int j0 = PJ.tap(v);
                const float wj = PJ.w;
                const AxisPlacement& PI = pi[std::size_t(k)];
                const float wi = PI.w;
                const int uEnd = PI.last(I);
                const float* base = &S.values[std::size_t(S.index(0, j0, k))];
                const std::size_t blockRow = S.blockIndex(k, j0, 0);
                int u = links.find(PI.first(I));
                while (u <= uEnd) {
                    const int i0 = PI.tap(u);
                    if (opt.skipEmpty) {
                        const int b = i0 / SliceStack::kBlock;
                        if (lut.transparent(S.blockMin[blockRow + std::size_t(b)],
                                            S.blockMax[blockRow + std::size_t(b)])) {
                            u = links.find(
                                std::min(uEnd + 1, u + ((b + 1) * SliceStack::kBlock - i0)));
                            continue;
                        }
                    }
                    const float* p = base + i0;
                    const float top = p[0] + wi * (p[1] - p[0]);
                    const float* q = p + S.rowStride;
                    const float bot = q[0] + wi * (q[1] - q[0]);
                    const float s = top + wj * (bot - top);
                    float c[4];
                    lut.lookup(s, c);
                    ++localSamples;
                    if (c[3] > 0) {
                        if (shade) {
                            const std::size_t g00 = std::size_t(S.index(i0, j0, k)) * 3;
                            const std::size_t g01 = g00 + std::size_t(S.rowStride) * 3;
                            const float* G = S.gradients.data();
                            float g[3];
                            for (int a = 0; a < 3; ++a) {
                                const float t = G[g00 + a] + wi * (G[g00 + 3 + a] - G[g00 + a]);
                                const float b2 = G[g01 + a] + wi * (G[g01 + 3 + a] - G[g01 + a]);
                                g[a] = t + wj * (b2 - t);
                            }
                            shader.shade(g, c);
                        }
                        float* d = row + std::size_t(u) * 4;
                        const float tr = 1.0f - d[3];
                        for (int ch = 0; ch < 4; ++ch) d[ch] += tr * c[ch];
                        if (terminate && d[3] >= ert) links.markOpaque(u);
                    }
                    u = terminate ? links.find(u + 1) : u + 1;
                }
            }
        }
        samples += localSamples;
    });
    const double compMs = comp.ms();

    Timer warp;
    Image out = warpImage(inter, sw, view.width, view.height, opt.warp, threads);
    if (stats) {
        stats->preprocessMs = preMs;
        stats->compositeMs = compMs;
        stats->warpMs = warp.ms();
        stats->totalMs = total.ms();
        stats->samples = samples.load();
        stats->slices = K;
        stats->interWidth = W;
        stats->interHeight = H;
    }
    return out;
}

}  // namespace fsw
