// Sort-last rendering of bricks (fsw/brick.hpp): the classic and pre-integrated renderers on a
// brick's voxels and the whole volume's slice grid, the slab split, the layers' order, their
// compositing and the one warp.
#include "fsw/brick.hpp"

#include <algorithm>
#include <numeric>
#include <sstream>
#include <variant>

#include "fsw/factorization.hpp"
#include "fsw/renderer.hpp"
#include "render/classic/classic_renderer.hpp"
#include "render/common/guarded.hpp"
#include "render/common/options_check.hpp"
#include "render/common/slice_placement.hpp"
#include "render/preintegrated/preintegrated_renderer.hpp"
#include "render/warp/warp.hpp"
#include "util/parallel.hpp"

namespace fsw {

namespace {

std::string boxText(const Box& b) {
    std::ostringstream s;
    s << "[" << b.begin[0] << ", " << b.end[0] << ") x [" << b.begin[1] << ", " << b.end[1]
      << ") x [" << b.begin[2] << ", " << b.end[2] << ")";
    return s.str();
}

// The checks of BrickRenderer's constructor on the boxes and the view's dims.
void checkBrick(const Brick& b, const Dims& viewDims) {
    const auto fail = [](const std::string& m) { throw InputError("BrickRenderer: " + m); };
    for (int a = 0; a < 3; ++a)
        if (b.global[std::size_t(a)] < 1) fail("Brick::global is not a positive size");
    if (b.owned.empty()) fail("Brick::owned " + boxText(b.owned) + " is empty");
    const int ghost = brickGhostLayers();
    for (std::size_t a = 0; a < 3; ++a) {
        const char* axis = a == 0 ? "x" : a == 1 ? "y" : "z";
        const int64_t g = b.global[a];
        if (b.stored.begin[a] < 0 || b.stored.end[a] > g)
            fail("Brick::stored " + boxText(b.stored) + " is not within the volume (" +
                 std::to_string(g) + " voxels along " + axis + ")");
        if (b.owned.begin[a] < b.stored.begin[a] || b.owned.end[a] > b.stored.end[a])
            fail("Brick::owned " + boxText(b.owned) + " is not within Brick::stored " +
                 boxText(b.stored));
        const int64_t lo = std::max<int64_t>(0, b.owned.begin[a] - ghost);
        const int64_t hi = std::min<int64_t>(g, b.owned.end[a] + ghost);
        if (b.stored.begin[a] > lo || b.stored.end[a] < hi)
            fail("Brick::stored " + boxText(b.stored) + " lacks ghost layers along " + axis +
                 " (expected [" + std::to_string(lo) + ", " + std::to_string(hi) +
                 ") at least: " + std::to_string(ghost) + " beyond the owned box)");
    }
    const Dims want = b.stored.size();
    if (viewDims != want) {
        std::ostringstream s;
        s << "the volume view is " << viewDims[0] << "x" << viewDims[1] << "x" << viewDims[2]
          << " (expected Brick::stored's size " << want[0] << "x" << want[1] << "x" << want[2]
          << ")";
        fail(s.str());
    }
}

void checkBrickOptions(const RenderOptions& o) {
    validateOptions(o);
    if (o.method == Method::Fourier || o.method == Method::Spatial)
        throw InputError(std::string("BrickRenderer: Method::") +
                         (o.method == Method::Fourier ? "Fourier" : "Spatial") +
                         " is not yet rendered in bricks (its spectrum is the whole volume's; "
                         "expected Method::Classic or Method::Preintegrated)");
    if (o.backend == Backend::OpenCL)
        throw InputError(
            "BrickRenderer: the OpenCL backend is not yet rendered in bricks (expected "
            "Backend::Cpu)");
}

BrickGrid gridOf(const Brick& b) {
    BrickGrid g;
    for (std::size_t a = 0; a < 3; ++a) {
        g.global[a] = b.global[a];
        g.origin[a] = b.stored.begin[a];
        g.ownBegin[a] = b.owned.begin[a];
        g.ownEnd[a] = b.owned.end[a];
    }
    return g;
}

}  // namespace

int brickGhostLayers() {
    return 3;
}

std::vector<Brick> splitIntoSlabs(const Dims& global, int parts, int ghost) {
    if (global[0] < 1 || global[1] < 1 || global[2] < 1)
        throw InputError("splitIntoSlabs: the volume's dims are not positive");
    if (parts < 1 || parts > global[2])
        throw InputError("splitIntoSlabs: " + std::to_string(parts) +
                         " parts (expected 1 to the volume's " + std::to_string(global[2]) +
                         " slices along z)");
    if (ghost < 0)
        throw InputError("splitIntoSlabs: ghost " + std::to_string(ghost) +
                         " (expected 0 or more layers)");
    std::vector<Brick> bricks(static_cast<std::size_t>(parts));
    for (int p = 0; p < parts; ++p) {
        Brick& b = bricks[std::size_t(p)];
        b.global = global;
        b.owned.end = {global[0], global[1], global[2] * (p + 1) / parts};
        b.owned.begin = {0, 0, global[2] * p / parts};
        b.stored = b.owned;
        b.stored.begin[2] = std::max<int64_t>(0, b.owned.begin[2] - ghost);
        b.stored.end[2] = std::min<int64_t>(global[2], b.owned.end[2] + ghost);
    }
    return bricks;
}

std::vector<int> compositingOrder(const std::vector<Brick>& bricks, const View& view,
                                  const Vec3d& spacing) {
    std::vector<int> order(bricks.size());
    std::iota(order.begin(), order.end(), 0);
    if (bricks.empty()) return order;
    const Dims& g = bricks.front().global;
    const ShearWarp sw = factorize(viewMatrix(view, g, spacing), g, spacing);
    // A ray of the intermediate image moves by (-si, -sj) in (i, j) per slice; front to back is
    // k up when slice 0 is in front. A point's depth along the rays sorts convex slabs.
    const double s = sw.frontIsK0 ? 1 : -1;
    std::vector<double> depth(bricks.size());
    for (std::size_t b = 0; b < bricks.size(); ++b) {
        const Box& o = bricks[b].owned;
        Vec3 c;
        for (int a = 0; a < 3; ++a)
            c[a] = 0.5 * double(o.begin[std::size_t(a)] + o.end[std::size_t(a)]);
        const Vec3 ijk = sw.toIJK(c);
        depth[b] = s * (ijk[2] - sw.si * ijk[0] - sw.sj * ijk[1]);
    }
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return depth[std::size_t(a)] < depth[std::size_t(b)]; });
    return order;
}

struct BrickRenderer::Impl {
    Brick brick;
    RenderOptions options;
    std::variant<std::unique_ptr<ClassicRenderer>, std::unique_ptr<PreintegratedRenderer>> r;
};

BrickRenderer::BrickRenderer(const VolumeView& voxels, const Brick& brick,
                             const RenderOptions& options)
    : impl_(std::make_unique<Impl>()) {
    checkBrickOptions(options);
    if (voxels.empty()) throw InputError("BrickRenderer: the volume view is empty (no data)");
    checkBrick(brick, voxels.dims());
    impl_->brick = brick;
    impl_->options = options;
    const BrickGrid grid = gridOf(brick);
    guarded("reading the volume", [&] {
        if (options.method == Method::Classic)
            impl_->r = std::make_unique<ClassicRenderer>(voxels, options.threads, &grid);
        else
            impl_->r = std::make_unique<PreintegratedRenderer>(voxels, options.threads, &grid);
    });
}

BrickRenderer::~BrickRenderer() = default;

const Brick& BrickRenderer::brick() const {
    return impl_->brick;
}
const RenderOptions& BrickRenderer::options() const {
    return impl_->options;
}

void BrickRenderer::renderLayer(const TransferFunction& tf, const View& view, Image& layer,
                                RenderStats* stats) {
    checkView(view);
    guarded("rendering", [&] {
        std::visit([&](auto& r) { r->render(tf, view, impl_->options, layer, stats); }, impl_->r);
    });
}

void compositeBehind(Image& front, const Image& behind) {
    if (front.width() != behind.width() || front.height() != behind.height())
        throw InputError("compositeBehind: images of " + std::to_string(front.width()) + "x" +
                         std::to_string(front.height()) + " and " + std::to_string(behind.width()) +
                         "x" + std::to_string(behind.height()) + " (expected the same size)");
    float* f = front.pixels().data();
    const float* b = behind.pixels().data();
    const std::size_t n = front.pixels().size();
    for (std::size_t p = 0; p < n; p += 4) {
        const float t = 1.0f - f[p + 3];
        if (!(t > 0)) continue;
        for (std::size_t c = 0; c < 4; ++c) f[p + c] += t * b[p + c];
    }
}

Image warpIntermediate(const Image& intermediate, const View& view, const Dims& global,
                       const Vec3d& spacing, const RenderOptions& options) {
    checkView(view);
    const ShearWarp sw = factorize(viewMatrix(view, global, spacing), global, spacing);
    if (intermediate.width() != sw.interWidth || intermediate.height() != sw.interHeight)
        throw InputError(
            "warpIntermediate: the intermediate image is " + std::to_string(intermediate.width()) +
            "x" + std::to_string(intermediate.height()) + " (expected the view's " +
            std::to_string(sw.interWidth) + "x" + std::to_string(sw.interHeight) + ")");
    Image out;
    guarded("warping", [&] {
        out = warpImage(intermediate, sw, view.width, view.height, options.warp,
                        resolveThreads(options.threads));
    });
    return out;
}

double ertBrickBound(double t) {
    if (!(t < 1)) return 0;
    return std::min(1.0, 1 - t);
}

}  // namespace fsw
