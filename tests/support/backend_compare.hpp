// CPU against OpenCL in the tests: one renderer (shared stacks, tables and spectra) renders a
// view on both backends (renderOnBothBackends, testing/renderer_traits.hpp, which fsw-bench
// backends times); the intermediate and final images must agree within the renderer's
// tolerance and the frame geometry exactly. And the scenes the slice renderers' OpenCL tests
// share.
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <set>
#include <string>

#include "fsw/error.hpp"
#include "fsw/generators.hpp"
#include "support/opencl_test.hpp"
#include "support/test_views.hpp"
#include "testing/renderer_traits.hpp"

namespace fsw::test {

// `d` within `tolerance`; `what` names the case and the image.
inline void expectWithin(const ImageDifference& d, const BackendTolerance& tolerance,
                         const std::string& what) {
    EXPECT_TRUE(d.sameSize) << what << ": the sizes differ";
    EXPECT_LE(d.maxError, tolerance.maxError)
        << what << " r g b a diff " << d.channelMax[0] << " " << d.channelMax[1] << " "
        << d.channelMax[2] << " " << d.channelMax[3];
    if (tolerance.rmse > 0) {
        EXPECT_LE(d.rmse, tolerance.rmse) << what << " rmse";
    }
}

// The checks of one comparison made with `o`: both images within the renderer's tolerance, a
// non-empty image, the same slices (and for the slice renderers the same intermediate size
// and, without empty-space skipping, the same samples).
template <typename Renderer>
void expectBackendsAgree(const BackendComparison<Renderer>& c, const RenderOptions& o,
                         const std::string& what) {
    using Traits = RendererTraits<Renderer>;
    EXPECT_EQ(c.opencl.intermediate.width(), c.cpu.intermediate.width()) << what;
    EXPECT_EQ(c.opencl.intermediate.height(), c.cpu.intermediate.height()) << what;
    expectWithin(c.intermediate, Traits::tolerance, what + " (intermediate)");
    expectWithin(c.image, Traits::tolerance, what + " (final)");
    EXPECT_GT(imageSum(c.cpu.image), 1.0) << what << ": an empty image proves nothing";
    EXPECT_EQ(c.opencl.stats.slices, c.cpu.stats.slices) << what;
    if constexpr (Traits::sliceStats) {
        EXPECT_EQ(c.opencl.stats.interWidth, c.cpu.stats.interWidth) << what;
        EXPECT_EQ(c.opencl.stats.interHeight, c.cpu.stats.interHeight) << what;
        if (!o.skipEmpty) {
            EXPECT_EQ(c.opencl.stats.samples, c.cpu.stats.samples) << what;
        }
    }
}

// Renders `view` on both backends with `r` and checks the images; returns the larger max
// difference. `axis`: where given, the frame's principal axis.
template <typename Renderer>
double compareBackends(Renderer& r, const TransferFunction& tf, const View& view,
                       const RenderOptions& o, const std::string& what, int* axis = nullptr) {
    const BackendComparison<Renderer> c = renderOnBothBackends(r, r, tf, view, o);
    expectBackendsAgree(c, o, what);
    if (axis) *axis = c.principalAxis;
    return c.maxError();
}

// The worst difference and the principal axes over a series of comparisons.
template <typename Renderer>
struct BackendSweep {
    double worst = 0;
    std::set<int> axes;

    void compare(Renderer& r, const TransferFunction& tf, const View& view, const RenderOptions& o,
                 const std::string& what) {
        int axis = -1;
        worst = std::max(worst, compareBackends(r, tf, view, o, what, &axis));
        axes.insert(axis);
    }
    // Prints the worst difference over the scene `what` and the renderer's tolerance.
    void report(const char* what) const {
        std::printf("[ OpenCL   ] %s: max |CPU - OpenCL| = %.3g (tolerance %.0e)\n", what, worst,
                    RendererTraits<Renderer>::tolerance.maxError);
    }
};

// The OpenCL tests' views: principal axes z, x, y and two oblique views (both compositing
// orders).
inline constexpr AzEl kBackendViews[] = {{0, 0}, {90, 15}, {25, 80}, {200, -35}, {-40, 30}};

// I, J, K all different on every axis, anisotropic spacing.
inline Volume anisotropicSphere() {
    Volume vol = SphereField({30, 22, 17}, 7.0, 1.5).sample();
    vol.setSpacing({1.0, 0.7, 1.6});
    return vol;
}

// Rolled, zoomed, a non-square image.
inline View rolledZoomedView(const AzEl& ae) {
    View view = viewOf(ae, 50, 38);
    view.roll = 10;
    view.zoom = 1.7;
    return view;
}

// An OpenCL device index past the last device is an InputError.
template <typename Renderer>
void expectNoSuchDeviceIsAnInputError() {
    const Volume vol = SphereField({8, 8, 8}, 3.0).sample();
    Renderer r(vol);
    RenderOptions o;
    o.backend = Backend::OpenCL;
    o.device = int(listOpenCLDevices().size()) + 5;
    View view;
    view.width = view.height = 8;
    EXPECT_THROW(r.render(TransferFunction::preset("grey-ramp"), view, o), InputError);
}

}  // namespace fsw::test
