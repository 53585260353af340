// The pre-integrated shear-warp on OpenCL against the CPU backend: the kernel repeats the
// CPU's arithmetic operation for operation (no FMA contraction), so the images must agree to
// float rounding. Skips (with a message) when the ICD loader finds no OpenCL device.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <set>

#include "fsw/error.hpp"
#include "fsw/generators.hpp"
#include "render/preintegrated/preintegrated_renderer.hpp"
#include "support/backend_compare.hpp"
#include "support/test_views.hpp"

using namespace fsw;

namespace {

using test::compareBackends;

class OpenCLPreintegrated : public test::OpenCLBackendTest {};

using test::AzEl;
const AzEl kViews[] = {{0, 0}, {90, 15}, {25, 80}, {200, -35}, {-40, 30}};

}  // namespace

TEST_F(OpenCLPreintegrated, MatchesCpuOnEveryAxisForEveryLookupAndCorrection) {
    const Volume vol = MarschnerLobbField::standard(41).sample();
    PreintegratedRenderer r(vol);
    std::set<int> axes;
    double worst = 0;
    const TransferFunction tf({{0.0, 0.1, 0.2, 0.9, 0.0},
                               {0.3, 0.1, 0.2, 0.9, 0.0},
                               {0.5, 0.9, 0.6, 0.2, 0.15},
                               {0.7, 1.0, 0.9, 0.8, 0.6},
                               {1.0, 1.0, 1.0, 1.0, 0.8}});
    for (const AzEl& ae : kViews)
        for (const bool shading : {false, true})
            for (const TableLookup lk : {TableLookup::Nearest, TableLookup::Bilinear})
                for (const bool oc : {true, false}) {
                    const View view = test::viewOf(ae, 72, 64);
                    RenderOptions o;
                    o.shading.enabled = shading;
                    o.warp = shading ? WarpFilter::CatmullRom : WarpFilter::Bilinear;
                    o.skipEmpty = !shading;  // both: skipping must not change the image
                    o.preintegrated.lookup = lk;
                    o.preintegrated.opacityCorrection = oc;
                    o.preintegrated.buffer = oc ? PreintegratedOptions::Buffer::Slice
                                                : PreintegratedOptions::Buffer::Image;
                    char what[160];
                    std::snprintf(what, sizeof what, "az %g el %g shading %d %s %s", ae.az, ae.el,
                                  int(shading), lk == TableLookup::Nearest ? "NN" : "BL",
                                  oc ? "OC" : "NC");
                    int axis = -1;
                    worst = std::max(worst, compareBackends(r, tf, view, o, what, &axis));
                    axes.insert(axis);
                }
    EXPECT_EQ(axes, (std::set<int>{0, 1, 2})) << "the views must cover all principal axes";
    std::printf("[ OpenCL   ] PI Marschner-Lobb 41^3: max |CPU - OpenCL| = %.3g (tolerance %.0e)\n",
                worst, test::kSliceBackendTolerance.maxError);
}

TEST_F(OpenCLPreintegrated, AnisotropicVolumeTerminationAndFloatPathMatchCpu) {
    Volume vol = SphereField({30, 22, 17}, 7.0, 1.5).sample();
    vol.setSpacing({1.0, 0.7, 1.6});
    const TransferFunction tf = TransferFunction::preset("iso-peak");
    double worst = 0;
    for (const bool fp32 : {false, true}) {
        if (fp32) setenv("FSW_OPENCL_FP32", "1", 1);
        PreintegratedRenderer r(vol);  // reads FSW_OPENCL_FP32 on its first OpenCL frame
        for (const AzEl& ae : kViews)
            for (const double ert : {1.0, 0.5}) {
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
                o.preintegrated.lookup = TableLookup::Bilinear;
                char what[120];
                std::snprintf(what, sizeof what, "sphere az %g el %g ert %g fp32 %d", ae.az, ae.el,
                              ert, int(fp32));
                worst = std::max(worst, compareBackends(r, tf, view, o, what));
            }
        if (fp32) unsetenv("FSW_OPENCL_FP32");
    }
    std::printf("[ OpenCL   ] PI sphere 30x22x17: max |CPU - OpenCL| = %.3g\n", worst);
}

TEST_F(OpenCLPreintegrated, NoSuchDeviceIsAnInputError) {
    const Volume vol = SphereField({8, 8, 8}, 3.0).sample();
    PreintegratedRenderer r(vol);
    RenderOptions o;
    o.backend = Backend::OpenCL;
    o.device = int(listOpenCLDevices().size()) + 5;
    View view;
    view.width = view.height = 8;
    EXPECT_THROW(r.render(TransferFunction::preset("grey-ramp"), view, o), InputError);
}
