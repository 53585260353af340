// The renderer tests' shared scenes: transfer functions, the homogeneous box (a volume of one
// value, whose opacity along a ray is analytic) and the geometry of its central ray.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "fsw/math.hpp"
#include "fsw/transfer_function.hpp"
#include "fsw/view.hpp"
#include "fsw/volume.hpp"
#include "support/test_views.hpp"

namespace fsw::test {

// One colour and opacity for every value.
inline TransferFunction constantTF(double r, double g, double b, double a) {
    return TransferFunction({{0.0, r, g, b, a}, {1.0, r, g, b, a}});
}

// White, opacity = normalized value: only exact zeros are transparent.
inline TransferFunction opacityRamp() {
    return TransferFunction({{0.0, 1, 1, 1, 0.0}, {1.0, 1, 1, 1, 1.0}});
}

// A semi-transparent TF with colour variation and a transparent low range (so that
// empty-space skipping has something to skip).
inline TransferFunction colourRampTF() {
    return TransferFunction({{0.0, 0.1, 0.2, 0.9, 0.0},
                             {0.3, 0.1, 0.2, 0.9, 0.0},
                             {0.5, 0.9, 0.6, 0.2, 0.15},
                             {0.7, 1.0, 0.9, 0.8, 0.6},
                             {1.0, 1.0, 1.0, 1.0, 0.8}});
}

// Transparent below 0.3, a faint warm colour above: for smooth volumes (Gaussian blobs).
inline TransferFunction smoothTF() {
    return TransferFunction(
        {{0.0, 1.0, 0.6, 0.3, 0.0}, {0.3, 1.0, 0.6, 0.3, 0.0}, {1.0, 0.9, 0.9, 1.0, 0.2}});
}

// n^3 voxels of 255 (normalized 1), 8-bit, with physical spacing `spacing`.
inline Volume constantVolume(int n, const Vec3d& spacing) {
    Volume v({n, n, n}, ScalarType::UInt8, spacing);
    for (int64_t i = 0; i < v.voxelCount(); ++i) v.setValueAt(i, 255);
    v.setRange(0, 255);
    return v;
}

// The viewing direction in world (physical) coordinates: the eye's z axis.
inline Vec3 viewDirection(const View& view) {
    const Mat4 R = viewRotation(view);
    return {R.m[2][0], R.m[2][1], R.m[2][2]};
}

// Chord length, in physical units, of the ray along the physical direction `dir` through the
// centre of a box `extent` voxels wide on every axis (physical spacing sp): extent n for the
// cell box [-0.5, n - 0.5]^3, n - 1 for the sample hull [0, n - 1]^3.
inline double centralChord(double extent, const Vec3d& sp, const Vec3& dir) {
    const Vec3 d = normalize(dir);
    double t = 1e300;
    for (int a = 0; a < 3; ++a)
        if (std::abs(d[a]) > 1e-12) t = std::min(t, 0.5 * extent * sp[a] / std::abs(d[a]));
    return 2 * t;
}

// The homogeneous box: kBoxSize^3 voxels of one value, kBoxOpacity per unit length of the
// smallest spacing, seen from every side (every principal axis, both compositing orders,
// oblique, near the poles) on kBoxImage x kBoxImage pixels.
constexpr int kBoxSize = 33;
constexpr double kBoxOpacity = 0.04;
constexpr int kBoxImage = 65;  // the central ray at pixel (32, 32)

// The box's transfer function: white, kBoxOpacity.
inline TransferFunction boxTF() {
    return constantTF(1, 1, 1, kBoxOpacity);
}

// The box's extinction per unit length: -log(1 - kBoxOpacity).
inline double boxExtinction() {
    return -std::log(1 - kBoxOpacity);
}

// One view of the box.
struct BoxView {
    const Vec3d& spacing;
    double unit;  // the smallest spacing: the length kBoxOpacity refers to
    const View& view;

    // The central ray's chord through a box `extent` voxels wide (see centralChord), in units.
    double chord(double extent) const {
        return centralChord(extent, spacing, viewDirection(view)) / unit;
    }
    std::string what() const {
        return "azimuth " + std::to_string(view.azimuth) + " elevation " +
               std::to_string(view.elevation) + " spacing " + std::to_string(spacing[1]);
    }
};

// Calls check(renderer, box view) for every view of the box with isotropic and with
// anisotropic spacing, one Renderer per spacing.
template <typename Renderer, typename Check>
void forEachBoxView(Check check) {
    for (const Vec3d& sp : {Vec3d{1, 1, 1}, Vec3d{1, 0.7, 1.6}}) {
        const Volume vol = constantVolume(kBoxSize, sp);
        Renderer r(vol);
        const double unit = std::min({sp[0], sp[1], sp[2]});
        for (const AzEl& ae : {AzEl{0, 0},
                               {30, 10},
                               {-65, 20},
                               {120, -35},
                               {95, 50},
                               {10, 80},
                               {200, -70},
                               {45, 35.26}}) {
            const View view = viewOf(ae, kBoxImage, kBoxImage);
            check(r, BoxView{sp, unit, view});
        }
    }
}

}  // namespace fsw::test
