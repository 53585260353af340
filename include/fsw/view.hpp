// A view: parallel projection of a volume onto an image of width x height pixels.
#pragma once
#include <optional>

#include "fsw/export.hpp"
#include "fsw/math.hpp"
#include "fsw/volume.hpp"

namespace fsw {

struct FSW_API View {
    // Rotation of the volume in degrees, applied azimuth (about the vertical axis) first,
    // then elevation (about the horizontal axis), then roll (about the viewing axis).
    // All zero: the viewer looks along -z of the volume, x to the right, y up.
    double azimuth = 0, elevation = 0, roll = 0;
    // 1: the volume's bounding sphere just fits the smaller image side.
    double zoom = 1;
    int width = 512, height = 512;
    // When set, replaces the rotation: a 4x4 rotation (or any affine) applied to the
    // centred physical volume coordinates before the zoom and the image translation.
    std::optional<Mat4> matrix;
};

// M_view: maps object voxel coordinates (x, y, z) (sample (i, j, k) at (i, j, k)) to image
// coordinates (pixel column, pixel row (y down), depth growing away from the viewer).
// Physical spacing is folded in.
FSW_API Mat4 viewMatrix(const View& view, const Dims& dims, const Vec3d& spacing);

// Rotation part alone (world -> eye, eye: x right, y up, z toward the viewer).
FSW_API Mat4 viewRotation(const View& view);

// A view whose rotation turns the object-space `direction` toward the viewer (eye z), with
// object y as close to up as it can be (object x when `direction` is along y); e.g. (1, 1, 1)
// for the thesis's standard setup. Throws InputError for a zero or non-finite direction.
FSW_API View viewAlong(const Vec3& direction, int width, int height);

}  // namespace fsw
