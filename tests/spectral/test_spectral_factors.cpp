// Signed index, windows, phase-shift and derivative factors, 2D factors, and the problem traits.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "spectral/factors.hpp"
#include "spectral/hermitian.hpp"
#include "research/spectral_problems.hpp"

using namespace fsw::spectral;

namespace {
constexpr double kPi = 3.14159265358979323846;
}

TEST(SpectralIndex, SignedIndex) {
    const std::vector<int64_t> even{0, 1, 2, 3, 4, -3, -2, -1}, odd{0, 1, 2, 3, -3, -2, -1};
    for (int64_t q = 0; q < 8; ++q) EXPECT_EQ(signedIndex(q, 8), even[q]);
    for (int64_t q = 0; q < 7; ++q) EXPECT_EQ(signedIndex(q, 7), odd[q]);
    for (int64_t n : {1, 2, 7, 8, 41, 80})
        for (int64_t q = 0; q < n; ++q) {
            const int64_t xi = signedIndex(q, n);
            EXPECT_GT(2 * xi, -n);
            EXPECT_LE(2 * xi, n);
            EXPECT_EQ(binIndex(xi, n), q);
        }
    static_assert(signedIndex(4, 8) == 4 && signedIndex(5, 8) == -3 && halfLength(7) == 4);
}

TEST(SpectralWindow, ValuesAndSymmetry) {
    const int64_t n = 16;
    for (Window w : {Window::Rectangular, Window::Bartlett, Window::Hann, Window::Hamming}) {
        EXPECT_DOUBLE_EQ(windowValue(w, 0, n), 1.0);
        const auto f = windowFactors<double>(w, n);
        const auto h = windowFactors<double>(w, n, Layout::Half);
        ASSERT_EQ(h.size(), 9u);
        for (int64_t q = 1; q < n; ++q) EXPECT_DOUBLE_EQ(f[q], f[n - q]) << q;
        for (std::size_t q = 0; q < h.size(); ++q) EXPECT_EQ(h[q], f[q]);
    }
    EXPECT_DOUBLE_EQ(windowValue(Window::Rectangular, 8, n), 1.0);
    EXPECT_DOUBLE_EQ(windowValue(Window::Bartlett, 4, n), 0.5);
    EXPECT_DOUBLE_EQ(windowValue(Window::Bartlett, -4, n), 0.5);
    EXPECT_DOUBLE_EQ(windowValue(Window::Bartlett, 8, n), 0.0);
    EXPECT_NEAR(windowValue(Window::Hann, 4, n), 0.5, 1e-15);
    EXPECT_NEAR(windowValue(Window::Hann, 8, n), 0.0, 1e-15);
    EXPECT_NEAR(windowValue(Window::Hamming, 4, n), 0.54, 1e-15);
    EXPECT_NEAR(windowValue(Window::Hamming, 8, n), 0.08, 1e-15);
    // Odd length: xi = +-3 of 7.
    EXPECT_DOUBLE_EQ(windowValue(Window::Bartlett, 3, 7), 1.0 / 7.0);
    const auto f7 = windowFactors<float>(Window::Hann, 7);
    EXPECT_FLOAT_EQ(f7[3], float(0.5 + 0.5 * std::cos(2 * kPi * 3 / 7)));
    EXPECT_EQ(f7[3], f7[4]);
}

TEST(SpectralFactors, PhaseShift) {
    for (int64_t n : {7, 8, 80}) {
        const double f = 0.37;
        const auto F = phaseShiftFactors<double>(n, f);
        for (int64_t q = 0; q < n; ++q) {
            if (2 * q == n) {
                EXPECT_EQ(F[q], std::complex<double>(std::cos(kPi * f), 0));
                continue;
            }
            EXPECT_NEAR(std::abs(F[q]), 1.0, 1e-15);
            EXPECT_NEAR(std::abs(F[q] - std::polar(1.0, -2 * kPi * signedIndex(q, n) * f / n)), 0,
                        1e-14);
            EXPECT_EQ(F[(n - q) % n], std::conj(F[q])) << q;
        }
        const auto H = phaseShiftFactors<float>(n, f, Layout::Half);
        ASSERT_EQ(int64_t(H.size()), n / 2 + 1);
        for (std::size_t q = 0; q < H.size(); ++q) EXPECT_EQ(H[q], std::complex<float>(F[q]));
        for (const auto& v : phaseShiftFactors<double>(n, 0.0))
            EXPECT_EQ(v, std::complex<double>(1));
    }
    // An integer shift of one sample is exp(-2 pi i xi / n) everywhere (Nyquist: cos(pi) = -1).
    const auto one = phaseShiftFactors<double>(8, 1.0);
    for (int64_t q = 0; q < 8; ++q)
        EXPECT_NEAR(std::abs(one[q] - std::polar(1.0, -2 * kPi * q / 8)), 0, 1e-15);
}

TEST(SpectralFactors, Derivative) {
    const auto D = derivativeFactors<double>(8, 8);
    EXPECT_EQ(D[4], std::complex<double>(0));
    EXPECT_EQ(D[0], std::complex<double>(0));
    EXPECT_DOUBLE_EQ(D[1].imag(), 2 * kPi / 8);
    EXPECT_DOUBLE_EQ(D[7].imag(), -2 * kPi / 8);
    // After padding 8 -> 20 the scale stays the original length's, and +-4 are not Nyquist.
    const auto P = derivativeFactors<double>(20, 8);
    EXPECT_DOUBLE_EQ(P[4].imag(), 2 * kPi * 4 / 8);
    EXPECT_DOUBLE_EQ(P[16].imag(), -2 * kPi * 4 / 8);
    EXPECT_EQ(P[10], std::complex<double>(0));
    const auto O = derivativeFactors<float>(7, 7, Layout::Half);
    ASSERT_EQ(O.size(), 4u);
    EXPECT_FLOAT_EQ(O[3].imag(), float(2 * kPi * 3 / 7));
}

TEST(SpectralFactors, OuterProductEqualsTwoAxisMultiplies) {
    const SpectrumShape shape{{8, 7, 3}, Layout::Half};
    const PhaseShiftProblem<double> p{shape, 0.3, 0.8};
    const Spectrum<double> in = p.makeInput(2);
    const Spectrum<double> a = p.runCpu(in);
    Spectrum<double> b = in;
    phaseShift(b, 0, 0.3);
    phaseShift(b, 1, 0.8);
    EXPECT_LT(relativeMaxError(a.ptr(), b.ptr(), shape.storedSize()), 1e-15);
    EXPECT_LT(hermitianError(a), 1e-15);
}

// Every problem's runCpu is the direct operation, its input deterministic.
TEST(SpectralProblems, RunTheOperations) {
    const SpectrumShape shape{{12, 9, 4}, Layout::Half};
    {
        const ZeroPadProblem<float> p{shape, 1, 20};
        const auto in = p.makeInput(5);
        EXPECT_EQ(in.data, p.makeInput(5).data);
        const auto out = p.runCpu(in);
        EXPECT_EQ(out.shape, p.outputShape());
        EXPECT_EQ(out.data, zeroPad(in, 1, 20).data);
        EXPECT_GT(p.bytes(), 0);
    }
    {
        const CropProblem<double> p{shape, 0, 7};
        const auto in = p.makeInput();
        EXPECT_EQ(p.runCpu(in).data, crop(in, 0, 7).data);
        EXPECT_EQ(p.runCpu(in).shape.stored()[0], 4);
    }
    {
        const DerivativeProblem<double> p{shape, 2, 4};
        auto in = p.makeInput();
        const auto out = p.runCpu(in);
        derivative(in, 2, 4);
        EXPECT_EQ(out.data, in.data);
    }
    {
        const WindowProblem<float> p{shape, Window::Bartlett};
        auto in = p.makeInput();
        const auto out = p.runCpu(in);
        for (int a = 0; a < 3; ++a) applyWindow(in, a, Window::Bartlett);
        EXPECT_EQ(out.data, in.data);
    }
    {
        const SliceInverseFftProblem<float> p{{12, 9, 4}};
        const auto out = p.runCpu(p.makeInput(8));
        const auto x = randomField<float>({12, 9, 4}, 8);
        for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(out[i] / 108.0f, x[i], 1e-6);
        EXPECT_EQ(SliceInverseFftProblem<float>::tolerance(), 1e-5);
    }
    EXPECT_STREQ(ZeroPadProblem<double>::kName, "zero_pad");
}
