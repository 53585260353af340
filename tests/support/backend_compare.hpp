// CPU against OpenCL in the tests: one renderer (shared stacks, tables and spectra) renders a
// view on both backends (renderOnBothBackends, testing/renderer_traits.hpp, which fsw-bench
// backends times); the intermediate and final images must agree within the renderer's
// tolerance and the frame geometry exactly.
#pragma once
#include <gtest/gtest.h>

#include <string>

#include "support/opencl_test.hpp"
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

}  // namespace fsw::test
