// The Fourier-domain shear-warp: frame geometry, the pruned inverse transform, and images
// against the analytic reference ray caster (band-limited volumes, Marschner-Lobb), view-
// independent sampling, no wrap-around, precision and thread agreement, memory refusal.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <regex>

#include "fsw/error.hpp"
#include "fsw/generators.hpp"
#include "fsw/reference_raycaster.hpp"
#include "render/classic/classic_renderer.hpp"
#include "render/fourier/fourier_frame.hpp"
#include "render/fourier/fourier_renderer.hpp"
#include "render/fourier/half_mixed.hpp"
#include "render/fourier/view_order.hpp"
#include "spectral/fftw_plans.hpp"
#include "spectral/pruned_inverse.hpp"
#include "spectral/smooth.hpp"
#include "support/scenes.hpp"
#include "support/test_views.hpp"

namespace fsw {
namespace {

View squareView(double az, double el, int size) {
    return test::viewOf({az, el}, size, size);
}

RenderOptions fourierOptions(double step, double zoom, bool shade, bool dbl) {
    RenderOptions o;
    o.method = Method::Fourier;
    o.shading.enabled = shade;
    o.ertThreshold = 1.0;
    o.fourier.step = step;
    o.fourier.zoom = zoom;
    o.fourier.doublePrecision = dbl;
    return o;
}

TEST(FourierFrame, SlicesStayInsideTheVolumeAndSizesAreSmooth) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> angle(-180, 180);
    for (int trial = 0; trial < 40; ++trial) {
        View v = squareView(angle(rng), angle(rng) / 2, 64);
        v.roll = angle(rng);
        const Dims dims{21, 17, 30};
        const ShearWarp sw = factorize(viewMatrix(v, dims, {1, 1, 1}), dims, {1, 1, 1});
        for (int border : {0, 1, 3}) {
            const double step = 0.3 + 0.1 * (trial % 5), zoom = 1 + 0.7 * (trial % 4);
            const FourierFrame f = planFourierFrame(sw, border, step, zoom);
            EXPECT_TRUE(spectral::isSmooth(f.Kr) && spectral::isSmooth(f.Iz) &&
                        spectral::isSmooth(f.Jz));
            EXPECT_GE(double(f.Iz), zoom * double(f.Pi) - 0.5);
            EXPECT_LE(f.sampleDistanceVoxels, step + 1e-9);  // never coarser than asked
            EXPECT_GT(f.sampleDistanceVoxels, 0.8 * step);
            ASSERT_FALSE(f.slices.empty());
            // Consecutive kept slices are dk apart, front to back, inside [0, K-1].
            for (std::size_t s = 0; s < f.slices.size(); ++s) {
                const FourierSlice& sl = f.slices[s];
                EXPECT_GE(sl.k, 0.0);
                EXPECT_LE(sl.k, double(f.K - 1));
                if (s > 0) {
                    EXPECT_NEAR(std::abs(sl.k - f.slices[s - 1].k), f.dk, 1e-9);
                }
                // Valid samples map back to original positions inside [0, I-1] (and J).
                const double i0 = (sl.i.t0 - sl.i.f) / f.zi - border;
                const double i1 = (sl.i.t1 - sl.i.f) / f.zi - border;
                EXPECT_GE(i0, -1e-9);
                EXPECT_LE(i1, double(f.I - 1) + 1e-9);
                EXPECT_LT(i0, 1.0 / f.zi + 1e-9);                    // no sample lost at 0
                EXPECT_GT(i1, double(f.I - 1) - 1.0 / f.zi - 1e-9);  // nor at I-1
                // Pixel U = t + n holds sheared position U / z = i + offset(k).
                EXPECT_NEAR((sl.i.t0 + sl.i.n) / f.zi, i0 + sw.offsetI(sl.k), 1e-9);
                EXPECT_NEAR((sl.j.t1 + sl.j.n) / f.zj,
                            (sl.j.t1 - sl.j.f) / f.zj - border + sw.offsetJ(sl.k), 1e-9);
                EXPECT_GE(sl.i.t0 + sl.i.n, 0);
                EXPECT_LT(sl.i.t1 + sl.i.n, f.W);
                EXPECT_LT(sl.j.t1 + sl.j.n, f.H);
            }
            // The kept slices span the volume's depth up to one slice spacing.
            const double kmin = std::min(f.slices.front().k, f.slices.back().k);
            const double kmax = std::max(f.slices.front().k, f.slices.back().k);
            EXPECT_LT(kmin, f.dk + 1e-9);
            EXPECT_GT(kmax, double(f.K - 1) - f.dk - 1e-9);
        }
    }
    const ShearWarp sw =
        factorize(viewMatrix(squareView(0, 0, 8), {8, 8, 8}, {1, 1, 1}), {8, 8, 8}, {1, 1, 1});
    EXPECT_THROW(planFourierFrame(sw, 1, 0.0, 2), InputError);
    EXPECT_THROW(planFourierFrame(sw, 1, 0.5, 0.5), InputError);
    // Automatic zoom: the output's pixels per voxel (a 41^3 volume's bounding sphere, 40
    // sqrt(3) voxels across, fills 512 pixels: 7.39 -> 7.4), clamped to [1, 8].
    View big = squareView(30, 20, 512);
    const ShearWarp s41 =
        factorize(viewMatrix(big, {41, 41, 41}, {1, 1, 1}), {41, 41, 41}, {1, 1, 1});
    EXPECT_NEAR(autoZoom(s41), 7.4, 1e-12);
    EXPECT_GE(planFourierFrame(s41, 1, 0.5, 0).zi, 7.4);
    big.width = big.height = 4096;
    EXPECT_EQ(
        autoZoom(factorize(viewMatrix(big, {41, 41, 41}, {1, 1, 1}), {41, 41, 41}, {1, 1, 1})),
        8.0);
    big.width = big.height = 16;
    EXPECT_EQ(
        autoZoom(factorize(viewMatrix(big, {41, 41, 41}, {1, 1, 1}), {41, 41, 41}, {1, 1, 1})),
        1.0);
    EXPECT_THROW(planFourierFrame(sw, -1, 0.5, 2), InputError);
}

// The pruned inverse equals FFTW's full 2D C2R of the zero-padded spectrum on every row.
TEST(FourierSlices, PrunedInverseEqualsFullC2R) {
    std::mt19937 rng(3);
    std::normal_distribution<double> g;
    for (auto [Iz, Jz, cols] : {std::array<int64_t, 3>{48, 40, 13}, {45, 36, 9}, {20, 20, 11}}) {
        const int64_t Ih = Iz / 2 + 1;
        spectral::AlignedVector<std::complex<double>> full(std::size_t(Ih * Jz));
        spectral::AlignedVector<std::complex<double>> compact(std::size_t(cols * Jz));
        for (int64_t j = 0; j < Jz; ++j)
            for (int64_t c = 0; c < cols; ++c) {
                const std::complex<double> v(g(rng), c == 0 ? 0.0 : g(rng));
                full[std::size_t(j * Ih + c)] = v;
                compact[std::size_t(j * cols + c)] = v;
            }
        spectral::FftDesc d;
        d.kind = spectral::FftKind::C2R;
        d.dims = {Iz, Jz, 1};
        d.axes = 3;
        spectral::AlignedVector<double> ref(std::size_t(Iz * Jz));
        spectral::getPlan(d)->execute(full.data(), ref.data());
        const spectral::PrunedSliceInverse<double> inv(Iz, Jz, cols);
        inv.columns(compact.data());
        spectral::AlignedVector<std::complex<double>> scratch(static_cast<std::size_t>(Ih));
        spectral::AlignedVector<double> row(static_cast<std::size_t>(Iz));
        double worst = 0, scale = 0;
        for (int64_t j = 0; j < Jz; ++j) {
            inv.row(compact.data(), j, scratch.data(), row.data());
            for (int64_t i = 0; i < Iz; ++i) {
                worst =
                    std::max(worst, std::abs(row[std::size_t(i)] - ref[std::size_t(j * Iz + i)]));
                scale = std::max(scale, std::abs(ref[std::size_t(j * Iz + i)]));
            }
        }
        EXPECT_LT(worst, 1e-12 * scale) << Iz << "x" << Jz;
    }
}

// A Gaussian of sigma 4 voxels is band-limited to double precision (its spectrum at the
// Nyquist frequency is exp(-pi^2 sigma^2 / 2) ~ 1e-34): the whole chain (K resampling, zoom,
// shear, gradients) must then reproduce the analytic reference up to the warp's and the
// compositing's discretization. Measured (128^2, step 0.25, zoom 4): rmse 2.8e-5 / max
// 1.6e-3 unshaded, 2.9e-5 / 2.1e-3 shaded; classic bilinear: 1.0e-3 / 1.7e-2, 9.4e-4 / 3.5e-2.
TEST(Fourier, BandLimitedBlobMatchesReference) {
    const GaussianField g({32, 32, 32}, 4.0);
    const Volume vol = g.sample();
    const TransferFunction tf = test::smoothTF();
    const View view = squareView(30, 20, 128);
    FourierRenderer fd(vol);
    ClassicRenderer classic(vol);
    for (bool shade : {false, true}) {
        ReferenceOptions ro;
        ro.shading.enabled = shade;
        ro.step = 0.02;
        const Image ref = renderReference(g, tf, view, ro);
        for (bool dbl : {true, false}) {
            const RenderOptions o = fourierOptions(0.25, 4, shade, dbl);
            const ImageDiff d = compareImages(fd.render(tf, view, o), ref);
            EXPECT_LT(d.rmse, 1e-4) << "shade " << shade << " double " << dbl;
            EXPECT_LT(d.maxError, 5e-3) << "shade " << shade << " double " << dbl;
            const ImageDiff dc = compareImages(classic.render(tf, view, o), ref);
            EXPECT_LT(10 * d.rmse, dc.rmse) << "classic rmse " << dc.rmse;
        }
    }
}

// A band-limited periodic volume (sum of cosines below Nyquist, border 0: the DFT's own
// periodic model). Pixels within 3 of the hull's silhouette are left out (the warp's filter
// and the hull's edge). What remains is the sampling of the chord between the volume's faces
// (one sample more or less per ray), which shrinks with the step: measured interior rmse
// 4.2e-3 at step 0.25, 1.2e-3 at step 0.1 (9.4e-4 at 0.05); classic 2.2e-2.
TEST(Fourier, BandLimitedPeriodicVolumeMatchesReferenceInside) {
    const Dims n{24, 24, 24};
    const BandLimitedField f = BandLimitedField::standard(n);
    const Volume vol = f.sample();
    const TransferFunction tf = test::smoothTF();
    const View view = squareView(30, 20, 128);
    ReferenceOptions ro;
    ro.step = 0.02;
    const Image ref = renderReference(f, tf, view, ro);
    const ConstantField hull(n);
    const Image inside = renderReference(
        hull, TransferFunction({{0.0, 1, 1, 1, 0.01}, {1.0, 1, 1, 1, 0.01}}), view, ro);
    double previous = 1;
    for (double st : {0.25, 0.1}) {
        RenderOptions o = fourierOptions(st, 4, false, true);
        o.fourier.border = 0;
        FourierRenderer fd(vol);
        const Image img = fd.render(tf, view, o);
        ClassicRenderer classic(vol);
        const Image ic = classic.render(tf, view, o);
        double se = 0, sc = 0, worst = 0;
        int count = 0;
        for (int y = 3; y < view.height - 3; ++y)
            for (int x = 3; x < view.width - 3; ++x) {
                bool interior = true;
                for (int dy = -3; dy <= 3 && interior; ++dy)
                    for (int dx = -3; dx <= 3; ++dx)
                        if (inside.at(x + dx, y + dy)[3] <= 0) interior = false;
                if (!interior) continue;
                for (int c = 0; c < 4; ++c) {
                    const double e = img.at(x, y)[c] - ref.at(x, y)[c];
                    const double ec = ic.at(x, y)[c] - ref.at(x, y)[c];
                    se += e * e;
                    sc += ec * ec;
                    worst = std::max(worst, std::abs(e));
                }
                ++count;
            }
        ASSERT_GT(count, 2000);
        const double rmse = std::sqrt(se / (4 * count)), rmseClassic = std::sqrt(sc / (4 * count));
        EXPECT_LT(rmse, st * 0.02) << "step " << st << " max " << worst;
        EXPECT_LT(rmse, 0.6 * previous) << "step " << st << ": no convergence";
        EXPECT_LT(5 * rmse, rmseClassic) << "step " << st;
        previous = rmse;
    }
}

// The Marschner-Lobb iso-surface (thesis standard volume, extended over z in [-1, 3)): the
// Fourier renderer is closer to the reference than the classic bilinear renderer.
TEST(Fourier, MarschnerLobbIsoBeatsClassic) {
    const MarschnerLobbField ml = MarschnerLobbField::extended();
    const Volume vol = ml.sample();
    const TransferFunction tf = TransferFunction::preset("ml-iso");
    View view = squareView(45, 35.26, 96);
    ReferenceOptions ro;
    ro.shading.enabled = true;
    ro.step = 0.05;
    const Image ref = renderReference(ml, tf, view, ro);
    RenderOptions o = fourierOptions(0.25, 4, true, false);
    FourierRenderer fd(vol);
    const ImageDiff d = compareImages(fd.render(tf, view, o), ref);
    ClassicRenderer classic(vol);
    RenderOptions oc = o;
    oc.method = Method::Classic;
    const ImageDiff dc = compareImages(classic.render(tf, view, oc), ref);
    RecordProperty("fd_rmse", std::to_string(d.rmse));
    RecordProperty("classic_rmse", std::to_string(dc.rmse));
    // Measured (96^2, step 0.25, zoom 4, border 1): fourier rmse 0.052, classic 0.137. The
    // Fourier error does not shrink much with a finer step or zoom: the sampled ML is not
    // band-limited (its 41 samples alias the fM = 6 rings), so the exact band-limited
    // interpolation of the samples differs from the analytic function.
    EXPECT_LT(d.rmse, 0.065) << "fd max " << d.maxError << " classic " << dc.rmse;
    EXPECT_LT(d.rmse, 0.5 * dc.rmse) << "classic " << dc.rmse;
}

// A homogeneous box seen through its z faces: the centre ray's opacity is the analytic
// 1 - exp(-tau L) for every view direction (the sample distance does not depend on the
// view), within one sample's share tau * step.
TEST(Fourier, HomogeneousSlabOpacityIsViewIndependent) {
    const Dims n{16, 16, 24};
    const ConstantField f(n);
    const Volume vol = f.sample();
    const double a = 0.05, tau = -std::log(1 - a), step = 0.1;
    const TransferFunction tf({{0.0, 1, 1, 1, a}, {1.0, 1, 1, 1, a}});
    FourierRenderer fd(vol);
    RenderOptions o = fourierOptions(step, 2, false, false);
    o.fourier.border = 0;
    for (auto [az, el] : {std::pair{0.0, 0.0}, {12.0, 5.0}, {20.0, 14.0}, {-25.0, 10.0}}) {
        const View view = squareView(az, el, 41);
        const Image img = fd.render(tf, view, o);
        const Mat4 R = viewRotation(view);
        const Vec3 d{R.m[2][0], R.m[2][1], R.m[2][2]};
        double t = 1e300;
        for (int c = 0; c < 3; ++c)
            if (std::abs(d[c]) > 1e-12) t = std::min(t, 0.5 * double(n[c] - 1) / std::abs(d[c]));
        ASSERT_NEAR(t * std::abs(d[2]), 0.5 * double(n[2] - 1), 1e-9) << "exits through z";
        EXPECT_NEAR(img.at(20, 20)[3], 1 - std::exp(-tau * 2 * t), tau * step)
            << "az " << az << " el " << el;
    }
}

// Dense on one face only: nothing may appear on the opposite side of the image (the DFT's
// periodic replicas would put the dense face next to the opposite one).
TEST(Fourier, NoWrapAroundFromTheOppositeFace) {
    const Dims n{24, 24, 24};
    Volume vol(n, ScalarType::UInt8);
    for (int64_t z = 0; z < n[2]; ++z)
        for (int64_t y = 0; y < n[1]; ++y)
            for (int64_t x = 20; x < n[0]; ++x)
                vol.bytes()[std::size_t((z * n[1] + y) * n[0] + x)] = 255;
    vol.setRange(0, 255);
    const TransferFunction tf({{0.0, 1, 1, 1, 0.0}, {0.3, 1, 1, 1, 0.0}, {1.0, 1, 1, 1, 0.5}});
    FourierRenderer fd(vol);
    ClassicRenderer classic(vol);
    for (int border : {1, 0})
        for (auto [az, el] : {std::pair{20.0, 10.0}, {80.0, -15.0}}) {
            const View view = squareView(az, el, 64);
            RenderOptions o = fourierOptions(0.5, 2, false, false);
            o.fourier.border = border;
            const Image img = fd.render(tf, view, o);
            o.method = Method::Classic;
            const Image ref = classic.render(tf, view, o);
            int empty = 0, dense = 0;
            for (int y = 4; y < 60; ++y)
                for (int x = 4; x < 60; ++x) {
                    bool far = true;
                    for (int d = -4; d <= 4 && far; ++d)
                        if (ref.at(x + d, y)[3] > 0 || ref.at(x, y + d)[3] > 0) far = false;
                    if (far) {
                        ++empty;
                        EXPECT_LT(img.at(x, y)[3], 1e-3) << x << "," << y << " border " << border;
                    } else if (ref.at(x, y)[3] > 0.9) {
                        ++dense;
                        EXPECT_GT(img.at(x, y)[3], 0.5) << x << "," << y;
                    }
                }
            EXPECT_GT(empty, 100);
            EXPECT_GT(dense, 100);
        }
}

// Float agrees with the double reference path; the image does not depend on the thread
// count. Measured max difference float vs double: 3.2e-5; threads: identical.
TEST(Fourier, FloatMatchesDoubleAndThreadsAgree) {
    const Volume vol = MarschnerLobbField::standard(41).sample();
    const TransferFunction tf = TransferFunction::preset("iso-solid");
    const View view = squareView(30, 20, 96);
    FourierRenderer fd(vol);
    RenderOptions o = fourierOptions(0.5, 3, true, true);
    o.ertThreshold = 0.99;
    const Image ref = fd.render(tf, view, o);
    o.fourier.doublePrecision = false;
    const Image f32 = fd.render(tf, view, o);
    const ImageDiff d = compareImages(f32, ref);
    EXPECT_LT(d.maxError, 2e-4) << d.rmse;
    for (int threads : {1, 3}) {
        o.threads = threads;
        const ImageDiff dt = compareImages(fd.render(tf, view, o), f32);
        EXPECT_LE(dt.maxError, 0.0) << threads << " threads";
    }
}

TEST(Fourier, RefusesRequestsThatCannotFitBeforeAllocating) {
    const Volume vol({256, 256, 256}, ScalarType::UInt8);
    FourierRenderer fd(vol);
    RenderOptions o = fourierOptions(0.001, 64, true, false);
    const View view = squareView(30, 20, 64);
    EXPECT_GT(fd.estimateBytes(view, o), uint64_t(100) << 30);  // 100 GiB
    try {
        fd.render(TransferFunction::preset("grey-ramp"), view, o);
        FAIL() << "expected InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("would need"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("MiB"), std::string::npos) << e.what();
    }
}

// A memory budget below the frame's estimate and the leanest frame's (a batch of slices a
// group): refused before allocating, naming the budget, the view-order frame's grouping and a
// coarser step that fits; the same renderer renders under a budget that holds the frame, and, after
// a frame, counts the spectrum it holds (and the mixed volumes it frees) as its own: a second frame
// under the same budget is not refused.
TEST(Fourier, ABudgetBelowTheFrameNamesTheStepThatFits) {
    const Volume vol({48, 40, 36}, ScalarType::UInt8);
    FourierRenderer fd(vol);
    RenderOptions o = fourierOptions(0.125, 2, true, false);
    const View view = squareView(30, 20, 64);
    const uint64_t need = fd.estimateBytes(view, o);
    const uint64_t leanest = fd.estimateViewOrderBytes(view, o, 1 << 20, true);  // a batch a group
    ASSERT_LT(leanest, need);
    o.memoryBudget = leanest - leanest / 8;  // below the leanest frame too
    const TransferFunction tf = TransferFunction::preset("grey-ramp");
    try {
        fd.render(tf, view, o);
        FAIL() << "expected InputError";
    } catch (const InputError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("memory budget"), std::string::npos) << m;
        EXPECT_NE(m.find("(its mixed volumes a batch of slices at a time)"), std::string::npos)
            << m;
        std::smatch step;
        ASSERT_TRUE(std::regex_search(m, step, std::regex("; step ([0-9.]+) fits"))) << m;
        RenderOptions coarser = o;  // the step named renders under the same budget
        coarser.fourier.step = std::stod(step[1].str());
        EXPECT_GT(coarser.fourier.step, o.fourier.step);
        EXPECT_GT(fd.render(tf, view, coarser).width(), 0);
    }
    o.memoryBudget = need;
    EXPECT_GT(fd.render(tf, view, o).width(), 0);
    EXPECT_GT(fd.render(tf, squareView(35, 20, 64), o).width(), 0);
}

// Half-precision mixed volumes: every component comes back within 2^-11 of its own magnitude
// (round to nearest, 11-bit significand) while it lies above 2^-29 of its column's largest,
// and within 2^-40 of the largest below that; columns of wildly different scales (1e-30 to
// 1e30, beyond the half's own range) and a zero column are each stored on their own scale.
TEST(HalfMixed, StoresEachComponentWithinItsOwnRounding) {
    const int64_t cols = 3, rows = 2, slices = 40;
    HalfMixedVolume h;
    h.resize(cols, rows, slices);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1, 1), e(-12, 2);
    const double scales[] = {1e-30, 1.0, 1e30, 0.0, 7e4, 3e-5};
    std::vector<std::complex<double>> col(slices);
    for (int64_t j = 0; j < rows; ++j)
        for (int64_t i = 0; i < cols; ++i) {
            const double s = scales[j * cols + i];
            for (auto& v : col) v = {s * u(rng) * std::pow(10.0, e(rng)), s * u(rng)};
            h.storeColumn(i, j, col.data(), 1);
            double peak = 0;
            for (const auto& v : col)
                peak = std::max({peak, std::abs(v.real()), std::abs(v.imag())});
            for (int64_t k = 0; k < slices; ++k) {
                const std::complex<float> got = h.at(i, j, k);
                for (const auto& [want, have] : {std::pair{col[k].real(), double(got.real())},
                                                 std::pair{col[k].imag(), double(got.imag())}}) {
                    const double bound = std::abs(want) > peak * std::ldexp(1.0, -29)
                                             ? std::abs(want) * std::ldexp(1.0, -11) * 1.0001
                                             : peak * std::ldexp(1.0, -40);
                    EXPECT_LE(std::abs(have - want), bound + 1e-45 * (s > 0))
                        << "column " << i << "," << j << " slice " << k << " scale " << s;
                }
            }
        }
    EXPECT_EQ(h.bytes(), HalfMixedVolume::bytesFor(cols, rows, slices));
}

// The view-order frame's mixed volumes (view_order.hpp: the spectrum by an R2C of the volume
// read in (i, j, k) order, the slices a group at a time) are kResample's of the re-indexed
// x-halved spectrum (fourier_volume.hpp), in double to 1e-12 of the largest bin: on a
// re-indexed and the identity axis, padded (Kr > Pk) and cropped (Kr < Pk) along k, windowed,
// from floats and from codes; the half-precision k-derivative to 2^-11 of each column's
// largest component (decodeRow, as the slices read it).
TEST(FourierViewOrder, MixedSlicesAreKResampleOfTheReindexedSpectrum) {
    const Volume ml = MarschnerLobbField::standard(17).sample();
    Volume coded({14, 11, 9}, ScalarType::UInt8);
    for (int64_t q = 0; q < coded.voxelCount(); ++q) coded.setValueAt(q, double((q * 37) % 251));
    struct Case {
        const Volume* volume;
        std::array<int, 3> perm;
        int64_t Kr;
        SpectralWindow window;
    };
    const Case cases[] = {{&ml, {2, 0, 1}, 44, SpectralWindow::Hann},
                          {&ml, {0, 1, 2}, 12, SpectralWindow::Rectangular},
                          {&coded, {1, 2, 0}, 30, SpectralWindow::Hamming},
                          {&coded, {2, 1, 0}, 9, SpectralWindow::Rectangular}};
    for (const Case& c : cases) {
        SCOPED_TRACE(::testing::Message()
                     << "Kr " << c.Kr << " perm " << c.perm[0] << c.perm[1] << c.perm[2]);
        const StackSource src = StackSource::of(*c.volume, 1);
        FourierVolume<double> fv(src, 2, c.window, 1);
        const spectral::Spectrum<double>& oriented = fv.oriented(c.perm, 1);
        spectral::Spectrum<double> density, dk, viewOrder;
        kResample(oriented, c.Kr, false, density, 1);
        kResample(oriented, c.Kr, true, dk, 1);
        orientedSpectrum(src, 2, c.window, c.perm, viewOrder, 1);
        ASSERT_EQ(viewOrder.shape, oriented.shape);
        const int64_t cols = oriented.shape.storedLength(0), Pj = oriented.shape.n[1];
        const int64_t k0 = c.Kr / 3, k1 = c.Kr - 1;
        spectral::Spectrum<double> part, partDk;
        HalfMixedVolume half;
        mixedSlices(viewOrder, c.Kr, k0, k1, part, &partDk, nullptr, 2);
        spectral::Spectrum<double> again;
        mixedSlices<double>(viewOrder, c.Kr, k0, k1, again, nullptr, &half, 2);
        double peak = 0, err = 0, errDk = 0;
        for (const auto& v : density.data) peak = std::max(peak, std::abs(v));
        const std::vector<double> ones(std::size_t(cols), 1.0);
        std::vector<std::complex<double>> row(static_cast<std::size_t>(cols));
        for (int64_t k = k0; k < k1; ++k)
            for (int64_t j = 0; j < Pj; ++j) {
                const std::size_t at = std::size_t((k * Pj + j) * cols);
                const std::size_t local = std::size_t(((k - k0) * Pj + j) * cols);
                half.decodeRow(j, k - k0, cols, ones.data(), 1.0, row.data());
                for (int64_t i = 0; i < cols; ++i) {
                    err = std::max(err, std::abs(part.data[local + i] - density.data[at + i]));
                    errDk = std::max(errDk, std::abs(partDk.data[local + i] - dk.data[at + i]));
                    double colPeak = 0;
                    for (int64_t q = k0; q < k1; ++q) {
                        const auto v = dk.data[std::size_t((q * Pj + j) * cols + i)];
                        colPeak = std::max({colPeak, std::abs(v.real()), std::abs(v.imag())});
                    }
                    const auto want = dk.data[at + i], got = row[std::size_t(i)];
                    EXPECT_LE(std::abs(got.real() - want.real()), colPeak * 5e-4 + 1e-300);
                    EXPECT_LE(std::abs(got.imag() - want.imag()), colPeak * 5e-4 + 1e-300);
                }
            }
        EXPECT_LT(err, 1e-12 * peak);
        EXPECT_LT(errDk, 1e-12 * peak);
    }
}

// The CPU float Fourier frame (view-order) against the double frame (the re-indexed spectrum)
// within float rounding; a budget that holds only part of the slices at once: more groups, each
// its own K resampling, the same image bit for bit; a budget below the float k-derivative's
// frame in one group: the derivative in half precision, within 2e-3 of the float one (max abs,
// premultiplied RGBA; measured 9.2e-4 on Marschner-Lobb, rmse 4.7e-5; float against double
// differ by up to 2e-4, Fourier.FloatMatchesDoubleAndThreadsAgree). Without a budget the same
// renderer is back to one group in float.
TEST(Fourier, AViewOrderFrameInGroupsOrHalfPrecisionGivesTheSameImage) {
    const Volume ml = MarschnerLobbField::standard(33).sample();
    Volume coded({30, 26, 34}, ScalarType::UInt8);
    for (int64_t q = 0; q < coded.voxelCount(); ++q) {
        const double x = double(q % 30), y = double((q / 30) % 26), z = double(q / (30 * 26));
        const double r = std::sqrt((x - 14) * (x - 14) + (y - 12) * (y - 12) + (z - 17) * (z - 17));
        coded.setValueAt(q, std::clamp(255.0 * (1.2 - r / 11), 0.0, 255.0));
    }
    struct Case {
        const Volume* volume;
        double az, el, step;
        SpectralWindow window;
        bool shade;
    };
    const Case cases[] = {
        {&ml, 30, 20, 0.5, SpectralWindow::Rectangular, false},
        {&ml, 100, 10, 2.0, SpectralWindow::Hann, false},
        {&ml, 20, 75, 0.5, SpectralWindow::Rectangular, true},
        {&coded, 60, 30, 0.5, SpectralWindow::Hamming, true},
        {&coded, 5, 5, 2.0, SpectralWindow::Rectangular, true},
    };
    const TransferFunction tf = TransferFunction::preset("iso-solid");
    constexpr uint64_t kOutput = 64 * 64 * 16;  // the output image, made while volumes are held
    for (const Case& c : cases) {
        SCOPED_TRACE(::testing::Message() << "az " << c.az << " el " << c.el << " step " << c.step
                                          << " shade " << c.shade);
        FourierRenderer fd(*c.volume);
        RenderOptions o = fourierOptions(c.step, 1.5, c.shade, true);
        o.fourier.window = c.window;
        o.ertThreshold = 0.98;
        const View view = squareView(c.az, c.el, 64);
        const Image reindexed = fd.render(tf, view, o);
        EXPECT_EQ(fd.lastStages().sliceGroups, 0);  // double: the re-indexed spectrum
        o.fourier.doublePrecision = false;
        const Image whole = fd.render(tf, view, o);
        EXPECT_EQ(fd.lastStages().sliceGroups, 1);
        EXPECT_FALSE(fd.lastStages().halfDerivative);
        EXPECT_LT(compareImages(whole, reindexed).maxError, 2e-4);  // float against double

        const uint64_t quarter = fd.estimateViewOrderBytes(view, o, 4) + kOutput;
        ASSERT_LT(quarter, fd.estimateViewOrderBytes(view, o, 1) + kOutput);
        o.memoryBudget = quarter;
        const Image grouped = fd.render(tf, view, o);
        EXPECT_GE(fd.lastStages().sliceGroups, 2);
        EXPECT_LE(fd.lastStages().sliceGroups, 4);
        EXPECT_LE(compareImages(grouped, whole).maxError, 0.0);

        if (c.shade) {
            const uint64_t half = fd.estimateViewOrderBytes(view, o, 1, true) + kOutput;
            ASSERT_LT(half, fd.estimateViewOrderBytes(view, o, 1, false) + kOutput);
            o.memoryBudget = half;
            const ImageDiff d = compareImages(fd.render(tf, view, o), whole);
            EXPECT_EQ(fd.lastStages().sliceGroups, 1);
            EXPECT_TRUE(fd.lastStages().halfDerivative);
            EXPECT_LT(d.maxError, 2e-3) << "rmse " << d.rmse;
            EXPECT_LE(fd.lastStages().bytes, half);
        }
        o.memoryBudget = 0;
        EXPECT_LE(compareImages(fd.render(tf, view, o), whole).maxError, 0.0);
        EXPECT_EQ(fd.lastStages().sliceGroups, 1);
    }
}

// The angular error at the surface (opacity 0.5) of the band-limited 24^3 field, step 0.25,
// zoom 4, border 0, at azimuth 30, elevation 20: in double, or in float with the k-derivative
// in half precision (a budget that holds no float one).
AngularError bandLimitedSurfaceError(bool dbl, bool halfDerivative) {
    const BandLimitedField f = BandLimitedField::standard({24, 24, 24});
    FourierRenderer fd(f.sample());
    fd.recordSurfaceHits(0.5);
    RenderOptions o = fourierOptions(0.25, 4, true, dbl);
    o.fourier.border = 0;
    const View view = squareView(30, 20, 64);
    if (halfDerivative) o.memoryBudget = fd.estimateViewOrderBytes(view, o, 1, true) + 64 * 64 * 16;
    fd.render(test::smoothTF(), view, o);
    EXPECT_EQ(fd.lastStages().halfDerivative, halfDerivative);
    return fd.gradientError(f);
}

// The half-precision k-derivative keeps the gradients' angular error at the surface of the
// band-limited field (exact in the float frame: mean 3.0e-5 degrees in double,
// Fourier.GradientAngularErrorAtTheSurface) within a hundredth of a degree: measured mean
// 0.0039, p95 0.010, max 0.14 degrees (the Marschner-Lobb surface's own error is 7.6 mean).
TEST(Fourier, AHalfPrecisionDerivativeKeepsTheAngularError) {
    const AngularError e = bandLimitedSurfaceError(false, true);
    EXPECT_GT(e.count, 1000);
    EXPECT_LT(e.mean, 1e-2) << "p95 " << e.p95 << " max " << e.max << " n " << e.count;
    EXPECT_LT(e.p95, 3e-2) << "mean " << e.mean << " max " << e.max;
}

// Gradients by the derivative theorem: exact on a band-limited periodic volume (border 0),
// and on the Marschner-Lobb iso-surface (thesis Fig. 6.12 setup at 96^2) the angular error
// against the analytic gradient at the surface (first crossing of opacity 0.5) stays a few
// degrees: the sampled ML aliases, so its band-limited interpolant's gradient is not the
// analytic one. Measured: band-limited mean 3.0e-5, p95 9.7e-5 degrees; ML-extended mean
// 7.6, p95 35 degrees (step 0.1, zoom 4, ml-iso).
TEST(Fourier, GradientAngularErrorAtTheSurface) {
    {
        const AngularError e = bandLimitedSurfaceError(true, false);
        EXPECT_GT(e.count, 1000);
        EXPECT_LT(e.mean, 1e-3) << "p95 " << e.p95 << " max " << e.max << " n " << e.count;
        EXPECT_LT(e.p95, 1e-2);
    }
    {
        const MarschnerLobbField ml = MarschnerLobbField::extended();
        FourierRenderer fd(ml.sample());
        fd.recordSurfaceHits(0.5);
        fd.render(TransferFunction::preset("ml-iso"), squareView(45, 35.26, 96),
                  fourierOptions(0.1, 4, true, false));
        const AngularError e = fd.gradientError(ml);
        EXPECT_GT(e.count, 1000);
        EXPECT_LT(e.mean, 10.0) << "p95 " << e.p95 << " max " << e.max << " n " << e.count;
        EXPECT_LT(e.p95, 45.0);
    }
}

// Pre-integrated classification between consecutive Fourier slices (new; none of the papers
// did it): with a sharp transfer-function peak, point sampling misses the thin shell where a
// ray steps over it, the slab table does not. Measured (Gaussian sigma 6, peak 0.6 +- 0.01,
// 96^2, zoom 4, bilinear table 256^2): rmse point 0.056 at step 1 and 0.027 at step 0.25;
// pre-integrated 0.0116 at step 1.
TEST(Fourier, PreintegratedClassificationBeatsPointSamplingOnASharpPeak) {
    const GaussianField g({32, 32, 32}, 6.0);
    const Volume vol = g.sample();
    const TransferFunction tf({{0.0, 1, 1, 1, 0.0},
                               {0.59, 1, 0.9, 0.8, 0.0},
                               {0.6, 1, 0.9, 0.8, 1.0},
                               {0.61, 1, 0.9, 0.8, 0.0},
                               {1.0, 1, 1, 1, 0.0}});
    const View view = squareView(30, 20, 96);
    ReferenceOptions ro;
    ro.step = 0.01;
    const Image ref = renderReference(g, tf, view, ro);
    FourierRenderer fd(vol);
    RenderOptions o = fourierOptions(1.0, 4, false, false);
    o.preintegrated.lookup = TableLookup::Bilinear;
    const ImageDiff point = compareImages(fd.render(tf, view, o), ref);
    o.fourier.step = 0.25;
    const ImageDiff pointFine = compareImages(fd.render(tf, view, o), ref);
    o.fourier.step = 1.0;
    o.fourier.classify = FourierOptions::Classify::Preintegrated;
    const ImageDiff slab = compareImages(fd.render(tf, view, o), ref);
    EXPECT_LT(slab.rmse, 0.02) << "point " << point.rmse;
    EXPECT_LT(slab.rmse, 0.5 * point.rmse) << "point " << point.rmse;
    EXPECT_LT(slab.rmse, pointFine.rmse) << "point at step 0.25 " << pointFine.rmse;
    // A constant field: the slab table reproduces the analytic chord opacity like point
    // sampling does (one slab fewer than samples: the chord is (n - 1) steps).
    const ConstantField c({16, 16, 24});
    FourierRenderer box(c.sample());
    const double a = 0.05, tau = -std::log(1 - a);
    const TransferFunction flat({{0.0, 1, 1, 1, a}, {1.0, 1, 1, 1, a}});
    RenderOptions ob = fourierOptions(0.1, 2, false, false);
    ob.fourier.border = 0;
    ob.fourier.classify = FourierOptions::Classify::Preintegrated;
    const Image img = box.render(flat, squareView(0, 0, 41), ob);
    EXPECT_NEAR(img.at(20, 20)[3], 1 - std::exp(-tau * 23), tau * 0.1);
}

}  // namespace
}  // namespace fsw
