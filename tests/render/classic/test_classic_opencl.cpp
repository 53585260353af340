// The classic shear-warp on OpenCL against the CPU backend: the kernels repeat the CPU's
// arithmetic operation for operation (no FMA contraction), so the images must agree to float
// rounding. Skips (with a message) when the ICD loader finds no OpenCL device in this process.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <set>

#include "fsw/generators.hpp"
#include "render/classic/classic_renderer.hpp"
#include "support/backend_compare.hpp"
#include "support/test_views.hpp"

using namespace fsw;

namespace {

class OpenCLClassic : public test::OpenCLBackendTest {};

}  // namespace

TEST_F(OpenCLClassic, MarschnerLobbMatchesCpuOnEveryAxisWithAndWithoutShading) {
    const Volume vol = MarschnerLobbField::standard(41).sample();
    ClassicRenderer r(vol);
    test::BackendSweep<ClassicRenderer> sweep;
    for (const char* tfName : {"ml-iso", "grey-ramp"}) {
        const TransferFunction tf = TransferFunction::preset(tfName);
        for (const test::AzEl& ae : test::kBackendViews)
            for (bool shading : {false, true})
                for (WarpFilter wf : {WarpFilter::Bilinear, WarpFilter::CatmullRom}) {
                    RenderOptions o;
                    o.shading.enabled = shading;
                    o.warp = wf;
                    o.skipEmpty = !shading;  // both: skipping must not change the image
                    char what[160];
                    std::snprintf(what, sizeof what, "%s az %g el %g shading %d warp %s", tfName,
                                  ae.az, ae.el, int(shading),
                                  wf == WarpFilter::Bilinear ? "bilinear" : "catmull-rom");
                    sweep.compare(r, tf, test::viewOf(ae, 72, 64), o, what);
                }
    }
    EXPECT_EQ(sweep.axes, (std::set<int>{0, 1, 2})) << "the views must cover all principal axes";
    sweep.report("Marschner-Lobb 41^3");
}

TEST_F(OpenCLClassic, NonCubicAnisotropicVolumeAndTerminationSettingsMatchCpu) {
    // I, J, K all different on every axis, anisotropic spacing, a zoomed non-square image.
    const Volume vol = test::anisotropicSphere();
    ClassicRenderer r(vol);
    const TransferFunction tf({{0.0, 1.0, 0.6, 0.2, 0.0},
                               {0.3, 1.0, 0.6, 0.2, 0.0},
                               {0.6, 0.3, 0.8, 1.0, 0.35},
                               {1.0, 0.9, 0.9, 0.9, 0.6}});
    test::BackendSweep<ClassicRenderer> sweep;
    for (const test::AzEl& ae : test::kBackendViews)
        for (double ert : {1.0, 0.99, 0.5}) {
            RenderOptions o;
            o.ertThreshold = ert;
            o.shading.enabled = true;
            o.skipEmpty = false;
            char what[120];
            std::snprintf(what, sizeof what, "sphere az %g el %g ert %g", ae.az, ae.el, ert);
            sweep.compare(r, tf, test::rolledZoomedView(ae), o, what);
        }
    EXPECT_EQ(sweep.axes, (std::set<int>{0, 1, 2}));
    sweep.report("sphere 30x22x17");
}

// Devices without fp64 compute the warp coordinates and the shading in float: the images then
// differ by float rounding of those (alpha is computed identically, so early ray termination
// decides the same): 1e-4 still holds.
TEST_F(OpenCLClassic, FloatOnlyPathMatchesCpu) {
    setenv("FSW_OPENCL_FP32", "1", 1);
    const Volume vol = MarschnerLobbField::standard(41).sample();
    ClassicRenderer r(vol);
    const TransferFunction tf = TransferFunction::preset("ml-iso");
    test::BackendSweep<ClassicRenderer> sweep;
    for (const test::AzEl& ae : test::kBackendViews) {
        RenderOptions o;
        o.shading.enabled = true;
        char what[120];
        std::snprintf(what, sizeof what, "float path az %g el %g", ae.az, ae.el);
        sweep.compare(r, tf, test::viewOf(ae, 64, 64), o, what);
    }
    unsetenv("FSW_OPENCL_FP32");
    sweep.report("float-only path");
}

TEST_F(OpenCLClassic, NoSuchDeviceIsAnInputError) {
    test::expectNoSuchDeviceIsAnInputError<ClassicRenderer>();
}
