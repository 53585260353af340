// Checks of RenderOptions and View in the library's own terms (validateOptions in
// fsw/renderer.hpp), shared by makeRenderer and the renderers themselves.
#pragma once
#include "fsw/render.hpp"

namespace fsw {

// Refuses what the Fourier and spatial methods cannot do on OpenCL yet (InputError).
void checkFourierBackend(const RenderOptions& options);

// Refuses an image size outside 1..16384, angles that are not finite, a zoom that is not
// positive and finite (InputError naming the field).
void checkView(const View& view);

}  // namespace fsw
