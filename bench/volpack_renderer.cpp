// VolPack behind fsw's view conventions (see volpack_renderer.hpp).
//
// VolPack's view (vp_view.c): object voxel p -> prematrix (p - n / 2) / maxdim -> VP_MODEL ->
// VP_VIEW -> VP_PROJECT (vpWindow) -> viewport x = W / 2 (x_clip + 1), y = H / 2 (y_clip + 1),
// pixel centres at integers and image row 0 at y = 0 (the bottom of the view). fsw's
// viewMatrix: x = (W - 1) / 2 + s e_x, row = (H - 1) / 2 - s e_y with e = R diag(spacing)
// (p - (n - 1) / 2) and s = zoom min(W, H) / |diag|. So the model matrix is
//   T(-h_x / W, -h_y / H, 0) R diag(spacing) T(0.5 / maxdim)
// (the object shift moves VolPack's centre n / 2 to fsw's (n - 1) / 2, the world shift its
// image centre W / 2 to (W - 1) / 2, half a pixel), the window is +-h with h_x = W / (2 s
// maxdim), and image() flips the rows. fsw's rotation R is used as is: vpRotate(VP_Y_AXIS,
// -a) is fsw's azimuth a (VolPack's rotation matrices turn the other way).
#include "volpack_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "fsw/error.hpp"
#include "fsw/math.hpp"
#include "util/timer.hpp"

extern "C" {
#include <volpack.h>
}

namespace fsw::bench {

struct VolPackRenderer::Context {
    vpContext* vpc = nullptr;
    ~Context() {
        if (vpc) vpDestroyContext(vpc);
    }
};

namespace {

void check(vpContext* vpc, vpResult r, const char* call) {
    if (r != VP_OK)
        throw Error(std::string("VolPack: ") + call +
                    " failed: " + vpGetErrorString(vpGetError(vpc)));
}

}  // namespace

VolPackRenderer::VolPackRenderer(std::vector<uint8_t> voxels, const Dims& dims,
                                 const Vec3d& spacing, const std::array<float, 256>& opacity,
                                 double minOpacity, double maxRayOpacity)
    : ctx_(std::make_unique<Context>()),
      scalars_(std::move(voxels)),
      dims_(dims),
      spacing_(spacing),
      opacity_(opacity) {
    for (int a = 0; a < 3; ++a)
        if (dims[a] < 2 || dims[a] > VP_MAX_VOLUME_DIM)
            throw InputError("VolPack: volume dims must be 2.." +
                             std::to_string(VP_MAX_VOLUME_DIM) + " per axis (got " +
                             std::to_string(dims[a]) + ")");
    if (int64_t(scalars_.size()) != dims[0] * dims[1] * dims[2])
        throw Error("VolPack: voxel buffer does not match the dims");
    ctx_->vpc = vpCreateContext();
    vpContext* vpc = ctx_->vpc;
    if (!vpc) throw Error("VolPack: vpCreateContext failed");
    const int nx = int(dims[0]), ny = int(dims[1]), nz = int(dims[2]);
    // Voxel: a 2-byte shading-table index (VolPack's lookup shader wants a 2-byte field,
    // normally an encoded normal; always 0 here) and the 8-bit scalar it classifies.
    constexpr int kBytes = 3;
    raw_.assign(scalars_.size() * kBytes, 0);
    for (std::size_t i = 0; i < scalars_.size(); ++i) raw_[i * kBytes + 2] = scalars_[i];
    check(vpc, vpSetVolumeSize(vpc, nx, ny, nz), "vpSetVolumeSize");
    check(vpc, vpSetVoxelSize(vpc, kBytes, 2, 1, 1), "vpSetVoxelSize");
    check(vpc, vpSetVoxelField(vpc, 0, 2, 0, 0), "vpSetVoxelField(colour index)");
    check(vpc, vpSetVoxelField(vpc, 1, 1, 2, 255), "vpSetVoxelField(scalar)");
    check(vpc,
          vpSetRawVoxels(vpc, raw_.data(), int(raw_.size()), kBytes, kBytes * nx, kBytes * nx * ny),
          "vpSetRawVoxels");
    check(vpc,
          vpSetClassifierTable(vpc, 0, 1, opacity_.data(), int(sizeof(float) * opacity_.size())),
          "vpSetClassifierTable");
    // No shading: every voxel's colour is white (VolPack's colours are on a 0..255 scale).
    colour_ = 255.0f;
    check(vpc, vpSetLookupShader(vpc, 1, 1, 0, &colour_, int(sizeof colour_), 0, nullptr, 0),
          "vpSetLookupShader");
    check(vpc, vpSetd(vpc, VP_MIN_VOXEL_OPACITY, minOpacity), "vpSetd(VP_MIN_VOXEL_OPACITY)");
    check(vpc, vpSetd(vpc, VP_MAX_RAY_OPACITY, maxRayOpacity), "vpSetd(VP_MAX_RAY_OPACITY)");
    Timer t;
    check(vpc, vpClassifyVolume(vpc), "vpClassifyVolume");
    classifyMs_ = t.ms();
}

VolPackRenderer::~VolPackRenderer() = default;

void VolPackRenderer::render(const View& view) {
    vpContext* vpc = ctx_->vpc;
    const int W = view.width, H = view.height;
    if (W != width_ || H != height_) {
        width_ = W;
        height_ = H;
        pixels_.assign(std::size_t(W) * H * 2, 0);
        check(vpc, vpSetImage(vpc, pixels_.data(), W, H, W * 2, VP_LUMINANCEA), "vpSetImage");
    }
    // fsw's scale (view.cpp): pixels per physical unit.
    double diag2 = 0;
    for (int a = 0; a < 3; ++a)
        diag2 += std::pow(double(std::max<int64_t>(dims_[a] - 1, 1)) * spacing_[a], 2);
    const double s = view.zoom * std::min(W, H) / std::sqrt(diag2);
    const double maxdim = double(std::max({dims_[0], dims_[1], dims_[2]}));
    const double hx = W / (2 * s * maxdim), hy = H / (2 * s * maxdim);
    const double depth = 2 * std::sqrt(diag2) / maxdim + 1;  // beyond the bounding sphere

    check(vpc, vpCurrentMatrix(vpc, VP_PROJECT), "vpCurrentMatrix(VP_PROJECT)");
    check(vpc, vpIdentityMatrix(vpc), "vpIdentityMatrix");
    check(vpc, vpWindow(vpc, VP_PARALLEL, -hx, hx, -hy, hy, -depth, depth), "vpWindow");
    check(vpc, vpCurrentMatrix(vpc, VP_VIEW), "vpCurrentMatrix(VP_VIEW)");
    check(vpc, vpIdentityMatrix(vpc), "vpIdentityMatrix");

    const double half = 0.5 / maxdim;
    const Mat4 model = Mat4::translation(-hx / W, -hy / H, 0) * viewRotation(view) *
                       Mat4::scale(spacing_[0], spacing_[1], spacing_[2]) *
                       Mat4::translation(half, half, half);
    vpMatrix4 m;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) m[r][c] = model.m[std::size_t(r)][std::size_t(c)];
    check(vpc, vpCurrentMatrix(vpc, VP_MODEL), "vpCurrentMatrix(VP_MODEL)");
    check(vpc, vpSetMatrix(vpc, m), "vpSetMatrix");
    check(vpc, vpRenderClassifiedVolume(vpc), "vpRenderClassifiedVolume");
}

Image VolPackRenderer::image() const {
    Image out(width_, height_);
    for (int y = 0; y < height_; ++y) {
        const uint8_t* src = &pixels_[std::size_t(height_ - 1 - y) * std::size_t(width_) * 2];
        for (int x = 0; x < width_; ++x) {
            float* p = out.at(x, y);
            const float grey = src[2 * x] / 255.0f, alpha = src[2 * x + 1] / 255.0f;
            p[0] = p[1] = p[2] = grey;
            p[3] = alpha;
        }
    }
    return out;
}

}  // namespace fsw::bench
