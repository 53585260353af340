// The spatial-domain twin of the Fourier pipeline (--method spatial): the separable Möller
// filtering reproduces linear fields and their gradients exactly at every sample whose taps
// lie inside the volume, renders close to the Fourier method on a smooth volume, and — the
// thesis's finding (Fig. 6.12) — has a larger gradient error at the Marschner-Lobb extended
// iso-surface than the derivative theorem with every filter.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fsw/error.hpp"
#include "fsw/generators.hpp"
#include "fsw/reference_raycaster.hpp"
#include "render/fourier/fourier_frame.hpp"
#include "render/fourier/fourier_renderer.hpp"
#include "render/fourier/spatial_slices.hpp"
#include "research/gradient_error.hpp"
#include "support/scenes.hpp"
#include "support/test_views.hpp"

namespace fsw {
namespace {

TEST(SpatialSlices, LinearFieldAndItsGradientAreReproducedInside) {
    const View v = test::viewOf({27, 14}, 64, 64);
    const Dims dims{14, 11, 12};
    const ShearWarp sw = factorize(viewMatrix(v, dims, {1, 1, 1}), dims, {1, 1, 1});
    const FourierFrame fr = planFourierFrame(sw, 1, 0.7, 2.3);
    const double a = 0.031, b = -0.017, c = 0.023, d = 0.4;
    std::vector<double> vol(std::size_t(fr.I * fr.J * fr.K));
    for (int64_t k = 0; k < fr.K; ++k)
        for (int64_t j = 0; j < fr.J; ++j)
            for (int64_t i = 0; i < fr.I; ++i)
                vol[std::size_t(i + fr.I * (j + fr.J * k))] = a * i + b * j + c * k + d;
    const int64_t stride = fr.Iz;
    std::vector<double> out(std::size_t(4 * fr.Jz * stride));
    double* ch[4];
    for (int q = 0; q < 4; ++q) ch[q] = out.data() + q * fr.Jz * stride;
    for (Filter f : kAllFilters) {
        SpatialSliceSynthesizer<double> sy(fr, f, vol.data(), true);
        const int R = filterRadius(f);
        auto inside = [&](double x, int64_t n) { return x >= R - 1 && x <= double(n - R); };
        int64_t checked = 0;
        double err = 0;
        for (const FourierSlice& s : fr.slices) {
            if (!inside(s.k, fr.K)) continue;
            std::vector<int> rows;
            for (int t = s.j.t0; t <= s.j.t1; ++t) rows.push_back(t);
            sy.begin(s);
            sy.density(rows, ch[0], stride);
            sy.gradients(rows, ch[1], ch[2], ch[3], stride);
            for (int t : rows) {
                const double y = (t - s.j.f) / fr.zj - fr.border;
                if (!inside(y, fr.J)) continue;
                for (int u = s.i.t0; u <= s.i.t1; ++u) {
                    const double x = (u - s.i.f) / fr.zi - fr.border;
                    if (!inside(x, fr.I)) continue;
                    const std::size_t p = std::size_t(t * stride + u);
                    err = std::max({err, std::abs(ch[0][p] - (a * x + b * y + c * s.k + d)),
                                    std::abs(ch[1][p] - a), std::abs(ch[2][p] - b),
                                    std::abs(ch[3][p] - c)});
                    ++checked;
                }
            }
        }
        EXPECT_GT(checked, 1000) << filterName(f);
        EXPECT_LT(err, 1e-12) << filterName(f);
    }
}

RenderOptions spatialOptions(Filter f) {
    RenderOptions o;
    o.method = Method::Spatial;
    o.fourier.filter = f;
    o.fourier.step = 0.25;
    o.fourier.zoom = 4;
    o.ertThreshold = 1.0;
    return o;
}

// A smooth blob (sigma 4): linear filtering is visibly off the analytic reference, DO C3 4EF
// reaches the floor that ray sampling and the warp leave (the Fourier method's, within 10%).
// Measured (48^2, step 0.25, zoom 4): rmse DO C0 1EF 1.68e-3, DO C3 4EF 4.07e-5, FD 3.69e-5.
// (FD's lead over the filters is asserted where it is measurable: the gradient test below
// and the zoom and shift experiments.)
TEST(Spatial, SmoothBlobMatchesReferenceAndOrderHelps) {
    const GaussianField g({24, 24, 24}, 4.0);
    const Volume vol = g.sample();
    const TransferFunction tf = test::smoothTF();
    const View view = test::viewOf({30, 20}, 48, 48);
    ReferenceOptions ro;
    ro.step = 0.05;
    const Image ref = renderReference(g, tf, view, ro);
    FourierRenderer r(vol);
    auto rmse = [&](const Image& im) { return compareImages(im, ref).rmse; };
    const double linear = rmse(r.render(tf, view, spatialOptions(Filter::DoC0_1EF)));
    const double c3 = rmse(r.render(tf, view, spatialOptions(Filter::DoC3_4EF)));
    RenderOptions fo = spatialOptions(Filter::DoC3_4EF);
    fo.method = Method::Fourier;
    const double fd = rmse(r.render(tf, view, fo));
    std::printf("[ spatial ] blob rmse linear %.2e do-c3-4ef %.2e fd %.2e\n", linear, c3, fd);
    EXPECT_LT(linear, 1e-2);
    EXPECT_LT(c3, linear / 10);
    EXPECT_LT(c3, 1e-4);
    EXPECT_LT(fd, 1.5 * c3);
}

// Thesis Fig. 6.12 as a test, on ML extended (96^2, step 0.1, zoom 4): FD has the lowest
// mean angular gradient error. Measured: FD 7.6 deg (p95 35); filters 17.4 (DN C3 4EF)
// .. 31.8 (DO C0 1EF).
TEST(Spatial, FourierGradientsHaveTheLowestAngularErrorOnMarschnerLobbExtended) {
    experiments::GradientErrorOptions o;
    o.step = 0.1;
    o.zoom = 4;
    o.view = viewAlong({1, 1, 1}, 96, 96);
    const MarschnerLobbField ml = MarschnerLobbField::extended();
    const auto rows = experiments::gradientError(ml, o);
    ASSERT_EQ(rows.size(), kAllFilters.size() + 1);
    const auto& fd = rows.back();
    ASSERT_EQ(fd.method, "fd");
    EXPECT_GT(fd.error.count, 5000);
    for (std::size_t q = 0; q + 1 < rows.size(); ++q) {
        EXPECT_GT(rows[q].error.count, 5000) << rows[q].method;
        EXPECT_LT(fd.error.mean, rows[q].error.mean) << rows[q].method;
    }
    EXPECT_LT(fd.error.mean, 10.0);
}

TEST(Spatial, RefusesOpenCLWithAClearError) {
    FourierRenderer r(GaussianField({8, 8, 8}, 2.0).sample());
    RenderOptions o = spatialOptions(Filter::DoC1_3EF);
    o.backend = Backend::OpenCL;
    View v;
    v.width = v.height = 16;
    try {
        r.render(TransferFunction::preset("grey-ramp"), v, o);
        FAIL() << "expected InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("not yet on OpenCL"), std::string::npos);
    }
}

}  // namespace
}  // namespace fsw
