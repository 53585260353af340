// The Fourier-domain shear-warp on OpenCL against the CPU backend (float): the kernels repeat
// the CPU's per-bin arithmetic, so the images differ by clFFT vs FFTW rounding only (K
// resampling and the slice C2R transforms). Skips (with a message) when the ICD loader finds
// no OpenCL device in this process.
//
// The cubic cases share their FFT sizes (23^3 padded volumes, zoom 2: 48 x 48 slices; views
// 25-27 degrees off their principal axis: Kr 54), so they bake two clFFT plans; one more case
// covers even lengths (unzoomed and zoomed Nyquist bins) and cropping along k.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <set>
#include <string>

#include "fsw/error.hpp"
#include "fsw/generators.hpp"
#include "render/fourier/fourier_renderer.hpp"
#include "support/backend_compare.hpp"
#include "support/scenes.hpp"
#include "support/test_views.hpp"

using namespace fsw;

namespace {

// |CPU - OpenCL| over premultiplied RGBA: the bounds and what was measured are in
// testing/renderer_traits.hpp.
constexpr test::BackendTolerance kTolerance = test::RendererTraits<FourierRenderer>::tolerance;

using test::AzEl;
// Principal axes z, x, y and z seen from behind (the other compositing order), each 25-27
// degrees off its axis (the same Kr for all).
const AzEl kViews[] = {{25, 10}, {65, 10}, {10, 65}, {205, -10}};

struct Worst {
    double maxFinal = 0, rmseFinal = 0, maxInter = 0, rmseInter = 0;
    void add(const test::ImageDifference& f, const test::ImageDifference& i) {
        maxFinal = std::max(maxFinal, f.maxError);
        rmseFinal = std::max(rmseFinal, f.rmse);
        maxInter = std::max(maxInter, i.maxError);
        rmseInter = std::max(rmseInter, i.rmse);
    }
};

class FourierOpenCL : public test::OpenCLBackendTest {
  protected:
    static RenderOptions options(bool shade) {
        RenderOptions o;
        o.method = Method::Fourier;
        o.shading.enabled = shade;
        o.ertThreshold = 0.99;
        o.fourier.step = 0.5;
        o.fourier.zoom = 2;
        return o;
    }

    // Renders `view` on both backends with one renderer (shared preprocessing) and checks the
    // intermediate and the final images, and the frame's stages.
    static void compare(FourierRenderer& r, const TransferFunction& tf, const View& view,
                        const RenderOptions& o, const std::string& what, Worst& worst,
                        std::set<int>* axes = nullptr, bool sharedSizes = true) {
        const test::BackendComparison<FourierRenderer> c =
            test::renderOnBothBackends(r, r, tf, view, o);
        if (axes) axes->insert(c.principalAxis);
        const test::ImageDifference &di = c.intermediate, &df = c.image;
        worst.add(df, di);
        std::printf("[ FD OpenCL ] %-44s final max %.2e rmse %.2e | inter max %.2e rmse %.2e\n",
                    what.c_str(), df.maxError, df.rmse, di.maxError, di.rmse);
        test::expectBackendsAgree(c, o, what);
        const FourierStageTimes &cst = c.cpu.record, &gst = c.opencl.record;
        EXPECT_EQ(gst.Iz, cst.Iz);
        EXPECT_EQ(gst.Jz, cst.Jz);
        EXPECT_EQ(gst.sliceCount, cst.sliceCount);
        EXPECT_EQ(gst.slices, cst.slices);
        EXPECT_GT(gst.bytes, 0u);
        if (sharedSizes) {  // the sizes the cubic cases share (see the file comment)
            EXPECT_EQ(gst.Iz, 48);
            EXPECT_EQ(gst.Jz, 48);
            EXPECT_EQ(gst.sliceCount, 54);
        }
    }

    static void report(const char* what, const Worst& w) {
        std::printf(
            "[ FD OpenCL ] %s: worst final max %.2e rmse %.2e, intermediate max %.2e rmse %.2e "
            "(bounds %.1e, %.1e)\n",
            what, w.maxFinal, w.rmseFinal, w.maxInter, w.rmseInter, kTolerance.maxError,
            kTolerance.rmse);
    }
};

View squareView(const AzEl& ae) {
    return test::viewOf(ae, 64, 64);
}

}  // namespace

TEST_F(FourierOpenCL, GaussianBlobMatchesCpuOnEveryAxisWithAndWithoutShading) {
    const Volume vol = GaussianField({21, 21, 21}, 3.0).sample();
    FourierRenderer r(vol);
    const TransferFunction tf = test::smoothTF();
    Worst worst;
    std::set<int> axes;
    // Shading off then on for each view: the device keeps the spectrum and the mixed volume
    // between the two, and re-uploads when the principal axis changes (same shape).
    for (const AzEl& ae : kViews)
        for (bool shade : {false, true}) {
            char what[96];
            std::snprintf(what, sizeof what, "gaussian az %g el %g shading %d", ae.az, ae.el,
                          int(shade));
            compare(r, tf, squareView(ae), options(shade), what, worst, &axes);
        }
    EXPECT_EQ(axes, (std::set<int>{0, 1, 2})) << "the views must cover all principal axes";
    report("Gaussian 21^3", worst);
}

TEST_F(FourierOpenCL, MarschnerLobbIsoSurfacesMatchCpu) {
    const Volume vol = MarschnerLobbField::standard(21).sample();
    FourierRenderer r(vol);
    Worst worst;
    for (const char* tfName : {"ml-iso", "iso-solid"}) {
        const TransferFunction tf = TransferFunction::preset(tfName);
        for (const AzEl& ae : {kViews[0], kViews[1], kViews[2]})
            for (bool shade : {false, true}) {
                char what[96];
                std::snprintf(what, sizeof what, "%s az %g el %g shading %d", tfName, ae.az, ae.el,
                              int(shade));
                compare(r, tf, squareView(ae), options(shade), what, worst);
            }
    }
    report("Marschner-Lobb 21^3", worst);
}

// Even padded lengths: i unzoomed (Iz = Pi = 20: the Nyquist column keeps weight 1 and takes
// the cos(pi f) phase), j zoomed (Pj = 50 -> Jz = 54: the Nyquist row split into halves), and
// fewer slices than Pk (Kr 18 < Pk 24: cropping folds the Nyquist pair); with and without
// early ray termination.
TEST_F(FourierOpenCL, EvenLengthsAndCroppingAlongKMatchCpu) {
    const Volume vol = GaussianField({18, 48, 22}, 3.0).sample();
    FourierRenderer r(vol);
    const TransferFunction tf = test::smoothTF();
    Worst worst;
    View view = squareView({20, 10});
    for (bool shade : {false, true})
        for (double ert : {1.0, 0.99}) {
            RenderOptions o = options(shade);
            o.fourier.zoom = 1.02;
            o.fourier.step = 1.5;
            o.ertThreshold = ert;
            char what[96];
            std::snprintf(what, sizeof what, "even 18x48x22 shading %d ert %g", int(shade), ert);
            compare(r, tf, view, o, what, worst, nullptr, false);
            const FourierStageTimes& st = r.lastStages();
            EXPECT_EQ(r.lastFactorization().principalAxis, 2);
            EXPECT_EQ(st.Iz, 20);
            EXPECT_EQ(st.Jz, 54);
            EXPECT_EQ(st.sliceCount, 18);
        }
    report("even lengths 18x48x22", worst);
}

// Devices without fp64 shade and warp in float (FSW_OPENCL_FP32=1 forces that path here):
// the images then also differ by the float rounding of those.
TEST_F(FourierOpenCL, FloatOnlyPathMatchesCpu) {
    setenv("FSW_OPENCL_FP32", "1", 1);
    const Volume vol = GaussianField({21, 21, 21}, 3.0).sample();
    FourierRenderer r(vol);  // its OpenCL state reads the variable when first used
    Worst worst;
    for (bool shade : {false, true})
        compare(r, test::smoothTF(), squareView(kViews[1]), options(shade),
                shade ? "float path shading 1" : "float path shading 0", worst);
    unsetenv("FSW_OPENCL_FP32");
    report("float-only path", worst);
}

TEST_F(FourierOpenCL, RepeatedFrameIsIdenticalAndReusesTheDeviceVolumes) {
    const Volume vol = GaussianField({21, 21, 21}, 3.0).sample();
    FourierRenderer r(vol);
    RenderOptions o = options(true);
    o.backend = Backend::OpenCL;
    const View view = squareView(kViews[0]);
    const Image a = r.render(test::smoothTF(), view, o);
    const FourierStageTimes first = r.lastStages();
    const Image b = r.render(test::smoothTF(), view, o);
    const FourierStageTimes second = r.lastStages();
    EXPECT_EQ(a.pixels(), b.pixels());
    EXPECT_GT(first.kInverseMs, 0.0);
    EXPECT_EQ(second.kInverseMs, 0.0) << "the mixed volumes are kept for the same Kr";
    EXPECT_GT(second.inverseFftMs, 0.0);
    EXPECT_GT(second.compositeMs, 0.0);
    // Another window rebuilds the spectrum on the host (same shape, perhaps the same address):
    // the device copy must follow.
    RenderOptions hann = o;
    hann.fourier.window = SpectralWindow::Hann;
    Worst worst;
    compare(r, test::smoothTF(), view, hann, "gaussian hann window shading 1", worst);
    EXPECT_GT(compareImages(a, r.render(test::smoothTF(), view, hann)).maxError, 1e-4);
    // A new volume (a new renderer, its own device state) gives a different image.
    const Volume other = GaussianField({21, 21, 21}, 2.0).sample();
    FourierRenderer r2(other);
    const Image c = r2.render(test::smoothTF(), view, o);
    EXPECT_GT(compareImages(a, c).maxError, 1e-3);
}

TEST_F(FourierOpenCL, DoublePrecisionOnOpenCLIsAnInputError) {
    const Volume vol = GaussianField({8, 8, 8}, 2.0).sample();
    FourierRenderer r(vol);
    RenderOptions o = options(false);
    o.backend = Backend::OpenCL;
    o.fourier.doublePrecision = true;
    EXPECT_THROW(r.render(test::smoothTF(), squareView(kViews[0]), o), InputError);
}
