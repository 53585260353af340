// Classic shear-warp renderer on scenes with known answers.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "fsw/generators.hpp"
#include "render/classic/classic_renderer.hpp"
#include "render/preintegrated/preintegrated_renderer.hpp"
#include "support/coded_taps.hpp"
#include "support/noisy_block.hpp"
#include "support/scenes.hpp"
#include "support/test_views.hpp"
#include "testing/renderer_traits.hpp"

using namespace fsw;

TEST(Classic, HomogeneousBoxOpacityIsAnalyticForManyViews) {
    const double tau = test::boxExtinction();
    test::forEachBoxView<ClassicRenderer>([&](ClassicRenderer& r, const test::BoxView& box) {
        RenderOptions o;
        o.ertThreshold = 1.0;
        const Image img = r.render(test::boxTF(), box.view, o);
        // The samples fill the cell box [-0.5, n - 0.5]^3 along the central ray.
        const double expected = 1 - std::exp(-tau * box.chord(test::kBoxSize));
        EXPECT_NEAR(img.at(32, 32)[3], expected, 2e-4) << box.what();
    });
}

TEST(Classic, ConstantColourSurvivesCompositingAndWarp) {
    const Volume vol = MarschnerLobbField::standard(41).sample();
    ClassicRenderer r(vol);
    const TransferFunction tf({{0.0, 0.2, 0.6, 0.9, 0.0},
                               {0.4, 0.2, 0.6, 0.9, 0.0},
                               {0.7, 0.2, 0.6, 0.9, 0.3},
                               {1.0, 0.2, 0.6, 0.9, 0.3}});
    for (WarpFilter wf : {WarpFilter::Bilinear, WarpFilter::CatmullRom}) {
        const View view = test::viewOf({25, -40}, 96, 96);
        RenderOptions o;
        o.warp = wf;
        const Image img = r.render(tf, view, o);
        int checked = 0;
        for (int y = 0; y < img.height(); ++y)
            for (int x = 0; x < img.width(); ++x) {
                const float* p = img.at(x, y);
                if (p[3] < 0.05f) continue;
                ++checked;
                EXPECT_NEAR(p[0] / p[3], 0.2, 1e-4);
                EXPECT_NEAR(p[1] / p[3], 0.6, 1e-4);
                EXPECT_NEAR(p[2] / p[3], 0.9, 1e-4);
            }
        EXPECT_GT(checked, 1000);
    }
}

TEST(Classic, FrontSlabOccludesBackSlabOnEveryAxisAndSide) {
    // Two opaque slabs of different colour along each axis; the one nearer the viewer (by
    // the view matrix's depth, not by the renderer's logic) must be what the centre shows.
    const int n = 32;
    const TransferFunction tf({{0.0, 0, 0, 0, 0},
                               {0.2, 1, 0, 0, 0},
                               {0.25, 1, 0, 0, 1},
                               {0.3, 1, 0, 0, 0},
                               {0.7, 0, 1, 0, 0},
                               {0.75, 0, 1, 0, 1},
                               {0.8, 0, 1, 0, 0},
                               {1.0, 0, 0, 0, 0}});
    struct Case {
        int axis;
        double az, el;
    };
    const Case cases[] = {{2, 0, 0},  {2, 180, 0}, {2, 20, 15}, {2, 160, -25},
                          {0, 90, 0}, {0, -90, 0}, {0, 70, 20}, {0, -110, -30},
                          {1, 0, 90}, {1, 0, -90}, {1, 30, 70}, {1, 200, -65}};
    for (const Case& c : cases) {
        Volume vol({n, n, n}, ScalarType::Float32);
        for (int z = 0; z < n; ++z)
            for (int y = 0; y < n; ++y)
                for (int x = 0; x < n; ++x) {
                    const int p[3] = {x, y, z};
                    vol.setValueAt(vol.index(x, y, z), p[c.axis] < n / 2 ? 0.25 : 0.75);
                }
        vol.setRange(0, 1);
        const View view = test::viewOf({c.az, c.el}, 63, 63);
        ClassicRenderer r(vol);
        const Image img = r.render(tf, view, RenderOptions{});
        const Mat4 M = viewMatrix(view, vol.dims(), vol.spacing());
        Vec3 lowC{15.5, 15.5, 15.5}, highC = lowC;
        lowC[c.axis] = 7.5;
        highC[c.axis] = 23.5;
        const bool lowInFront = M.apply(lowC)[2] < M.apply(highC)[2];
        const float* p = img.at(31, 31);
        EXPECT_GT(p[3], 0.95f);
        if (lowInFront) {
            EXPECT_GT(p[0], 0.9f) << "axis " << c.axis << " az " << c.az << " el " << c.el;
            EXPECT_LT(p[1], 0.1f) << "axis " << c.axis << " az " << c.az << " el " << c.el;
        } else {
            EXPECT_GT(p[1], 0.9f) << "axis " << c.axis << " az " << c.az << " el " << c.el;
            EXPECT_LT(p[0], 0.1f) << "axis " << c.axis << " az " << c.az << " el " << c.el;
        }
    }
}

TEST(Classic, ImageIsIdenticalAcrossThreadCountsAndSkipping) {
    const Volume vol = MarschnerLobbField::standard(41).sample();
    ClassicRenderer r(vol);
    const TransferFunction tf = TransferFunction::preset("ml-iso");
    const View view = test::viewOf({37, 21}, 128, 128);
    RenderOptions o;
    o.shading.enabled = true;
    o.threads = 1;
    const Image ref = r.render(tf, view, o);
    for (int t : {2, 3, 5}) {
        o.threads = t;
        EXPECT_EQ(r.render(tf, view, o).pixels(), ref.pixels()) << t << " threads";
    }
    o.skipEmpty = false;
    EXPECT_EQ(r.render(tf, view, o).pixels(), ref.pixels()) << "without empty-space skipping";
}

TEST(Classic, EarlyTerminationChangesOpacityByLessThanItsThreshold) {
    const Volume vol = MarschnerLobbField::standard(41).sample();
    ClassicRenderer r(vol);
    const TransferFunction tf = TransferFunction::preset("grey-ramp");
    View view;
    view.azimuth = 10;
    view.width = view.height = 64;
    RenderOptions o;
    o.warp = WarpFilter::Bilinear;  // a convex warp keeps the per-pixel bound
    o.ertThreshold = 1.0;
    const Image full = r.render(tf, view, o);
    o.ertThreshold = 0.95;
    const Image ert = r.render(tf, view, o);
    double maxDiff = 0;
    for (std::size_t i = 3; i < full.pixels().size(); i += 4)
        maxDiff = std::max(maxDiff, double(std::abs(full.pixels()[i] - ert.pixels()[i])));
    EXPECT_LE(maxDiff, 0.05 + 1e-5);
}

TEST(Classic, HeadlightShadingBrightestWhereTheSurfaceFacesTheViewer) {
    const Volume vol = SphereField({48, 48, 48}, 16, 1.0).sample();
    ClassicRenderer r(vol);
    const TransferFunction tf({{0.0, 0.5, 0.5, 0.5, 0},
                               {0.45, 0.5, 0.5, 0.5, 0},
                               {0.5, 0.5, 0.5, 0.5, 1},
                               {1.0, 0.5, 0.5, 0.5, 1}});
    View view;
    view.azimuth = 15;
    view.width = view.height = 95;
    view.zoom = 1.0;
    RenderOptions o;
    o.shading.enabled = true;
    const Image img = r.render(tf, view, o);
    const float* c = img.at(47, 47);
    ASSERT_GT(c[3], 0.99f);
    // Facing the light: ambient + diffuse = 1, plus specular 0.3 -> 0.8 for grey 0.5.
    EXPECT_NEAR(c[0] / c[3], 0.5 * (o.shading.ambient + o.shading.diffuse) + o.shading.specular,
                0.03);
    // Near the silhouette (radius 16 voxels of a 48-voxel volume's ~83-voxel diagonal on 95
    // pixels): the normal is almost perpendicular to the view, darker.
    const double pxPerVoxel = 95.0 / std::sqrt(3.0 * 47 * 47);
    const int edge = 47 + int(15.0 * pxPerVoxel);
    const float* e = img.at(edge, 47);
    ASSERT_GT(e[3], 0.5f);
    EXPECT_LT(e[0] / e[3], 0.6 * c[0] / c[3]);
}

TEST(Classic, RampFromZeroSkipsZeroVoxelsWithTheSameImage) {
    // Zero background around a noisy block: a ramp from 0 (opacity = value) leaves exactly the
    // zero voxels transparent, and skipping them (visible block runs) must change nothing.
    const Volume vol = test::noisyBlock({37, 30, 23}, {9, 5, 6}, {27, 24, 17}, 7);
    ClassicRenderer r(vol);
    const TransferFunction tf = test::opacityRamp();
    for (const test::AzEl& ae : {test::AzEl{0, 0}, {70, 10}, {20, 75}, {200, -30}}) {
        const View view = test::viewOf(ae, 80, 80);
        RenderOptions o;
        o.threads = 1;
        o.skipEmpty = false;
        RenderStats all, skipped;
        const Image ref = r.render(tf, view, o, &all);
        o.skipEmpty = true;
        for (int t : {1, 2, 3}) {
            o.threads = t;
            EXPECT_EQ(r.render(tf, view, o, &skipped).pixels(), ref.pixels())
                << "az " << ae.az << " el " << ae.el << ", " << t << " threads";
        }
        EXPECT_LT(skipped.samples, all.samples / 2) << "az " << ae.az << " el " << ae.el;
        EXPECT_GT(skipped.samples, 0);
    }
}

// Rendering into a kept image (the animation-loop form) gives the same pixels as the
// returning form, for a frame after a different view and after a different size.
TEST(Classic, RenderIntoAKeptImageEqualsTheReturnedImage) {
    const Volume vol = MarschnerLobbField::standard(24).sample();
    const TransferFunction tf = TransferFunction::preset("ml-iso");
    ClassicRenderer r(vol);
    PreintegratedRenderer p(vol);
    RenderOptions o;
    o.shading.enabled = true;
    Image kept, keptPi;
    for (const int size : {48, 48, 40}) {
        for (const double az : {10.0, 75.0}) {
            View v;
            v.azimuth = az;
            v.width = v.height = size;
            r.render(tf, v, o, kept);
            p.render(tf, v, o, keptPi);
            EXPECT_EQ(kept.width(), size);
            EXPECT_TRUE(kept.pixels() == r.render(tf, v, o).pixels()) << az << " " << size;
            EXPECT_TRUE(keptPi.pixels() == p.render(tf, v, o).pixels()) << az << " " << size;
        }
    }
}

// Coded taps (an 8-bit volume's codes interpolated, then normalized) against float taps: the
// same image within float rounding without early termination; with it, a pixel may cross the
// threshold one sample earlier or later, which changes it by less than 1 - threshold. The
// skipping stays exact (the same image without it), and the coded path did run (some pixel
// differs in the last bits, where `differs`). Returns the largest differences without and
// with termination.
template <typename Renderer>
std::array<double, 2> codedAgainstFloatTaps(const RenderOptions& base, bool differs = true) {
    const Volume noisy = test::noisyBlock({37, 30, 23}, {7, 4, 5}, {29, 25, 18}, 11);
    EXPECT_EQ(noisy.type(), ScalarType::UInt8);
    // The same block on a background of 3, the range [3, 151]: code 3 must normalize to 0
    // exactly (the ramp's transparent end), codes above 151 beyond 1.
    Volume raised = noisy;
    for (int64_t i = 0; i < raised.voxelCount(); ++i)
        raised.bytes()[i] = uint8_t(std::min(255, raised.bytes()[i] + 3));
    raised.setRange(3, 151);
    const TransferFunction tf({{0.0, 0.2, 0.6, 1.0, 0.0}, {1.0, 1.0, 0.8, 0.3, 0.6}});
    double maxExact = 0, maxErt = 0;
    bool anyDifference = false;
    for (const Volume* vol : {&noisy, static_cast<const Volume*>(&raised)})
        for (const double az : {0.0, 37.0, 100.0, 215.0})
            for (const bool shade : {false, true})
                for (const double ert : {1.0, 0.95}) {
                    const View view = test::viewOf({az, 20}, 80, 80);
                    RenderOptions o = base;
                    o.shading.enabled = shade;
                    o.ertThreshold = ert;
                    Image floats, coded, codedNoSkip;
                    {
                        test::CodedTaps off(false);
                        floats = Renderer(*vol).render(tf, view, o);
                    }
                    {
                        test::CodedTaps on(true);
                        Renderer r(*vol);
                        coded = r.render(tf, view, o);
                        RenderOptions noSkip = o;
                        noSkip.skipEmpty = false;
                        codedNoSkip = r.render(tf, view, noSkip);
                    }
                    EXPECT_TRUE(coded.pixels() == codedNoSkip.pixels()) << az << " " << shade;
                    const double d = test::maxAbsDiff(coded, floats);
                    anyDifference |= d > 0;
                    (ert < 1 ? maxErt : maxExact) = std::max(ert < 1 ? maxErt : maxExact, d);
                }
    if (differs) {
        EXPECT_TRUE(anyDifference);
    }
    return {maxExact, maxErt};
}

TEST(Classic, CodedTapsGiveTheFloatTapImageWithinRounding) {
    const std::array<double, 2> d = codedAgainstFloatTaps<ClassicRenderer>({});
    EXPECT_LT(d[0], 1e-6);  // 3.0e-7 measured (2.4e-7 with termination)
    EXPECT_LT(d[1], 0.05);
}

// The pre-integrated renderer's coded taps: with the bilinear table lookup the image moves
// as the scalars do, within rounding; with the nearest lookup a scalar on a cell boundary may
// take the neighbouring entry, one table step of the transfer function (none did here: the
// nearest images were equal).
TEST(Preintegrated, CodedTapsGiveTheFloatTapImageWithinRounding) {
    RenderOptions bilinear;
    bilinear.preintegrated.lookup = TableLookup::Bilinear;
    const std::array<double, 2> b = codedAgainstFloatTaps<PreintegratedRenderer>(bilinear);
    const std::array<double, 2> n = codedAgainstFloatTaps<PreintegratedRenderer>({}, false);
    std::printf("[ coded    ] pre-integrated: bilinear %.2e (ERT %.2e), nearest %.2e (ERT %.2e)\n",
                b[0], b[1], n[0], n[1]);
    EXPECT_LT(b[0], 1e-5);
    EXPECT_LT(b[1], 0.05);
    EXPECT_LT(n[0], 0.02);
    EXPECT_LT(n[1], 0.05);
}
