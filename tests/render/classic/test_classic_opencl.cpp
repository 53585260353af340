// The classic shear-warp on OpenCL against the CPU backend: the kernels repeat the CPU's
// arithmetic operation for operation (no FMA contraction), so the images must agree to float
// rounding. Skips (with a message) when the ICD loader finds no OpenCL device in this process.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <set>

#include "fsw/error.hpp"
#include "fsw/generators.hpp"
#include "render/classic/classic_renderer.hpp"
#include "support/backend_compare.hpp"
#include "support/test_views.hpp"

using namespace fsw;

namespace {

using test::compareBackends;

class OpenCLClassic : public test::OpenCLBackendTest {};

using test::AzEl;
// Principal axes z, x, y and two oblique views (both compositing orders).
const AzEl kViews[] = {{0, 0}, {90, 15}, {25, 80}, {200, -35}, {-40, 30}};

}  // namespace

TEST_F(OpenCLClassic, MarschnerLobbMatchesCpuOnEveryAxisWithAndWithoutShading) {
    const Volume vol = MarschnerLobbField::standard(41).sample();
    ClassicRenderer r(vol);
    std::set<int> axes;
    double worst = 0;
    for (const char* tfName : {"ml-iso", "grey-ramp"}) {
        const TransferFunction tf = TransferFunction::preset(tfName);
        for (const AzEl& ae : kViews)
            for (bool shading : {false, true})
                for (WarpFilter wf : {WarpFilter::Bilinear, WarpFilter::CatmullRom}) {
                    const View view = test::viewOf(ae, 72, 64);
                    RenderOptions o;
                    o.shading.enabled = shading;
                    o.warp = wf;
                    o.skipEmpty = !shading;  // both: skipping must not change the image
                    char what[160];
                    std::snprintf(what, sizeof what, "%s az %g el %g shading %d warp %s", tfName,
                                  ae.az, ae.el, int(shading),
                                  wf == WarpFilter::Bilinear ? "bilinear" : "catmull-rom");
                    int axis = -1;
                    worst = std::max(worst, compareBackends(r, tf, view, o, what, &axis));
                    axes.insert(axis);
                }
    }
    EXPECT_EQ(axes, (std::set<int>{0, 1, 2})) << "the views must cover all principal axes";
    std::printf("[ OpenCL   ] Marschner-Lobb 41^3: max |CPU - OpenCL| = %.3g (tolerance %.0e)\n",
                worst, test::kSliceBackendTolerance.maxError);
}

TEST_F(OpenCLClassic, NonCubicAnisotropicVolumeAndTerminationSettingsMatchCpu) {
    // I, J, K all different on every axis, anisotropic spacing, a zoomed non-square image.
    Volume vol = SphereField({30, 22, 17}, 7.0, 1.5).sample();
    vol.setSpacing({1.0, 0.7, 1.6});
    ClassicRenderer r(vol);
    const TransferFunction tf({{0.0, 1.0, 0.6, 0.2, 0.0},
                               {0.3, 1.0, 0.6, 0.2, 0.0},
                               {0.6, 0.3, 0.8, 1.0, 0.35},
                               {1.0, 0.9, 0.9, 0.9, 0.6}});
    double worst = 0;
    std::set<int> axes;
    for (const AzEl& ae : kViews)
        for (double ert : {1.0, 0.99, 0.5}) {
            View view;
            view.azimuth = ae.az;
            view.elevation = ae.el;
            view.roll = 10;
            view.zoom = 1.7;
            view.width = 50;
            view.height = 38;
            RenderOptions o;
            o.ertThreshold = ert;
            o.shading.enabled = true;
            o.skipEmpty = false;
            char what[120];
            std::snprintf(what, sizeof what, "sphere az %g el %g ert %g", ae.az, ae.el, ert);
            int axis = -1;
            worst = std::max(worst, compareBackends(r, tf, view, o, what, &axis));
            axes.insert(axis);
        }
    EXPECT_EQ(axes, (std::set<int>{0, 1, 2}));
    std::printf("[ OpenCL   ] sphere 30x22x17: max |CPU - OpenCL| = %.3g\n", worst);
}

// Devices without fp64 compute the warp coordinates and the shading in float: the images then
// differ by float rounding of those (alpha is computed identically, so early ray termination
// decides the same): 1e-4 still holds.
TEST_F(OpenCLClassic, FloatOnlyPathMatchesCpu) {
    setenv("FSW_OPENCL_FP32", "1", 1);
    const Volume vol = MarschnerLobbField::standard(41).sample();
    ClassicRenderer r(vol);
    const TransferFunction tf = TransferFunction::preset("ml-iso");
    double worst = 0;
    for (const AzEl& ae : kViews) {
        const View view = test::viewOf(ae, 64, 64);
        RenderOptions o;
        o.shading.enabled = true;
        char what[120];
        std::snprintf(what, sizeof what, "float path az %g el %g", ae.az, ae.el);
        worst = std::max(worst, compareBackends(r, tf, view, o, what));
    }
    unsetenv("FSW_OPENCL_FP32");
    std::printf("[ OpenCL   ] float-only path: max |CPU - OpenCL| = %.3g\n", worst);
}

TEST_F(OpenCLClassic, NoSuchDeviceIsAnInputError) {
    const Volume vol = SphereField({8, 8, 8}, 3.0).sample();
    ClassicRenderer r(vol);
    RenderOptions o;
    o.backend = Backend::OpenCL;
    o.device = int(listOpenCLDevices().size()) + 5;
    View view;
    view.width = view.height = 8;
    EXPECT_THROW(r.render(TransferFunction::preset("grey-ramp"), view, o), InputError);
}
