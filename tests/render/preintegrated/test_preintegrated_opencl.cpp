// The pre-integrated shear-warp on OpenCL against the CPU backend: the kernel repeats the
// CPU's arithmetic operation for operation (no FMA contraction), so the images must agree to
// float rounding. Skips (with a message) when the ICD loader finds no OpenCL device.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <set>

#include "fsw/generators.hpp"
#include "render/preintegrated/preintegrated_renderer.hpp"
#include "support/backend_compare.hpp"
#include "support/scenes.hpp"
#include "support/test_views.hpp"

using namespace fsw;

namespace {

class OpenCLPreintegrated : public test::OpenCLBackendTest {};

}  // namespace

TEST_F(OpenCLPreintegrated, MatchesCpuOnEveryAxisForEveryLookupAndCorrection) {
    const Volume vol = MarschnerLobbField::standard(41).sample();
    PreintegratedRenderer r(vol);
    test::BackendSweep<PreintegratedRenderer> sweep;
    const TransferFunction tf = test::colourRampTF();
    for (const test::AzEl& ae : test::kBackendViews)
        for (const bool shading : {false, true})
            for (const TableLookup lk : {TableLookup::Nearest, TableLookup::Bilinear})
                for (const bool oc : {true, false}) {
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
                    sweep.compare(r, tf, test::viewOf(ae, 72, 64), o, what);
                }
    EXPECT_EQ(sweep.axes, (std::set<int>{0, 1, 2})) << "the views must cover all principal axes";
    sweep.report("PI Marschner-Lobb 41^3");
}

TEST_F(OpenCLPreintegrated, AnisotropicVolumeTerminationAndFloatPathMatchCpu) {
    const Volume vol = test::anisotropicSphere();
    const TransferFunction tf = TransferFunction::preset("iso-peak");
    test::BackendSweep<PreintegratedRenderer> sweep;
    for (const bool fp32 : {false, true}) {
        if (fp32) setenv("FSW_OPENCL_FP32", "1", 1);
        PreintegratedRenderer r(vol);  // reads FSW_OPENCL_FP32 on its first OpenCL frame
        for (const test::AzEl& ae : test::kBackendViews)
            for (const double ert : {1.0, 0.5}) {
                RenderOptions o;
                o.ertThreshold = ert;
                o.shading.enabled = true;
                o.skipEmpty = false;
                o.preintegrated.lookup = TableLookup::Bilinear;
                char what[120];
                std::snprintf(what, sizeof what, "sphere az %g el %g ert %g fp32 %d", ae.az, ae.el,
                              ert, int(fp32));
                sweep.compare(r, tf, test::rolledZoomedView(ae), o, what);
            }
        if (fp32) unsetenv("FSW_OPENCL_FP32");
    }
    sweep.report("PI sphere 30x22x17");
}

TEST_F(OpenCLPreintegrated, NoSuchDeviceIsAnInputError) {
    test::expectNoSuchDeviceIsAnInputError<PreintegratedRenderer>();
}
