// Synthetic fields: Marschner-Lobb values, the extended variant, analytic gradients,
// band-limited validation and ranges.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fsw/error.hpp"
#include "fsw/generators.hpp"

using namespace fsw;

namespace {

constexpr double kPi = 3.14159265358979323846;

double mlFormula(double x, double y, double z) {
    const double a = 0.25, fM = 6.0;
    const double r = std::sqrt(x * x + y * y);
    return (1 - std::sin(kPi * z / 2) + a * (1 + std::cos(2 * kPi * fM * std::cos(kPi * r / 2)))) /
           (2 * (1 + a));
}

// Central differences of value() with h = 1e-5 vs gradient() at random points in [lo, hi]^3.
void checkGradient(const Field& f, const Vec3d& lo, const Vec3d& hi, const char* name,
                   int count = 200) {
    std::mt19937 rng(1234);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double h = 1e-5;
    double worst = 0;
    for (int n = 0; n < count; ++n) {
        Vec3d p;
        for (int a = 0; a < 3; ++a) p[a] = lo[a] + (hi[a] - lo[a]) * u(rng);
        const Vec3d g = f.gradient(p);
        double err2 = 0, norm2 = 0;
        for (int a = 0; a < 3; ++a) {
            Vec3d pp = p, pm = p;
            pp[a] += h;
            pm[a] -= h;
            const double fd = (f.value(pp) - f.value(pm)) / (2 * h);
            err2 += (fd - g[a]) * (fd - g[a]);
            norm2 += g[a] * g[a];
        }
        // Relative error, with a floor so that round-off at near-zero gradients does not count.
        const double rel = std::sqrt(err2) / std::max(std::sqrt(norm2), 1e-3);
        worst = std::max(worst, rel);
    }
    EXPECT_LT(worst, 1e-6) << name;
}

}  // namespace

TEST(Generators, MarschnerLobbStandardMatchesFormula) {
    const MarschnerLobbField ml = MarschnerLobbField::standard();
    EXPECT_EQ(ml.dims(), (Dims{41, 41, 41}));
    for (int a = 0; a < 3; ++a) EXPECT_DOUBLE_EQ(ml.spacing()[a], 0.05);
    // Centre voxel: x = y = z = 0, f = (1 - 0 + 0.25 (1 + cos(12 pi))) / 2.5 = 0.6.
    EXPECT_NEAR(ml.value({20, 20, 20}), 0.6, 1e-12);
    // Corner (0, 0, 0): x = y = z = -1, r = sqrt 2.
    EXPECT_NEAR(ml.value({0, 0, 0}), mlFormula(-1, -1, -1), 1e-12);
    // (40, 20, 30): x = 1, y = 0, z = 0.5; r = 1 -> cos(2 pi 6 cos(pi/2)) = 1,
    // f = (1 - sin(pi/4) + 0.5) / 2.5.
    EXPECT_NEAR(ml.value({40, 20, 30}), (1.5 - std::sqrt(0.5)) / 2.5, 1e-12);
    EXPECT_NEAR(ml.value({7, 33, 12}), mlFormula(-1 + 0.05 * 7, -1 + 0.05 * 33, -1 + 0.05 * 12),
                1e-12);
    EXPECT_DOUBLE_EQ(ml.physicalValue(0, 0, 0), 0.6);

    const Volume v = ml.sample();
    EXPECT_EQ(v.type(), ScalarType::Float32);
    EXPECT_EQ(v.dims(), (Dims{41, 41, 41}));
    EXPECT_DOUBLE_EQ(v.spacing()[0], 0.05);
    EXPECT_NEAR(v.value(20, 20, 20), 0.6, 1e-6);
    EXPECT_NEAR(v.value(7, 33, 12), ml.value({7, 33, 12}), 1e-6);
    EXPECT_EQ(v.rangeMin(), 0.0);
    EXPECT_EQ(v.rangeMax(), 1.0);
}

TEST(Generators, MarschnerLobbExtendedIsMirroredAboutZ1) {
    const MarschnerLobbField ml = MarschnerLobbField::extended();
    EXPECT_EQ(ml.dims(), (Dims{41, 41, 80}));
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(ml.spacing()[a], 0.05, 1e-15);
    // k = 60: z = -1 + 60 * 0.05 = 2.
    EXPECT_NEAR(ml.value({5, 17, 60}), mlFormula(-1 + 0.25, -1 + 0.85, 2.0), 1e-12);
    const Volume v = ml.sample();
    EXPECT_EQ(v.dims(), (Dims{41, 41, 80}));
    for (int m = 1; m < 40; ++m)
        for (int j : {0, 13, 20})
            for (int i : {3, 20, 40})
                EXPECT_FLOAT_EQ(float(v.value(i, j, 40 + m)), float(v.value(i, j, 40 - m)));
    // Periodic: k = 0 (z = -1) and k = 80 (z = 3) coincide.
    EXPECT_NEAR(ml.value({11, 29, 0}), ml.value({11, 29, 80}), 1e-12);
}

TEST(Generators, AnalyticGradientsMatchFiniteDifferences) {
    const MarschnerLobbField ml = MarschnerLobbField::standard();
    checkGradient(ml, {0, 0, 0}, {40, 40, 40}, "ml standard");
    // Near the z axis (r -> 0).
    checkGradient(ml, {19.9, 19.9, 0}, {20.1, 20.1, 40}, "ml axis", 50);
    EXPECT_NEAR(ml.gradient({20, 20, 13})[0], 0.0, 1e-15);
    checkGradient(MarschnerLobbField::extended(), {0, 0, 0}, {40, 40, 79}, "ml extended");
    const Dims n{41, 37, 32};
    checkGradient(BandLimitedField::standard(n), {0, 0, 0}, {40, 36, 31}, "band-limited");
    checkGradient(SphereField(n, 10.0, 1.5), {0, 0, 0}, {40, 36, 31}, "sphere");
    checkGradient(GaussianField(n, 6.0), {5, 5, 5}, {35, 31, 26}, "gaussian");
}

TEST(Generators, BandLimitedRefusesNyquistAndStaysInRange) {
    const Dims n{16, 17, 20};
    // 8 is Nyquist for 16 samples; 8 < 17/2 is fine.
    EXPECT_THROW(BandLimitedField(n, 0.5, {{{8, 0, 0}, 0.1, 0.0}}), InputError);
    EXPECT_THROW(BandLimitedField(n, 0.5, {{{-8, 0, 0}, 0.1, 0.0}}), InputError);
    EXPECT_THROW(BandLimitedField(n, 0.5, {{{0, 0, 10}, 0.1, 0.0}}), InputError);
    EXPECT_NO_THROW(BandLimitedField(n, 0.5, {{{7, 8, 9}, 0.1, 0.0}}));

    const BandLimitedField f = BandLimitedField::standard(n);
    ASSERT_GE(f.terms().size(), 3u);
    ASSERT_LE(f.terms().size(), 5u);
    EXPECT_DOUBLE_EQ(f.knownMin(), 0.0);
    EXPECT_DOUBLE_EQ(f.knownMax(), 1.0);
    // A near-Nyquist term on each axis.
    for (int a = 0; a < 3; ++a) {
        int kmax = 0;
        for (const auto& t : f.terms()) kmax = std::max(kmax, std::abs(t.k[a]));
        EXPECT_EQ(kmax, int((n[a] - 1) / 2)) << a;
    }
    const Volume v = f.sample();
    EXPECT_EQ(v.rangeMin(), 0.0);
    EXPECT_EQ(v.rangeMax(), 1.0);
    for (int64_t i = 0; i < v.voxelCount(); ++i) {
        ASSERT_GE(v.valueAt(i), 0.0);
        ASSERT_LE(v.valueAt(i), 1.0);
    }
    // Periodic with period n.
    EXPECT_NEAR(f.value({1.5, 2.25, 3}), f.value({1.5 + 16, 2.25 - 17, 3 + 20}), 1e-12);
}

TEST(Generators, SphereAndGaussian) {
    const Dims n{21, 21, 21};
    const SphereField s(n, 6.0, 0.5);
    EXPECT_GT(s.value({10, 10, 10}), 0.999);
    EXPECT_NEAR(s.value({16, 10, 10}), 0.5, 1e-12);  // on the radius
    EXPECT_LT(s.value({0, 0, 0}), 1e-6);
    const GaussianField g(n, 3.0);
    EXPECT_DOUBLE_EQ(g.value({10, 10, 10}), 1.0);
    EXPECT_NEAR(g.value({13, 10, 10}), std::exp(-0.5), 1e-12);
    const Volume vs = s.sample();
    EXPECT_EQ(vs.rangeMin(), 0.0);
    EXPECT_EQ(vs.rangeMax(), 1.0);
    EXPECT_NEAR(vs.value(13, 10, 10), s.value({13, 10, 10}), 1e-6);
    EXPECT_THROW(GaussianField(n, 0.0), InputError);
    EXPECT_THROW(SphereField(n, 3.0, 0.0), InputError);
}
