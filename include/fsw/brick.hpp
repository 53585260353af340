// Sort-last parallel rendering: a volume split into bricks, each rendered on its own (a rank of
// an MPI job such as fsw-mpi, a thread, another machine) into a layer of the whole volume's
// intermediate image; the layers composited front to back (compositeBehind, in the order of
// compositingOrder) and warped once (warpIntermediate) are the image that one renderer of the
// whole volume gives, within float rounding (early ray termination off; with it on, within
// ertBrickBound).
//
//   std::vector<fsw::Brick> bricks = fsw::splitIntoSlabs(dims, P, fsw::brickGhostLayers());
//   fsw::VolumeFile file = fsw::VolumeFile::open(path);        // the header alone where it can
//   fsw::Volume mine = file.readBox(bricks[rank].stored);      // this rank's voxels
//   fsw::BrickRenderer r(fsw::VolumeView(..., wholeRange), bricks[rank], options);
//   r.renderLayer(tf, view, layer);                             // then composite, then warp
//
// Methods: classic and pre-integrated on the CPU. The Fourier and spatial methods (whose
// spectrum is the whole volume's) and the OpenCL backend are refused with a "not yet" error.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "fsw/export.hpp"
#include "fsw/image.hpp"
#include "fsw/render.hpp"
#include "fsw/volume.hpp"
#include "fsw/volume_io.hpp"
#include "fsw/volume_view.hpp"

namespace fsw {

// Voxels [begin, end) along x, y and z, in the whole volume's indices.
struct FSW_API Box {
    std::array<int64_t, 3> begin{0, 0, 0}, end{0, 0, 0};
    Dims size() const { return {end[0] - begin[0], end[1] - begin[1], end[2] - begin[2]}; }
    bool empty() const { return end[0] <= begin[0] || end[1] <= begin[1] || end[2] <= begin[2]; }
};

// One part of a volume of dims `global`: the voxels whose samples it renders (`owned`), and the
// voxels its renderer holds (`stored`: owned and, where owned does not reach the volume's
// edge, ghost layers for interpolation, gradients and slabs). The owned boxes of a split
// partition the volume.
struct FSW_API Brick {
    Dims global{0, 0, 0};
    Box owned, stored;
};

// Ghost layers a brick needs on each side where it does not reach the volume's edge: 3 (one
// for the bilinear taps, one for the central-difference gradients, one for the back slice of a
// pre-integrated slab sheared by up to a voxel).
FSW_API int brickGhostLayers();

// `parts` slabs along z, their owned slices as even as possible (front to back in z), each
// stored box widened by `ghost` slices within the volume. Throws InputError when parts is not
// in [1, dims z] or ghost < 0.
FSW_API std::vector<Brick> splitIntoSlabs(const Dims& global, int parts, int ghost);

// The bricks' indices front to back for a view of the whole volume with `spacing`: their
// layers are composited in this order. Valid for bricks whose owned boxes are the slabs of
// one axis (splitIntoSlabs), any view.
FSW_API std::vector<int> compositingOrder(const std::vector<Brick>& bricks, const View& view,
                                          const Vec3d& spacing);

// Renders a brick's own samples, on the whole volume's slice grid, into a layer: the whole
// volume's intermediate image (premultiplied RGBA, interWidth x interHeight of its
// factorization), not warped. The view's range must be the whole volume's (normalization is
// the same in every brick); NanPolicy::Transparent takes NaN as its low end, as a whole-volume
// renderer does. Early ray termination acts within the brick.
// Ownership and threads: as fsw::Renderer (fsw/renderer.hpp): the voxels are read once at
// construction; one BrickRenderer is not re-entrant, distinct ones may render at once.
class FSW_API BrickRenderer {
  public:
    // Throws InputError when the view's dims are not brick.stored's size, the boxes do not nest
    // (owned within stored within the volume, owned not empty), a stored box lacks the ghost
    // layers (brickGhostLayers) where owned stops short of the volume's edge, the options are
    // invalid (validateOptions), or they ask for what bricks do not do yet: Method::Fourier or
    // Method::Spatial ("not yet"), the OpenCL backend ("not yet").
    BrickRenderer(const VolumeView& voxels, const Brick& brick, const RenderOptions& options);
    ~BrickRenderer();
    BrickRenderer(const BrickRenderer&) = delete;
    BrickRenderer& operator=(const BrickRenderer&) = delete;

    // `layer` is resized to the intermediate image and its memory reused between frames.
    // RenderStats: the brick's own figures (warpMs 0).
    void renderLayer(const TransferFunction& tf, const View& view, Image& layer,
                     RenderStats* stats = nullptr);
    const Brick& brick() const;
    const RenderOptions& options() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// Composites `behind` under `front`, pixel by pixel: front += (1 - front alpha) behind
// (premultiplied RGBA). Throws InputError when the sizes differ.
FSW_API void compositeBehind(Image& front, const Image& behind);

// The view's image of an intermediate image of the whole volume (a classic or pre-integrated
// layer, or layers composited): the warp of options.warp on options.threads. Throws InputError
// when its size is not the factorization's interWidth x interHeight.
FSW_API Image warpIntermediate(const Image& intermediate, const View& view, const Dims& global,
                               const Vec3d& spacing, const RenderOptions& options);

// With early ray termination at threshold t < 1, each channel of an intermediate image
// composited from bricks differs from the whole volume's by at most 1 - t: the bricks composite
// every sample the whole renderer does (a brick's own opacity reaches t no sooner than the
// whole ray's), and what they add after the whole renderer stops weighs at most its remaining
// transmittance 1 - t. 0 for t = 1 (off); up to float rounding.
FSW_API double ertBrickBound(double ertThreshold);

// A volume file opened to read boxes of it. Read in place, each box alone: raw files, NRRD
// (raw encoding, one data file, no line skip), NIfTI-1/-2 .nii without scaling (scl_slope 0 or
// 1, no intercept) and MetaImage files not compressed. Every other file (gzip or other
// compression, scaled NIfTI, VolPack .den, DICOM, TIFF) is read whole at open (readsInPlace()
// false) and boxes are copied out of it.
// Errors as readVolume (fsw/volume_io.hpp).
class FSW_API VolumeFile {
  public:
    static VolumeFile open(const std::string& path, const RawLayout* raw = nullptr,
                           const ReadOptions& options = {});
    VolumeFile(VolumeFile&&) noexcept;
    VolumeFile& operator=(VolumeFile&&) noexcept;
    ~VolumeFile();

    const std::string& path() const;
    const Dims& dims() const;
    ScalarType type() const;
    const Vec3d& spacing() const;
    bool readsInPlace() const;
    const ReadInfo& info() const;  // frames and components (nanVoxels: left 0, see readBox)
    // The voxels of `box` (dims box.size(), the file's spacing), with the range of the box's
    // own finite samples ({0, 0} when all are NaN: check with a VolumeView's nanCount before
    // taking the union of boxes' ranges); NaN samples are kept as NaN (a VolumeView with
    // NanPolicy::Transparent takes them as the whole range's low end, as readVolume's fill does),
    // Inf is refused. Throws InputError naming the file when the box is empty or not within dims(),
    // or the data is truncated.
    Volume readBox(const Box& box) const;

  private:
    struct Impl;
    explicit VolumeFile(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace fsw
