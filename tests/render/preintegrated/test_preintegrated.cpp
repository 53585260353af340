// Pre-integrated shear-warp renderer (CPU): buffer slices, table lookups, opacity correction,
// early ray termination, empty-space skipping and threads against each other, a homogeneous
// box against the analytic opacity, and a thin iso-shell against the reference ray caster
// next to the classic renderer.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>

#include "fsw/generators.hpp"
#include "fsw/reference_raycaster.hpp"
#include "render/classic/classic_renderer.hpp"
#include "render/preintegrated/preintegrated_renderer.hpp"
#include "render/preintegrated/preintegrated_table.hpp"
#include "support/cli.hpp"
#include "support/scenes.hpp"
#include "support/temp_dir.hpp"
#include "support/test_views.hpp"
#include "testing/renderer_traits.hpp"

using namespace fsw;

namespace {

using test::AzEl;
// Principal axes z, x, y, oblique views, both compositing orders.
const AzEl kViews[] = {{0, 0}, {90, 15}, {25, 80}, {200, -35}, {-40, 30}, {135, 45}};

}  // namespace

TEST(Preintegrated, TableViewMatchesTheTablesOwnLookup) {
    const PreintegrationTable t = buildPreintegrationTable(test::colourRampTF(), 1.3, 64);
    const TableView tv(t);
    for (int i = 0; i <= 40; ++i)
        for (int j = 0; j <= 40; ++j) {
            const float sf = -0.05f + 1.1f * float(i) / 40, sb = -0.05f + 1.1f * float(j) / 40;
            float a[4], b[4];
            tv.nearest(sf, sb, a);
            t.lookup(sf, sb, TableLookup::Nearest, b);
            for (int c = 0; c < 4; ++c) EXPECT_EQ(a[c], b[c]) << sf << " " << sb;
            tv.bilinear(sf, sb, a);
            t.lookup(sf, sb, TableLookup::Bilinear, b);
            for (int c = 0; c < 4; ++c) EXPECT_NEAR(a[c], b[c], 1e-6) << sf << " " << sb;
        }
}

TEST(Preintegrated, RepeatedOpacityCorrectionEqualsCorrectForLength) {
    const PreintegrationTable t = buildPreintegrationTable(test::colourRampTF(), 1.0, 64);
    const std::vector<double> logT = logTransmittance(t);
    PreintegrationTable out;
    for (const double d : {1.0, 1.2247, 1.7320508, 0.5}) {
        correctForLength(t, logT, d, 2, out);
        const PreintegrationTable ref = correctForLength(t, d, 1);
        EXPECT_EQ(out.size, ref.size);
        EXPECT_EQ(out.length, ref.length);
        EXPECT_TRUE(out.rgba == ref.rgba) << "length " << d;
    }
}

TEST(Preintegrated, ZeroRangesAreExact) {
    const PreintegrationTable t = buildPreintegrationTable(test::colourRampTF(), 1.0, 64);
    const ZeroRanges z(t);
    // The TF is transparent below 0.3: the range [0, 0.25] must be, anything reaching past
    // 0.3 must not.
    EXPECT_TRUE(z.transparent(0.0f, 0.25f));
    EXPECT_FALSE(z.transparent(0.0f, 0.35f));
    EXPECT_FALSE(z.transparent(0.6f, 0.7f));
    // A linear opacity ramp from 0: only exact zeros are transparent.
    const PreintegrationTable r = buildPreintegrationTable(test::opacityRamp(), 1.0, 64);
    const ZeroRanges zr(r);
    EXPECT_TRUE(zr.transparent(0.0f, 0.0f));
    EXPECT_FALSE(zr.transparent(0.0f, 1e-6f));
    EXPECT_FALSE(zr.transparent(0.5f, 0.5f));
    // Whatever it says transparent looks up as zero everywhere in the range.
    for (int a = 0; a < 20; ++a)
        for (int b = a; b < 20; ++b) {
            const float lo = float(a) / 40, hi = float(b) / 40;
            if (!z.transparent(lo, hi)) continue;
            const TableView tv(t);
            for (float sf = lo; sf <= hi; sf += 0.003f)
                for (float sb = lo; sb <= hi; sb += 0.003f) {
                    float c[4];
                    tv.bilinear(sf, sb, c);
                    EXPECT_EQ(c[3], 0.0f);
                }
        }
}

TEST(Preintegrated, SliceAndImageBuffersGiveIdenticalImages) {
    const Volume vol = MarschnerLobbField::standard(41).sample();
    PreintegratedRenderer r(vol);
    const TransferFunction tf = test::colourRampTF();
    for (const bool shade : {false, true})
        for (const double ert : {1.0, 0.95})
            for (const TableLookup lk : {TableLookup::Nearest, TableLookup::Bilinear})
                for (const AzEl& ae : kViews) {
                    const View view = test::viewOf(ae, 80, 80);
                    RenderOptions o;
                    o.shading.enabled = shade;
                    o.ertThreshold = ert;
                    o.preintegrated.lookup = lk;
                    o.preintegrated.buffer = PreintegratedOptions::Buffer::Slice;
                    const Image sb = r.render(tf, view, o);
                    const Image sbInter = r.intermediate();
                    o.preintegrated.buffer = PreintegratedOptions::Buffer::Image;
                    const Image ib = r.render(tf, view, o);
                    EXPECT_GT(test::imageSum(sb), 10.0);
                    EXPECT_TRUE(sb.pixels() == ib.pixels())
                        << "az " << ae.az << " el " << ae.el << " shade " << shade << " ert " << ert
                        << ": max diff " << test::maxAbsDiff(sb, ib);
                    EXPECT_TRUE(sbInter.pixels() == r.intermediate().pixels());
                }
}

TEST(Preintegrated, IdenticalAcrossThreadCountsAndSkipping) {
    const Volume vol = GaussianField({40, 36, 30}, 7.0).sample();
    PreintegratedRenderer r(vol);
    const TransferFunction tf = test::colourRampTF();
    for (const AzEl& ae : kViews) {
        const View view = test::viewOf(ae, 72, 72);
        RenderOptions o;
        o.shading.enabled = true;
        o.threads = 1;
        RenderStats s1;
        const Image one = r.render(tf, view, o, &s1);
        o.threads = 3;
        const Image three = r.render(tf, view, o);
        o.skipEmpty = false;
        RenderStats sAll;
        const Image all = r.render(tf, view, o, &sAll);
        EXPECT_GT(test::imageSum(one), 10.0);
        EXPECT_TRUE(one.pixels() == three.pixels()) << "az " << ae.az << " el " << ae.el;
        EXPECT_TRUE(one.pixels() == all.pixels()) << "az " << ae.az << " el " << ae.el;
        // Skipping must have skipped something (the TF is transparent below 0.3).
        EXPECT_LT(s1.samples, sAll.samples);
    }
}

TEST(Preintegrated, NearestAndBilinearLookupsAreClose) {
    const Volume vol = MarschnerLobbField::standard(41).sample();
    PreintegratedRenderer r(vol);
    const TransferFunction tf = test::colourRampTF();
    for (const AzEl& ae : kViews) {
        const View view = test::viewOf(ae, 96, 96);
        RenderOptions o;
        o.preintegrated.lookup = TableLookup::Nearest;
        const Image nn = r.render(tf, view, o);
        o.preintegrated.lookup = TableLookup::Bilinear;
        const Image bl = r.render(tf, view, o);
        const ImageDiff d = compareImages(nn, bl);
        // Measured: rmse 3.1e-4 .. 6.5e-4, max 4.7e-3 .. 7.9e-3 (256 entries per axis).
        EXPECT_LT(d.rmse, 1.5e-3) << "az " << ae.az << " el " << ae.el;
        EXPECT_LT(d.maxError, 0.02) << "az " << ae.az << " el " << ae.el;
        EXPECT_GT(d.maxError, 0.0);  // they are different lookups
    }
}

TEST(Preintegrated, HomogeneousBoxOpacityIsAnalyticForManyViews) {
    const double tau = test::boxExtinction();
    test::forEachBoxView<PreintegratedRenderer>(
        [&](PreintegratedRenderer& r, const test::BoxView& box) {
            // The slabs span the sample hull [0, n - 1]^3: n - 1 slabs along the centre ray.
            const double L = box.chord(test::kBoxSize - 1);
            for (const TableLookup lk : {TableLookup::Nearest, TableLookup::Bilinear}) {
                RenderOptions o;
                o.ertThreshold = 1.0;
                // Some of these views leave only a few pixels' plateau where the rays cross all
                // slices; Catmull-Rom would overshoot its edge by ~2e-4.
                o.warp = WarpFilter::Bilinear;
                o.preintegrated.lookup = lk;
                const Image img = r.render(test::boxTF(), box.view, o);
                EXPECT_NEAR(img.at(32, 32)[3], 1 - std::exp(-tau * L), 2e-4) << box.what();
                EXPECT_NEAR(r.lastTable().length,
                            r.lastFactorization().sampleDistancePhysical() / box.unit, 1e-12);
                // Without opacity correction every slab counts as unit length.
                o.preintegrated.opacityCorrection = false;
                const Image nc = r.render(test::boxTF(), box.view, o);
                const double slabs = L * box.unit / r.lastFactorization().sampleDistancePhysical();
                EXPECT_NEAR(nc.at(32, 32)[3], 1 - std::exp(-tau * slabs), 2e-4)
                    << box.what() << " slabs " << slabs;
                EXPECT_EQ(r.lastTable().length, 1.0);
            }
        });
}

TEST(Preintegrated, OpacityCorrectionIsTheIdentityForUnitSlabs) {
    // Axis-aligned views of a unit-spacing volume: slabs of length 1, NC == OC.
    const Volume vol = MarschnerLobbField::standard(41).sample();
    PreintegratedRenderer r(vol);
    for (const AzEl& ae : {AzEl{0, 0}, AzEl{90, 0}, AzEl{0, 90}, AzEl{180, 0}}) {
        const View view = test::viewOf(ae, 64, 64);
        RenderOptions o;
        const Image oc = r.render(test::colourRampTF(), view, o);
        o.preintegrated.opacityCorrection = false;
        const Image nc = r.render(test::colourRampTF(), view, o);
        EXPECT_LE(test::maxAbsDiff(oc, nc), 1e-6);
    }
}

TEST(Preintegrated, TableFollowsTheTransferFunction) {
    // One renderer switching transfer functions must render what fresh renderers render.
    const Volume vol = MarschnerLobbField::standard(41).sample();
    const TransferFunction a = test::colourRampTF(), b = TransferFunction::preset("ml-iso");
    View view = test::viewOf({30, 20}, 64, 64);
    RenderOptions o;
    PreintegratedRenderer r(vol);
    const Image ra = r.render(a, view, o), rb = r.render(b, view, o);
    view.azimuth = 31;  // another slab length: the corrected copy is redone
    const Image rb2 = r.render(b, view, o);
    PreintegratedRenderer fa(vol), fb(vol);
    view.azimuth = 30;
    EXPECT_TRUE(ra.pixels() == fa.render(a, view, o).pixels());
    EXPECT_TRUE(rb.pixels() == fb.render(b, view, o).pixels());
    view.azimuth = 31;
    PreintegratedRenderer fb2(vol);
    EXPECT_TRUE(rb2.pixels() == fb2.render(b, view, o).pixels());
    EXPECT_FALSE(ra.pixels() == rb.pixels());
}

TEST(Preintegrated, EarlyTerminationChangesTheImageByLessThanItsThreshold) {
    const Volume vol = MarschnerLobbField::standard(41).sample();
    PreintegratedRenderer r(vol);
    const TransferFunction tf = TransferFunction::preset("iso-solid");
    for (const AzEl& ae : kViews) {
        const View view = test::viewOf(ae, 96, 96);
        RenderOptions o;
        o.ertThreshold = 1.0;
        o.warp = WarpFilter::Bilinear;  // convex weights: the bound carries over
        RenderStats sFull, sErt;
        const Image full = r.render(tf, view, o, &sFull);
        const Image fullInter = r.intermediate();
        o.ertThreshold = 0.95;
        const Image ert = r.render(tf, view, o, &sErt);
        // A terminated ray misses at most 1 - 0.95 of opacity (and no more premultiplied
        // colour, the TF's colour being <= 1).
        EXPECT_LE(test::maxAbsDiff(fullInter, r.intermediate()), 0.05 + 1e-6)
            << "az " << ae.az << " el " << ae.el;
        EXPECT_LE(test::maxAbsDiff(full, ert), 0.05 + 1e-6) << "az " << ae.az << " el " << ae.el;
        EXPECT_LT(sErt.samples, sFull.samples) << "az " << ae.az << " el " << ae.el;
    }
}

TEST(Preintegrated, ThinIsoShellIsClosedWhereTheClassicRendererHasHoles) {
    // A Gaussian blob with a narrow opacity peak at 0.5 (iso-peak: 0.48 .. 0.52) is a thin
    // shell, about 0.6 voxels thick: one point sample per voxel along the ray steps over it
    // in places, the slab integral never does. Measured (128x128, magnify 2, rmse over RGBA
    // against the reference at step 0.02; 3640 pixels inside the silhouette):
    //   az 0 el 0:    classic 0.162 (312 holes), PI bilinear 0.060, nearest 0.061 (0 holes)
    //   az 30 el 20:  classic 0.138 (198 holes), PI bilinear 0.055, nearest 0.055 (0 holes)
    //   az -55 el 40: classic 0.158 (274 holes), PI bilinear 0.047, nearest 0.047 (0 holes)
    const GaussianField field({48, 48, 48}, 9.0);
    const Volume vol = field.sample();
    const TransferFunction tf = TransferFunction::preset("iso-peak");
    ClassicRenderer classic(vol);
    PreintegratedRenderer pre(vol);
    for (const AzEl& ae : {AzEl{0, 0}, AzEl{30, 20}, AzEl{-55, 40}}) {
        View view = test::viewOf(ae, 128, 128);
        view.zoom = 2;
        ReferenceOptions ro;
        ro.step = 0.02;
        const Image ref = renderReference(field, tf, view, ro);
        RenderOptions o;
        const Image ci = classic.render(tf, view, o);
        o.preintegrated.lookup = TableLookup::Bilinear;
        const Image pb = pre.render(tf, view, o);
        o.preintegrated.lookup = TableLookup::Nearest;
        const Image pn = pre.render(tf, view, o);
        const ImageDiff dc = compareImages(ci, ref), db = compareImages(pb, ref),
                        dn = compareImages(pn, ref);
        // Holes: pixels well inside the shell's silhouette (the reference is nearly opaque
        // there) where a renderer shows almost nothing.
        int inside = 0, holesC = 0, holesB = 0, holesN = 0;
        for (int y = 0; y < 128; ++y)
            for (int x = 0; x < 128; ++x) {
                if (ref.at(x, y)[3] < 0.5f) continue;
                ++inside;
                holesC += ci.at(x, y)[3] < 0.1f;
                holesB += pb.at(x, y)[3] < 0.1f;
                holesN += pn.at(x, y)[3] < 0.1f;
            }
        std::printf(
            "az %g el %g: rmse classic %.4f, PI bilinear %.4f, PI nearest %.4f; "
            "inside %d, holes classic %d, PI BL %d, PI NN %d\n",
            ae.az, ae.el, dc.rmse, db.rmse, dn.rmse, inside, holesC, holesB, holesN);
        EXPECT_GT(inside, 2000);
        EXPECT_LT(db.rmse, 0.5 * dc.rmse);  // measured 0.30 .. 0.40 of the classic error
        EXPECT_LT(dn.rmse, 0.5 * dc.rmse);
        EXPECT_GT(holesC, 100);
        EXPECT_EQ(holesB, 0);
        EXPECT_EQ(holesN, 0);
    }
}

TEST(Preintegrated, ShadingStaysWithinAlphaAndLightsTheShell) {
    const GaussianField field({40, 40, 40}, 8.0);
    const Volume vol = field.sample();
    PreintegratedRenderer r(vol);
    const TransferFunction tf = TransferFunction::preset("iso-peak");
    const View view = test::viewOf({20, 10}, 96, 96);
    RenderOptions o;
    o.shading.enabled = true;
    o.warp = WarpFilter::Bilinear;
    const Image img = r.render(tf, view, o);
    ReferenceOptions ro;
    ro.shading = o.shading;
    ro.step = 0.02;
    const Image ref = renderReference(field, tf, view, ro);
    for (std::size_t i = 0; i < img.pixels().size(); i += 4) {
        const float* p = &img.pixels()[i];
        for (int c = 0; c < 3; ++c) EXPECT_LE(p[c], p[3] + 1e-6f);
    }
    const ImageDiff d = compareImages(img, ref);
    std::printf("shaded shell: rmse vs reference %.4f\n", d.rmse);
    EXPECT_LT(d.rmse, 0.05);
}

TEST(Preintegrated, OneCallEntryPointAndMethodName) {
    EXPECT_EQ(parseMethod("preintegrated"), Method::Preintegrated);
    const Volume vol = MarschnerLobbField::standard(41).sample();
    View view;
    view.width = view.height = 48;
    RenderOptions o;
    o.method = Method::Preintegrated;
    RenderStats st;
    const Image a = render(vol, test::colourRampTF(), view, o, &st);
    PreintegratedRenderer r(vol);
    EXPECT_TRUE(a.pixels() == r.render(test::colourRampTF(), view, o).pixels());
    EXPECT_EQ(st.slices, 41);
    EXPECT_GT(st.samples, 0);
}

TEST(Preintegrated, CommandLineOptions) {
    namespace fs = std::filesystem;
    const fs::path dir = test::tempDir("fsw-pi-test-");
    const std::string common = " --size 64x48 --tf ml-iso -q -o ";
    const std::string a = (dir / "a.exr").string(), b = (dir / "b.exr").string();
    for (const auto& [buffer, file] : {std::pair{"slice", a}, {"image", b}}) {
        const test::CliResult r =
            test::runCli(std::string("render --method preintegrated --lookup bilinear --buffer ") +
                         buffer + " --opacity-correction on --table-size 128" + common + file);
        ASSERT_EQ(r.code, 0) << r.output;
    }
    const Image ia = readImage(a), ib = readImage(b);
    EXPECT_EQ(ia.width(), 64);
    EXPECT_GT(test::imageSum(ia), 1.0);
    EXPECT_TRUE(ia.pixels() == ib.pixels());  // the two buffers: the same image
    for (const char* bad :
         {"--lookup cubic", "--buffer row", "--opacity-correction maybe", "--table-size 1"}) {
        const test::CliResult r =
            test::runCli(std::string("render --method preintegrated ") + bad + common + a);
        EXPECT_EQ(r.code, 2) << bad << ": " << r.output;
    }
    fs::remove_all(dir);
}

namespace {

// Transparent at both ends: [0, 0.3] and [0.7, 1]; visible in between.
TransferFunction bothEndsTF() {
    return TransferFunction({{0.0, 0.2, 0.4, 0.9, 0.0},
                             {0.3, 0.2, 0.4, 0.9, 0.0},
                             {0.5, 0.9, 0.7, 0.3, 0.5},
                             {0.7, 1.0, 0.9, 0.8, 0.0},
                             {1.0, 1.0, 1.0, 1.0, 0.0}});
}

// Mostly empty (0) with a solid ball of 255 (transparent too, but a slab from 0 into it
// crosses the visible middle) and a smooth blob whose values pass through every range.
Volume emptyBallAndBlob(int n) {
    Volume v({n, n, n}, ScalarType::UInt8, {1, 1, 1});
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                const double dx = x - 0.3 * n, dy = y - 0.35 * n, dz = z - 0.6 * n;
                const double ex = x - 0.7 * n, ey = y - 0.65 * n, ez = z - 0.35 * n;
                double val = 0;
                if (dx * dx + dy * dy + dz * dz < 0.04 * n * n) val = 255;
                const double r2 = (ex * ex + ey * ey + ez * ez) / (0.02 * n * n);
                if (r2 < 4) val = std::max(val, 255 * std::exp(-0.5 * r2));
                v.setValueAt(x + int64_t(n) * (y + int64_t(n) * z), std::round(val));
            }
    v.setRange(0, 255);
    return v;
}

}  // namespace

TEST(Preintegrated, SkippingIsExactWithTransparentRangesAtBothEnds) {
    const Volume vol = emptyBallAndBlob(44);
    PreintegratedRenderer r(vol);
    const TransferFunction tf = bothEndsTF();
    for (const bool shade : {false, true})
        for (const TableLookup lk : {TableLookup::Nearest, TableLookup::Bilinear})
            for (const auto buffer :
                 {PreintegratedOptions::Buffer::Slice, PreintegratedOptions::Buffer::Image})
                for (const AzEl& ae : kViews) {
                    const View view = test::viewOf(ae, 64, 64);
                    RenderOptions o;
                    o.shading.enabled = shade;
                    o.ertThreshold = ae.az == 0 ? 1.0 : 0.95;
                    o.preintegrated.lookup = lk;
                    o.preintegrated.buffer = buffer;
                    o.threads = 2;
                    RenderStats sSkip, sAll;
                    const Image skip = r.render(tf, view, o, &sSkip);
                    const Image skipInter = r.intermediate();
                    o.skipEmpty = false;
                    const Image all = r.render(tf, view, o, &sAll);
                    EXPECT_GT(test::imageSum(skip), 10.0);
                    EXPECT_TRUE(skip.pixels() == all.pixels())
                        << "az " << ae.az << " el " << ae.el << " shade " << shade << ": max diff "
                        << test::maxAbsDiff(skip, all);
                    EXPECT_TRUE(skipInter.pixels() == r.intermediate().pixels());
                    EXPECT_LT(sSkip.samples, sAll.samples / 2);
                }
    // The ball's boundary (0 against 255) is visible only through the slabs that cross it:
    // an image of the ball alone is not empty.
    const Volume ball = [] {
        Volume v = emptyBallAndBlob(44);
        for (int64_t i = 0; i < v.voxelCount(); ++i)
            if (v.valueAt(i) != 255) v.setValueAt(i, 0);
        v.setRange(0, 255);
        return v;
    }();
    PreintegratedRenderer rb(ball);
    View view;
    view.width = view.height = 64;
    RenderOptions o;
    EXPECT_GT(test::imageSum(rb.render(tf, view, o)), 1.0);
}
