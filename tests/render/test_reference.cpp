// The analytic reference ray caster: known answers, and the classic renderer converging
// to it on smooth data.
#include <gtest/gtest.h>

#include <cmath>

#include "fsw/reference_raycaster.hpp"
#include "render/classic/classic_renderer.hpp"
#include "support/scenes.hpp"
#include "support/test_views.hpp"

using namespace fsw;

TEST(Reference, ConstantFieldOpacityIsAnalyticChordOpacity) {
    const int n = 21;
    const ConstantField f({n, n, n});
    const double a = 0.05, tau = -std::log(1 - a);
    const TransferFunction tf = test::constantTF(1, 1, 1, a);
    for (double az : {0.0, 25.0, 60.0}) {
        const View view = test::viewOf({az, 15}, 41, 41);
        ReferenceOptions o;
        const Image img = renderReference(f, tf, view, o);
        // Chord of the centre ray through the box [0, n - 1]^3.
        const double L = test::centralChord(n - 1, {1, 1, 1}, test::viewDirection(view));
        EXPECT_NEAR(img.at(20, 20)[3], 1 - std::exp(-tau * L), 1e-5) << az;
        EXPECT_EQ(img.at(0, 0)[3], 0.0f);
    }
}

TEST(Reference, ClassicConvergesToReferenceOnASmoothBlob) {
    const GaussianField g({40, 40, 40}, 7.0);
    const Volume vol = g.sample();
    const TransferFunction tf(
        {{0.0, 1.0, 0.6, 0.3, 0.0}, {0.2, 1.0, 0.6, 0.3, 0.0}, {1.0, 0.9, 0.9, 1.0, 0.15}});
    const View view = test::viewOf({30, 20}, 64, 64);
    ReferenceOptions ro;
    ro.shading.enabled = true;
    const Image ref = renderReference(g, tf, view, ro);
    ClassicRenderer r(vol);
    RenderOptions o;
    o.shading.enabled = true;
    o.ertThreshold = 1.0;
    const ImageDiff d = compareImages(r.render(tf, view, o), ref);
    // Bilinear slices at one sample per voxel on a smooth field: small but non-zero error.
    RecordProperty("rmse", std::to_string(d.rmse));
    RecordProperty("max_error", std::to_string(d.maxError));
    EXPECT_LT(d.rmse, 0.002) << "psnr " << d.psnr;  // measured 3.6e-4
    EXPECT_LT(d.maxError, 0.03);                    // measured 0.012
}
