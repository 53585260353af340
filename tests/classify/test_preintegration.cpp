// Pre-integration tables (include/fsw/preintegration.hpp) against brute-force integration of
// the volume rendering integral along the segment, analytic cases (a constant TF, the
// diagonal, a peak between s_f and s_b), the length correction, lookup, and the OpenCL builder
// against the CPU's (skipped, with a message, when the ICD loader finds no OpenCL device).
//
// Stated tolerances (absolute, premultiplied RGBA in [0, 1]) and what was measured here:
//   Exact vs brute force (400k substeps)       kExactTolerance 2e-5   6.0e-6 (mostly the
//     reference's own error, 2.9e-6 by halving its step; 1.9e-6 against 2M substeps)
//   Fast vs brute force, opacity <= 0.05/unit  kFastLowOpacityTolerance 5e-4   7.4e-5
//   Fast opacity vs Exact opacity (both exact) kAlphaAgreement 1e-6   0
//   CPU vs OpenCL, fp64 device                 kOpenCLTolerance 1e-6   0 (bit-identical)
//   CPU vs OpenCL, float path                  kOpenCLFp32Tolerance 1e-5   1.9e-6
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>

#include "classify/preintegration_opencl.hpp"
#include "fsw/backend.hpp"
#include "fsw/error.hpp"
#include "fsw/preintegration.hpp"
#include "support/opencl_test.hpp"
#include "testing/renderer_traits.hpp"
#include "util/timer.hpp"

using namespace fsw;

namespace {

constexpr double kExactTolerance = 2e-5;
constexpr double kFastLowOpacityTolerance = 5e-4;
constexpr double kAlphaAgreement = 1e-6;
constexpr double kOpenCLTolerance = 1e-6;
constexpr double kOpenCLFp32Tolerance = 1e-5;
constexpr double kFloat = 2e-7;  // float rounding of values in [0, 1]

using Rgba = std::array<double, 4>;

// The volume rendering integral along the segment by brute force: n midpoint substeps of the
// TF itself (TransferFunction::evaluate), exact exponentials per substep, in double.
Rgba bruteForce(const TransferFunction& tf, double sf, double sb, double d, int n = 400000) {
    double T = 1.0, C[3] = {0, 0, 0};
    const double h = 1.0 / n;
    for (int i = 0; i < n; ++i) {
        const auto v = tf.evaluate(sf + (sb - sf) * ((i + 0.5) * h));
        const double tau = -std::log1p(-std::min(v[3], kPreintegrationMaxAlpha));
        const double al = -std::expm1(-d * tau * h);
        for (int c = 0; c < 3; ++c) C[c] += T * v[c] * al;
        T *= 1.0 - al;
    }
    return {C[0], C[1], C[2], 1.0 - T};
}

Rgba entry(const PreintegrationTable& t, int qf, int qb) {
    const float* e = &t.rgba[(std::size_t(qb) * std::size_t(t.size) + std::size_t(qf)) * 4];
    return {e[0], e[1], e[2], e[3]};
}

double maxDiff(const Rgba& a, const Rgba& b) {
    double m = 0;
    for (int c = 0; c < 4; ++c) m = std::max(m, std::fabs(a[c] - b[c]));
    return m;
}

// A random TF: 3-8 points, some steps (equal positions), random colours and opacities, some
// opaque.
TransferFunction randomTf(unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    const int n = 3 + int(rng() % 6);
    std::vector<double> x(static_cast<std::size_t>(n));
    for (double& v : x) v = U(rng);
    std::sort(x.begin(), x.end());
    if (n > 3) x[2] = x[1];  // a step
    std::vector<TFPoint> p;
    for (int i = 0; i < n; ++i) {
        const double a = U(rng) < 0.15 ? 1.0 : U(rng) * U(rng);
        p.push_back({x[std::size_t(i)], U(rng), U(rng), U(rng), a});
    }
    return TransferFunction(p);
}

// A sharp coloured peak (width 0.01 at 0.5) on a faint blue background.
TransferFunction sharpPeak() {
    return TransferFunction({{0.0, 0.0, 0.0, 1.0, 0.0},
                             {0.3, 0.0, 0.2, 1.0, 0.02},
                             {0.495, 0.0, 0.2, 1.0, 0.0},
                             {0.5, 1.0, 0.5, 0.0, 0.9},
                             {0.505, 1.0, 1.0, 1.0, 0.0},
                             {1.0, 1.0, 1.0, 1.0, 0.0}});
}

// Steps (equal positions) with colour jumps, an opaque band.
TransferFunction steps() {
    return TransferFunction({{0.0, 1.0, 0.0, 0.0, 0.1},
                             {0.4, 1.0, 0.0, 0.0, 0.1},
                             {0.4, 0.0, 1.0, 0.0, 0.7},
                             {0.6, 0.0, 0.0, 1.0, 1.0},
                             {0.7, 0.0, 0.0, 1.0, 1.0},
                             {0.7, 1.0, 1.0, 1.0, 0.0}});
}

// Opacity 0 -> 1 and colour 0 -> 1 over the same range: the exact build's hardest case
// (extinction and colour vary together).
TransferFunction opaqueRamp() {
    return TransferFunction({{0.2, 0.0, 1.0, 0.0, 0.0}, {0.8, 1.0, 0.0, 1.0, 1.0}});
}

// Opacity at most 0.05 per unit length: where the fast build's neglect of self-attenuation
// is small.
TransferFunction lowOpacity() {
    return TransferFunction({{0.0, 0.0, 0.0, 0.0, 0.0},
                             {0.3, 1.0, 0.3, 0.1, 0.04},
                             {0.6, 0.2, 0.5, 1.0, 0.01},
                             {1.0, 1.0, 1.0, 1.0, 0.05}});
}

struct NamedTf {
    std::string name;
    TransferFunction tf;
};

std::vector<NamedTf> testTfs() {
    return {{"ct-bone", TransferFunction::preset("ct-bone")},
            {"grey-ramp", TransferFunction::preset("grey-ramp")},
            {"iso-peak", TransferFunction::preset("iso-peak")},
            {"iso-solid", TransferFunction::preset("iso-solid")},
            {"sharp-peak", sharpPeak()},
            {"steps", steps()},
            {"opaque-ramp", opaqueRamp()},
            {"random-1", randomTf(1)},
            {"random-2", randomTf(2)},
            {"random-3", randomTf(3)}};
}

// (qf, qb) pairs on a table of `size`: the ends, the whole range both ways, random pairs.
std::vector<std::pair<int, int>> testPairs(int size, unsigned seed, int count) {
    std::vector<std::pair<int, int>> p = {{0, size - 1}, {size - 1, 0}};
    std::mt19937 rng(seed);
    while (int(p.size()) < count) {
        const int a = int(rng() % unsigned(size)), b = int(rng() % unsigned(size));
        if (a != b) p.push_back({a, b});
    }
    return p;
}

}  // namespace

// The brute-force reference converges: halving its step changes it by less than half the
// tolerance it checks (its error is O(h) at TF steps and opaque kinks, O(h^2) elsewhere).
TEST(Preintegration, BruteForceReferenceConverges) {
    double worst = 0;
    for (const auto& [name, tf] : testTfs())
        for (const auto& [a, b] : std::vector<std::pair<double, double>>{{0.0, 1.0}, {0.9, 0.3}}) {
            const Rgba r1 = bruteForce(tf, a, b, 1.8, 200000);
            const Rgba r2 = bruteForce(tf, a, b, 1.8, 400000);
            worst = std::max(worst, maxDiff(r1, r2));
            EXPECT_LE(maxDiff(r1, r2), kExactTolerance / 2) << name << " " << a << " " << b;
        }
    std::printf("brute force, 200k vs 400k substeps: max diff %.3g\n", worst);
}

// (a) Exact within kExactTolerance of brute force for every test TF, several lengths, random
// pairs; Fast within kFastLowOpacityTolerance where the opacity is low; both opacities equal.
TEST(Preintegration, ExactMatchesBruteForce) {
    const int size = 65;
    double worst = 0, worstAlphaAgree = 0;
    std::string worstWhat;
    for (const auto& [name, tf] : testTfs())
        for (const double d : {0.5, 1.0, 1.8}) {
            const PreintegrationTable ex = buildPreintegrationTable(tf, d, size);
            const PreintegrationTable fa =
                buildPreintegrationTable(tf, d, size, PreintegrationMethod::Fast);
            for (std::size_t i = 3; i < ex.rgba.size(); i += 4)
                worstAlphaAgree =
                    std::max(worstAlphaAgree, double(std::fabs(ex.rgba[i] - fa.rgba[i])));
            for (const auto& [qf, qb] : testPairs(size, unsigned(d * 10) + 7, 8)) {
                const Rgba ref =
                    bruteForce(tf, double(qf) / (size - 1), double(qb) / (size - 1), d);
                const double e = maxDiff(entry(ex, qf, qb), ref);
                if (e > worst) {
                    worst = e;
                    worstWhat = name + " d " + std::to_string(d) + " (" + std::to_string(qf) +
                                ", " + std::to_string(qb) + ")";
                }
                EXPECT_LE(e, kExactTolerance)
                    << name << " d " << d << " (" << qf << ", " << qb << ")";
            }
        }
    EXPECT_LE(worstAlphaAgree, kAlphaAgreement);
    std::printf("exact vs brute force: max error %.3g (%s); fast vs exact opacity: %.3g\n", worst,
                worstWhat.c_str(), worstAlphaAgree);
}

TEST(Preintegration, FastMatchesBruteForceAtLowOpacity) {
    const int size = 65;
    const TransferFunction tf = lowOpacity();
    double worst = 0;
    for (const double d : {0.5, 1.0}) {
        const PreintegrationTable fa =
            buildPreintegrationTable(tf, d, size, PreintegrationMethod::Fast);
        for (const auto& [qf, qb] : testPairs(size, 11, 12)) {
            const Rgba ref = bruteForce(tf, double(qf) / (size - 1), double(qb) / (size - 1), d);
            const double e = maxDiff(entry(fa, qf, qb), ref);
            worst = std::max(worst, e);
            EXPECT_LE(e, kFastLowOpacityTolerance) << "d " << d << " (" << qf << ", " << qb << ")";
        }
    }
    std::printf("fast vs brute force (opacity <= 0.05 per unit): max error %.3g\n", worst);
}

// (b) A constant TF: alpha = 1 - exp(-tau d), C = c alpha for every entry, both methods.
TEST(Preintegration, ConstantTfIsAnalytic) {
    const TransferFunction tf({{0.5, 0.2, 0.5, 0.9, 0.3}});
    const double d = 1.7, tau = -std::log(0.7);
    const double a = 1.0 - std::exp(-tau * d);
    for (const auto m : {PreintegrationMethod::Exact, PreintegrationMethod::Fast}) {
        const PreintegrationTable t = buildPreintegrationTable(tf, d, 64, m);
        double worst = 0;
        for (int qb = 0; qb < 64; ++qb)
            for (int qf = 0; qf < 64; ++qf)
                worst = std::max(worst, maxDiff(entry(t, qf, qb), {0.2 * a, 0.5 * a, 0.9 * a, a}));
        EXPECT_LE(worst, kFloat) << (m == PreintegrationMethod::Exact ? "exact" : "fast");
    }
}

// (c) The diagonal s_f == s_b is point sampling with opacity correction.
TEST(Preintegration, DiagonalIsPointSampling) {
    for (const auto& [name, tf] : testTfs())
        for (const auto m : {PreintegrationMethod::Exact, PreintegrationMethod::Fast}) {
            const double d = 1.3;
            const PreintegrationTable t = buildPreintegrationTable(tf, d, 128, m);
            for (int q = 0; q < 128; ++q) {
                const auto v = tf.evaluate(q / 127.0);
                const double a = 1.0 - std::pow(1.0 - std::min(v[3], kPreintegrationMaxAlpha), d);
                ASSERT_LE(maxDiff(entry(t, q, q), {v[0] * a, v[1] * a, v[2] * a, a}), kFloat)
                    << name << " q " << q;
            }
        }
}

// (d) A sharp peak strictly between s_f and s_b is integrated, not missed, while point
// sampling at s_f and s_b sees nothing.
TEST(Preintegration, PeakBetweenSamplesIsNotMissed) {
    const double A = 0.8;  // peak opacity per unit length, triangle 0.495 / 0.5 / 0.505
    const TransferFunction tf({{0.0, 1.0, 1.0, 1.0, 0.0},
                               {0.495, 1.0, 1.0, 1.0, 0.0},
                               {0.5, 1.0, 1.0, 1.0, A},
                               {0.505, 1.0, 1.0, 1.0, 0.0},
                               {1.0, 1.0, 1.0, 1.0, 0.0}});
    const double d = 1.0;
    // int tau ds over the peak = 0.01 int_0^1 -ln(1 - A t) dt, spread over |s_b - s_f| = 0.4.
    const double integral = 0.01 * (1.0 + (1.0 - A) * std::log(1.0 - A) / A);
    const double expected = 1.0 - std::exp(-d * integral / 0.4);
    EXPECT_EQ(tf.evaluate(0.3)[3], 0.0);
    EXPECT_EQ(tf.evaluate(0.7)[3], 0.0);
    for (const auto m : {PreintegrationMethod::Exact, PreintegrationMethod::Fast}) {
        const PreintegrationTable t = buildPreintegrationTable(tf, d, 11, m);  // s_q = q / 10
        EXPECT_EQ(entry(t, 3, 3)[3], 0.0);  // point sampling at s_f
        EXPECT_EQ(entry(t, 7, 7)[3], 0.0);  // and at s_b
        for (const auto& [qf, qb] : std::vector<std::pair<int, int>>{{3, 7}, {7, 3}}) {
            const Rgba e = entry(t, qf, qb);
            EXPECT_GT(e[3], 0.01);
            EXPECT_NEAR(e[3], expected, 1e-6) << qf << " " << qb;
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(e[c], e[3], 1e-6);  // white
        }
        // The same through a 256 x 256 table and bilinear lookup (0.3, 0.7 between nodes).
        const PreintegrationTable big = buildPreintegrationTable(tf, d, 256, m);
        float out[4];
        big.lookup(0.3f, 0.7f, TableLookup::Bilinear, out);
        EXPECT_NEAR(out[3], expected, 1e-4);
        big.lookup(0.3f, 0.3f, TableLookup::Nearest, out);
        EXPECT_EQ(out[3], 0.0f);
    }
}

// (f) The length correction: exact for a constant TF, an approximation otherwise.
TEST(Preintegration, CorrectForLength) {
    const TransferFunction flat({{0.5, 0.2, 0.5, 0.9, 0.3}});
    const PreintegrationTable t1 = buildPreintegrationTable(flat, 1.0, 32);
    for (const double d2 : {0.4, 1.7, 3.0}) {
        const PreintegrationTable c = correctForLength(t1, d2);
        EXPECT_EQ(c.size, 32);
        EXPECT_EQ(c.length, d2);
        EXPECT_LE(test::tableDifference(c, buildPreintegrationTable(flat, d2, 32)), 1e-6) << d2;
    }
    EXPECT_LE(test::tableDifference(correctForLength(t1, 1.0), t1), 0.0);

    // A varying TF: the correction is the paper's approximation; measured and bounded.
    const TransferFunction bone = TransferFunction::preset("ct-bone");
    const PreintegrationTable b1 = buildPreintegrationTable(bone, 1.0, 64);
    const double e =
        test::tableDifference(correctForLength(b1, 1.3), buildPreintegrationTable(bone, 1.3, 64));
    std::printf("ct-bone: correctForLength(1 -> 1.3) vs a table built for 1.3: max diff %.3g\n", e);
    EXPECT_LE(e, 0.05);

    float out[4];
    const float zero[4] = {0, 0, 0, 0}, opaque[4] = {0.5f, 0.25f, 0.125f, 1.0f};
    correctEntryForLength(zero, 2.0, out);
    for (float v : out) EXPECT_EQ(v, 0.0f);
    correctEntryForLength(opaque, 0.5, out);
    for (int c = 0; c < 4; ++c) EXPECT_EQ(out[c], opaque[c]);
    const float half[4] = {0.25f, 0.1f, 0.0f, 0.5f};
    correctEntryForLength(half, 2.0, out);  // a' = 1 - 0.5^2 = 0.75, C' = C * 1.5
    EXPECT_FLOAT_EQ(out[3], 0.75f);
    EXPECT_FLOAT_EQ(out[0], 0.375f);
    EXPECT_FLOAT_EQ(out[1], 0.15f);
}

TEST(Preintegration, BadInputThrows) {
    const TransferFunction tf = TransferFunction::preset("ct-bone");
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    EXPECT_THROW(buildPreintegrationTable(tf, 1.0, 1), InputError);
    EXPECT_THROW(buildPreintegrationTable(tf, 1.0, 4097), InputError);
    EXPECT_THROW(buildPreintegrationTable(tf, 0.0, 16), InputError);
    EXPECT_THROW(buildPreintegrationTable(tf, -1.0, 16), InputError);
    EXPECT_THROW(buildPreintegrationTable(tf, nan, 16), InputError);
    EXPECT_THROW(buildPreintegrationTable(tf, inf, 16, PreintegrationMethod::Fast), InputError);
    EXPECT_THROW(buildPreintegrationTableOpenCL(-1, tf, nan, 16), InputError);
    EXPECT_THROW(buildPreintegrationTableOpenCL(-1, tf, 1.0, 1), InputError);
    const PreintegrationTable t = buildPreintegrationTable(tf, 1.0, 8);
    EXPECT_THROW(correctForLength(t, 0.0), InputError);
    EXPECT_THROW(correctForLength(t, nan), InputError);
    PreintegrationTable broken = t;
    broken.rgba.pop_back();
    EXPECT_THROW(correctForLength(broken, 2.0), InputError);
    broken = t;
    broken.size = 1;
    EXPECT_THROW(correctForLength(broken, 2.0), InputError);
}

TEST(Preintegration, Lookup) {
    const PreintegrationTable t = buildPreintegrationTable(TransferFunction::preset("ct-bone"), 1.0,
                                                           256, PreintegrationMethod::Exact);
    float n[4], b[4];
    double worst = 0;
    for (int qb = 0; qb < 256; ++qb)
        for (int qf = 0; qf < 256; ++qf) {
            const float sf = float(qf) / 255.0f, sb = float(qb) / 255.0f;
            t.lookup(sf, sb, TableLookup::Nearest, n);
            t.lookup(sf, sb, TableLookup::Bilinear, b);
            const Rgba e = entry(t, qf, qb);
            for (int c = 0; c < 4; ++c) {
                EXPECT_EQ(n[c], float(e[c]));
                worst = std::max(worst, double(std::fabs(n[c] - b[c])));
            }
        }
    EXPECT_EQ(worst, 0.0) << "nearest vs bilinear at the grid points";
    // Half-way between nodes: the mean of the four.
    t.lookup(10.5f / 255.0f, 20.5f / 255.0f, TableLookup::Bilinear, b);
    for (int c = 0; c < 4; ++c) {
        const double m = (entry(t, 10, 20)[c] + entry(t, 11, 20)[c] + entry(t, 10, 21)[c] +
                          entry(t, 11, 21)[c]) /
                         4;
        EXPECT_NEAR(b[c], m, 1e-6);
    }
    // Clamped outside [0, 1]; NaN reads as 0.
    t.lookup(-0.5f, 2.0f, TableLookup::Bilinear, b);
    t.lookup(std::nanf(""), 1.0f, TableLookup::Nearest, n);
    for (int c = 0; c < 4; ++c) {
        EXPECT_EQ(b[c], float(entry(t, 0, 255)[c]));
        EXPECT_EQ(n[c], float(entry(t, 0, 255)[c]));
    }
}

TEST(Preintegration, ThreadCountDoesNotChangeTheTable) {
    const TransferFunction tf = randomTf(5);
    for (const auto m : {PreintegrationMethod::Exact, PreintegrationMethod::Fast}) {
        const PreintegrationTable a = buildPreintegrationTable(tf, 1.4, 96, m, 1);
        const PreintegrationTable b = buildPreintegrationTable(tf, 1.4, 96, m, 0);
        EXPECT_EQ(a.rgba, b.rgba);
    }
}

// Build time of a 256 x 256 table on the CPU (reported, not checked).
TEST(Preintegration, BuildTime256) {
    for (const auto& [name, tf] : testTfs()) {
        if (name != "ct-bone" && name != "opaque-ramp" && name != "random-1") continue;
        Timer t;
        buildPreintegrationTable(tf, 1.0, 256, PreintegrationMethod::Exact);
        const double ex = t.ms();
        t.reset();
        buildPreintegrationTable(tf, 1.0, 256, PreintegrationMethod::Fast);
        std::printf("CPU 256x256 %s: exact %.1f ms, fast %.2f ms\n", name.c_str(), ex, t.ms());
    }
}

// (e) The OpenCL builder equals the CPU's to float rounding (fp64 devices; the float path to
// kOpenCLFp32Tolerance).
class OpenCLPreintegration : public test::OpenCLBackendTest {};

TEST_F(OpenCLPreintegration, MatchesCpu) {
    const int device = resolveOpenCLDevice(-1);
    for (const auto& [name, tf] : testTfs()) {
        if (name != "ct-bone" && name != "sharp-peak" && name != "opaque-ramp" &&
            name != "random-2")
            continue;
        for (const auto m : {PreintegrationMethod::Exact, PreintegrationMethod::Fast}) {
            const char* mn = m == PreintegrationMethod::Exact ? "exact" : "fast";
            Timer t;
            const PreintegrationTable cpu = buildPreintegrationTable(tf, 1.3, 256, m);
            const double cpuMs = t.ms();
            t.reset();
            const PreintegrationTable gpu = buildPreintegrationTableOpenCL(device, tf, 1.3, 256, m);
            const double gpuMs = t.ms();
            EXPECT_EQ(gpu.size, 256);
            EXPECT_EQ(gpu.length, 1.3);
            EXPECT_EQ(gpu.method, m);
            const double e = test::tableDifference(cpu, gpu);
            EXPECT_LE(e, kOpenCLTolerance) << name << " " << mn;
            std::printf("256x256 %s %s: CPU %.1f ms, OpenCL %.1f ms, max diff %.3g\n", name.c_str(),
                        mn, cpuMs, gpuMs, e);
        }
    }
}

TEST_F(OpenCLPreintegration, FloatPathMatchesCpu) {
    const int device = resolveOpenCLDevice(-1);
    setenv("FSW_OPENCL_FP32", "1", 1);
    for (const auto& [name, tf] : testTfs()) {
        if (name != "ct-bone" && name != "iso-solid" && name != "opaque-ramp") continue;
        for (const auto m : {PreintegrationMethod::Exact, PreintegrationMethod::Fast}) {
            const PreintegrationTable cpu = buildPreintegrationTable(tf, 1.3, 128, m);
            const PreintegrationTable gpu = buildPreintegrationTableOpenCL(device, tf, 1.3, 128, m);
            const double e = test::tableDifference(cpu, gpu);
            EXPECT_LE(e, kOpenCLFp32Tolerance) << name;
            std::printf("float path, 128x128 %s %s: max diff %.3g\n", name.c_str(),
                        m == PreintegrationMethod::Exact ? "exact" : "fast", e);
        }
    }
    unsetenv("FSW_OPENCL_FP32");
}
