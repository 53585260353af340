// The analytic reference: a brute-force ray caster over a Field (a volume given as a
// function with an analytic gradient). Same view, transfer function, shading and
// compositing model as the shear-warp renderers, with a very fine step; its image is the
// yardstick the renderers' errors are measured against.
#pragma once
#include "fsw/export.hpp"
#include "fsw/generators.hpp"
#include "fsw/render.hpp"

namespace fsw {

struct FSW_API ReferenceOptions {
    // Ray step in units of the finest voxel spacing.
    double step = 0.05;
    Shading shading;
    int threads = 0;
};

// Casts one ray per output pixel through the sample hull [0, n - 1]^3 of the field's grid
// (the region the shear-warp renderers sample), evaluating value and gradient analytically.
// The value is normalized with the field's known range (or [0, 1]).
FSW_API Image renderReference(const Field& field, const TransferFunction& tf, const View& view,
                              const ReferenceOptions& options);

}  // namespace fsw
