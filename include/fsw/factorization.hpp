// The shear-warp factorization of a parallel view (design.md §2): principal axis,
// permutation to standard object space (i, j, k), shear, translation, warp, compositing
// order and intermediate image size.
#pragma once
#include <array>

#include "fsw/export.hpp"
#include "fsw/math.hpp"
#include "fsw/volume.hpp"

namespace fsw {

struct FSW_API ShearWarp {
    int principalAxis = 2;             // 0 = x, 1 = y, 2 = z
    std::array<int, 3> perm{0, 1, 2};  // object axis of i, j, k: (i,j,k) = (p[perm[0]], ...)
    Dims permDims{0, 0, 0};            // I, J, K
    Vec3d permSpacing{1, 1, 1};        // physical spacing along i, j, k
    Mat4 mPrime;                       // M' = M_view * P^-1 (maps (i, j, k) to image)
    double si = 0, sj = 0;             // shear per slice
    double ti = 0, tj = 0;             // translation to the intermediate image's corner
    bool frontIsK0 = true;             // slice k = 0 is nearest to the viewer
    int interWidth = 0, interHeight = 0;
    // Warp (sheared object space (u, v) -> image (x, y)): x = w[0][0] u + w[0][1] v + w[0][2].
    std::array<std::array<double, 3>, 2> warp{};

    // Slice k's offset on the intermediate image: u = i + offsetI(k).
    double offsetI(double k) const { return si * k + ti; }
    double offsetJ(double k) const { return sj * k + tj; }
    // Sample distance between adjacent slices along a ray, in voxel units (unit slices).
    double sampleDistanceVoxels() const;
    // Same in physical units (spacing folded in).
    double sampleDistancePhysical() const;
    // Shear: (i, j, k) -> (u, v) on the intermediate image.
    std::array<double, 2> shear(const Vec3& ijk) const;
    // Warp: (u, v) -> image (x, y).
    std::array<double, 2> applyWarp(double u, double v) const;
    // Inverse warp: image (x, y) -> (u, v).
    std::array<double, 2> inverseWarp(double x, double y) const;
    // The inverse warp's coefficients {a00, a01, a10, a11, b0, b1}:
    // u = a00 x + a01 y + b0, v = a10 x + a11 y + b1.
    std::array<double, 6> inverseWarpAffine() const;
    // Permutes object coordinates (x, y, z) to (i, j, k) and back.
    Vec3 toIJK(const Vec3& xyz) const;
    Vec3 toXYZ(const Vec3& ijk) const;
};

// Viewing direction in object space (cross product of the first two rows of M), not
// normalized.
FSW_API Vec3 viewDirection(const Mat4& m);

// Factorizes M_view for a volume of `dims` with `spacing`. Throws Error when the view is
// degenerate (singular projection).
FSW_API ShearWarp factorize(const Mat4& mView, const Dims& dims, const Vec3d& spacing);

}  // namespace fsw
