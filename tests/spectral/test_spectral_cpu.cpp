// The spectral CPU reference against analytic answers: zero-padding zoom, crop, sub-sample
// shift and derivative on band-limited periodic signals (1D, 2D, 3D; odd and even lengths;
// full C2C and R2C half layouts; float and double), the Nyquist rules of an even length, and
// Hermitian preservation.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <random>
#include <vector>

#include "research/spectral_problems.hpp"
#include "spectral/factors.hpp"
#include "spectral/hermitian.hpp"
#include "spectral/resize.hpp"
#include "spectral/spectrum.hpp"

using namespace fsw::spectral;

namespace {

constexpr double kPi = 3.14159265358979323846;

template <typename T>
constexpr double exactTolerance() {
    return std::is_same_v<T, float> ? 2e-6 : 1e-12;  // relative RMS
}

// One term: prod_{a in nyquist} cos(pi t_a) * amp cos(sum_{a not in nyquist} 2 pi k_a t_a / n_a
// + phase). Sampled at integers, a Nyquist axis carries (-1)^n: the term's band-limited
// interpolant is this product (the split / cos rules must give exactly that).
struct Wave {
    std::array<int64_t, 3> k{0, 0, 0};
    unsigned nyquist = 0;  // bit a: axis a at its Nyquist frequency n_a / 2 (even n_a)
    double amp = 1, phase = 0;
};

struct Signal {
    Dims3 n{1, 1, 1};
    std::vector<Wave> waves;

    // d: -1 for the value, else the derivative along axis d (in samples of n).
    double eval(const std::array<double, 3>& t, int d) const {
        double sum = 0;
        for (const Wave& w : waves) {
            double arg = w.phase, c = 1, dc = 0;
            for (int a = 0; a < 3; ++a) {
                if (w.nyquist & (1u << a)) {
                    if (a == d) {
                        dc = -kPi * std::sin(kPi * t[a]);
                    } else {
                        c *= std::cos(kPi * t[a]);
                    }
                } else {
                    arg += 2 * kPi * double(w.k[a]) * t[a] / double(n[a]);
                }
            }
            if (d < 0) {
                sum += w.amp * c * std::cos(arg);
            } else if (w.nyquist & (1u << d)) {
                sum += w.amp * c * dc * std::cos(arg);
            } else {
                sum += -w.amp * c * std::sin(arg) * 2 * kPi * double(w.k[d]) / double(n[d]);
            }
        }
        return sum;
    }
};

// Random waves with |k_a| <= kmax[a] (kmax[a] < n_a / 2: band-limited), plus a DC term.
Signal randomSignal(const Dims3& n, const Dims3& kmax, int count, uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> amp(0.2, 1.0), phase(0, 2 * kPi);
    Signal s;
    s.n = n;
    s.waves.push_back({{0, 0, 0}, 0, amp(rng), 0});
    for (int i = 0; i < count; ++i) {
        Wave w;
        for (int a = 0; a < 3; ++a) {
            std::uniform_int_distribution<int64_t> k(-kmax[a], kmax[a]);
            // The first wave sits at the band edge on every axis.
            w.k[a] = i == 0 ? kmax[a] : k(rng);
        }
        w.amp = amp(rng);
        w.phase = phase(rng);
        s.waves.push_back(w);
    }
    return s;
}

Dims3 bandOf(const Dims3& n) {
    return {(n[0] - 1) / 2, (n[1] - 1) / 2, (n[2] - 1) / 2};
}

std::vector<double> samples(const Signal& s) {
    std::vector<double> x;
    x.reserve(std::size_t(s.n[0] * s.n[1] * s.n[2]));
    for (int64_t i2 = 0; i2 < s.n[2]; ++i2)
        for (int64_t i1 = 0; i1 < s.n[1]; ++i1)
            for (int64_t i0 = 0; i0 < s.n[0]; ++i0)
                x.push_back(s.eval({double(i0), double(i1), double(i2)}, -1));
    return x;
}

// What runs on the spectrum: resize to m, shift each axis by shift[a] (samples of m), then the
// derivative along derivAxis (if >= 0) with respect to the original samples.
struct Ops {
    Dims3 m{1, 1, 1};
    std::array<double, 3> shift{0, 0, 0};
    int derivAxis = -1;
};

struct Result {
    std::vector<double> y;      // inverse / prod(m)
    double imagRel = 0;         // full layout: max |imag| / max |real| after the C2C inverse
    double hermitian = 0;       // hermitianError of the final spectrum
    Spectrum<double> spectrum;  // final spectrum, in double
};

template <typename T>
Result runOps(const std::vector<double>& x, const Dims3& n, Layout layout, const Ops& ops) {
    std::vector<T> xt(x.begin(), x.end());
    Spectrum<T> X = layout == Layout::Full ? forwardFull(xt.data(), n) : forwardHalf(xt.data(), n);
    X = resize(X, ops.m);
    for (int a = 0; a < 3; ++a)
        if (ops.shift[a] != 0) phaseShift(X, a, ops.shift[a]);
    if (ops.derivAxis >= 0) derivative(X, ops.derivAxis, n[ops.derivAxis]);
    Result r;
    r.hermitian = hermitianError(X);
    r.spectrum.shape = X.shape;
    r.spectrum.data.assign(X.data.begin(), X.data.end());
    const double norm = double(ops.m[0] * ops.m[1] * ops.m[2]);
    if (layout == Layout::Full) {
        const auto z = inverseFull(X);
        double re = 0, im = 0;
        for (const auto& v : z) {
            r.y.push_back(double(v.real()) / norm);
            re = std::max(re, double(std::abs(v.real())));
            im = std::max(im, double(std::abs(v.imag())));
        }
        r.imagRel = re > 0 ? im / re : im;
    } else {
        const auto z = inverseHalf(X);
        for (T v : z) r.y.push_back(double(v) / norm);
    }
    return r;
}

// Relative RMS of y against the analytic values at t_a = (j_a - shift_a) n_a / m_a.
double relRmsError(const Signal& s, const Ops& ops, const std::vector<double>& y) {
    double err2 = 0, ref2 = 0;
    std::size_t idx = 0;
    for (int64_t j2 = 0; j2 < ops.m[2]; ++j2)
        for (int64_t j1 = 0; j1 < ops.m[1]; ++j1)
            for (int64_t j0 = 0; j0 < ops.m[0]; ++j0, ++idx) {
                const std::array<int64_t, 3> j{j0, j1, j2};
                std::array<double, 3> t;
                for (int a = 0; a < 3; ++a)
                    t[a] = (double(j[a]) - ops.shift[a]) * double(s.n[a]) / double(ops.m[a]);
                const double ref = s.eval(t, ops.derivAxis);
                err2 += (y[idx] - ref) * (y[idx] - ref);
                ref2 += ref * ref;
            }
    return std::sqrt(err2 / std::max(ref2, 1e-300));
}

Dims3 zoomed(const Dims3& n, double zoom, unsigned axes = 7) {
    Dims3 m = n;
    for (int a = 0; a < 3; ++a)
        if ((axes & (1u << a)) && n[a] > 1)
            m[a] = std::max<int64_t>(n[a], std::llround(zoom * double(n[a])));
    return m;
}

struct Worst {
    double err = 0, imag = 0;
    void add(double e, double i) {
        err = std::max(err, e);
        imag = std::max(imag, i);
    }
};

// Runs ops on signal s in both layouts, checks exactness (and realness for the C2C path).
// `expected` (default: s itself) gives the analytic answer.
template <typename T>
void checkExact(const Signal& s, const Ops& ops, Worst& worst, const char* what,
                const Signal* expected = nullptr) {
    const std::vector<double> x = samples(s);
    for (Layout layout : {Layout::Full, Layout::Half}) {
        const Result r = runOps<T>(x, s.n, layout, ops);
        const double e = relRmsError(expected ? *expected : s, ops, r.y);
        worst.add(e, r.imagRel);
        ASSERT_LE(e, exactTolerance<T>())
            << what << (layout == Layout::Full ? " full" : " half") << " n=" << s.n[0] << "x"
            << s.n[1] << "x" << s.n[2] << " m=" << ops.m[0] << "x" << ops.m[1] << "x" << ops.m[2]
            << " shift=" << ops.shift[0] << "," << ops.shift[1] << "," << ops.shift[2]
            << " deriv=" << ops.derivAxis;
        if (layout == Layout::Full) {
            ASSERT_LE(r.imagRel, (std::is_same_v<T, float> ? 1e-6 : 1e-13)) << what;
        }
    }
}

template <typename T>
void exact1D(Worst& worst) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0, 1);
    for (int64_t n : {7, 8, 15, 16, 41, 80})
        for (double zoom : {1.0, 1.3, 2.0, 3.7, 10.0})
            for (int deriv : {-1, 0}) {
                const Signal s =
                    randomSignal({n, 1, 1}, bandOf({n, 1, 1}), 6, uint64_t(n * 31 + deriv));
                Ops ops;
                ops.m = zoomed(s.n, zoom);
                ops.derivAxis = deriv;
                checkExact<T>(s, ops, worst, "1D");
                ops.shift[0] = u(rng);
                checkExact<T>(s, ops, worst, "1D shift");
            }
}

template <typename T>
void exact2D(Worst& worst) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(0, 1);
    const std::vector<Dims3> sizes{{7, 8, 1}, {16, 15, 1}, {41, 80, 1}};
    for (const Dims3& n : sizes)
        for (double zoom : {1.0, 1.3, 2.5, 10.0}) {
            if (zoom > 5 && n[0] * n[1] > 500) continue;
            for (int deriv : {-1, 0, 1}) {
                const Signal s = randomSignal(n, bandOf(n), 8, uint64_t(n[0] * 7 + n[1] + deriv));
                Ops ops;
                ops.m = zoomed(n, zoom);
                ops.derivAxis = deriv;
                ops.shift = {u(rng), u(rng), 0};
                checkExact<T>(s, ops, worst, "2D");
            }
        }
    // The 41 x 80 slice zoomed 10x (410 x 800), shifted.
    const Dims3 n{41, 80, 1};
    const Signal s = randomSignal(n, bandOf(n), 8, 99);
    Ops ops;
    ops.m = zoomed(n, 10.0);
    ops.shift = {u(rng), u(rng), 0};
    checkExact<T>(s, ops, worst, "2D 410x800");
}

template <typename T>
void exact3D(Worst& worst) {
    std::mt19937_64 rng(13);
    std::uniform_real_distribution<double> u(0, 1);
    const std::vector<Dims3> sizes{{7, 8, 15}, {16, 7, 8}};
    for (const Dims3& n : sizes)
        for (double zoom : {1.0, 1.3, 2.2})
            for (int deriv : {-1, 0, 1, 2}) {
                const Signal s = randomSignal(n, bandOf(n), 8, uint64_t(n[0] + 5 * n[2] + deriv));
                Ops ops;
                ops.m = zoomed(n, zoom);
                ops.derivAxis = deriv;
                ops.shift = {u(rng), u(rng), u(rng)};
                checkExact<T>(s, ops, worst, "3D");
            }
    // Zoom 10 on a small volume (70 x 80 x 50).
    const Dims3 n{7, 8, 5};
    const Signal s = randomSignal(n, bandOf(n), 6, 5);
    Ops ops;
    ops.m = zoomed(n, 10.0);
    ops.derivAxis = 1;
    ops.shift = {u(rng), u(rng), u(rng)};
    checkExact<T>(s, ops, worst, "3D zoom 10");
}

template <typename T>
void printWorst(const char* what, const Worst& w) {
    std::printf("[ spectral ] %s %s: worst relative RMS %.3g, worst imag/real %.3g\n", what,
                std::is_same_v<T, float> ? "float" : "double", w.err, w.imag);
}

// Runs check(T{}, worst) in double and in float and prints the worst of each.
template <typename Check>
void inBothPrecisions(const char* what, Check check) {
    Worst d, f;
    check(double{}, d);
    check(float{}, f);
    printWorst<double>(what, d);
    printWorst<float>(what, f);
}

}  // namespace

TEST(SpectralExactness, OneDimensional) {
    inBothPrecisions("1D", [](auto t, Worst& w) { exact1D<decltype(t)>(w); });
}

TEST(SpectralExactness, TwoDimensional) {
    inBothPrecisions("2D", [](auto t, Worst& w) { exact2D<decltype(t)>(w); });
}

TEST(SpectralExactness, ThreeDimensional) {
    inBothPrecisions("3D", [](auto t, Worst& w) { exact3D<decltype(t)>(w); });
}

// The shift theorem on the K axis of the mixed-domain step: pad only along k, shift only j.
TEST(SpectralExactness, SingleAxisPadAndShift) {
    Worst d, f;
    const Dims3 n{8, 7, 16};
    const Signal s = randomSignal(n, bandOf(n), 8, 3);
    for (int axis = 0; axis < 3; ++axis) {
        Ops ops;
        ops.m = zoomed(n, 2.7, 1u << axis);
        ops.shift[(axis + 1) % 3] = 0.37;
        ops.derivAxis = (axis + 2) % 3;
        checkExact<double>(s, ops, d, "single axis");
        checkExact<float>(s, ops, f, "single axis");
    }
}

// Crop n -> m < n of a signal band-limited below m/2 (and, for even m, with energy exactly at
// m/2, which the fold must turn into the real Nyquist bin) gives the decimated samples.
TEST(SpectralExactness, CropDecimates) {
    Worst d, f;
    const std::vector<std::pair<Dims3, Dims3>> cases{{{16, 1, 1}, {8, 1, 1}},
                                                     {{41, 1, 1}, {20, 1, 1}},
                                                     {{80, 1, 1}, {33, 1, 1}},
                                                     {{15, 16, 1}, {10, 7, 1}},
                                                     {{16, 15, 12}, {12, 9, 6}}};
    for (const auto& [n, m] : cases) {
        Signal s = randomSignal(n, bandOf(m), 6, uint64_t(n[0] + m[0]));
        // For even m along axis 0: a wave at k0 = m0/2 (not band-limited at m, yet sampled at
        // t = j n/m it is (-1)^j cos(phase + ...), what the fold produces).
        if (m[0] % 2 == 0) s.waves.push_back({{m[0] / 2, 0, 0}, 0, 0.7, 0.4});
        Ops ops;
        ops.m = m;
        checkExact<double>(s, ops, d, "crop");
        checkExact<float>(s, ops, f, "crop");
        ops.derivAxis = 0;
        if (m[0] % 2 == 0) s.waves.pop_back();  // its derivative at the samples is not 0
        checkExact<double>(s, ops, d, "crop deriv");
        checkExact<float>(s, ops, f, "crop deriv");
    }
    printWorst<double>("crop", d);
    printWorst<float>("crop", f);
}

// Even n with energy in the Nyquist bin: x[n] = cos(pi n) (and products with band-limited
// waves on other axes). Zoom must give cos(pi t) (the split rule), an unpadded shift
// cos(pi (n - f)) (the cos rule), the derivative -pi sin(pi t) (0 at the samples), and every
// result must be real.
TEST(SpectralNyquist, SplitAndCosRules) {
    Worst d, f;
    std::mt19937_64 rng(21);
    std::uniform_real_distribution<double> u(0, 1);
    const std::vector<Dims3> sizes{{8, 1, 1}, {16, 1, 1}, {80, 1, 1},
                                   {8, 7, 1}, {16, 8, 1}, {8, 6, 4}};
    for (const Dims3& n : sizes) {
        Signal s = randomSignal(n, bandOf(n), 4, uint64_t(n[0] * n[1]));
        s.waves.push_back({{0, 0, 0}, 1u, 0.9, 0});  // cos(pi n0)
        if (n[1] > 1) {
            // cos(pi n0) cos(2 pi k1 n1 / n1 + phase), and the corner when n1 is even.
            s.waves.push_back({{0, (n[1] - 1) / 2, 0}, 1u, 0.6, 1.1});
            if (n[1] % 2 == 0) s.waves.push_back({{0, 0, 0}, 3u, 0.5, 0});
        }
        if (n[2] > 1) s.waves.push_back({{1, 0, 0}, 4u, 0.4, 0.3});
        for (double zoom : {1.0, 1.5, 4.0})
            for (bool shift : {false, true})
                for (int deriv : {-1, 0}) {
                    Ops ops;
                    ops.m = zoomed(n, zoom);
                    ops.derivAxis = deriv;
                    if (shift)
                        for (int a = 0; a < 3; ++a) ops.shift[a] = n[a] > 1 ? u(rng) : 0.0;
                    // Unpadded, the shifted Nyquist bin is real (cos rule): its samples
                    // cos(pi f) (-1)^n interpolate to cos(pi f) cos(pi t), whose derivative
                    // at the samples is 0 (a Nyquist bin cannot hold sin(pi t)).
                    Signal expected = s;
                    if (shift && deriv == 0 && ops.m[0] == n[0])
                        for (Wave& w : expected.waves)
                            if (w.nyquist & 1u) w.amp = 0;
                    checkExact<double>(s, ops, d, "nyquist", &expected);
                    checkExact<float>(s, ops, f, "nyquist", &expected);
                }
    }
    printWorst<double>("nyquist", d);
    printWorst<float>("nyquist", f);
}

// Without the rules the result is not real: the checker sees it.
TEST(SpectralNyquist, NaiveRulesBreakHermitianSymmetry) {
    const Dims3 n{8, 1, 1};
    const auto x = randomField<double>(n, 5);
    const Spectrum<double> X = forwardFull(x.data(), n);
    EXPECT_LT(hermitianError(X), 1e-15);

    // Naive padding: the whole Nyquist bin at +n/2.
    Spectrum<double> P = zeroPad(X, 0, 20);
    EXPECT_LT(hermitianError(P), 1e-15);
    P.data[4] += P.data[20 - 4];
    P.data[20 - 4] = 0;
    EXPECT_GT(hermitianError(P), 1e-3);

    // Naive shift: exp(-i pi f) on the Nyquist bin.
    Spectrum<double> S = X;
    std::vector<std::complex<double>> naive(8);
    for (int64_t q = 0; q < 8; ++q)
        naive[q] = std::polar(1.0, -2 * kPi * double(signedIndex(q, 8)) * 0.3 / 8);
    multiplyAlongAxis(S.ptr(), S.shape, 0, naive.data());
    EXPECT_GT(hermitianError(S), 1e-3);
    Spectrum<double> G = X;
    phaseShift(G, 0, 0.3);
    EXPECT_LT(hermitianError(G), 1e-15);
    double im = 0;
    for (const auto& v : inverseFull(S)) im = std::max(im, std::abs(v.imag()));
    EXPECT_GT(im, 1e-3);
}

namespace {

// A chain of operations on a spectrum of random real data (energy at every frequency,
// Nyquist included).
struct Chain {
    const char* name;
    Dims3 m;
    std::array<double, 3> shift;
    int deriv;
    bool window;
};

template <typename T>
Spectrum<T> applyChain(Spectrum<T> X, const Chain& c, const Dims3& n) {
    if (c.window)
        for (int a = 0; a < 3; ++a) applyWindow(X, a, Window::Hamming);
    X = resize(X, c.m);
    for (int a = 0; a < 3; ++a)
        if (c.shift[a] != 0) phaseShift(X, a, c.shift[a]);
    if (c.deriv >= 0) derivative(X, c.deriv, n[c.deriv]);
    return X;
}

std::vector<Chain> chains() {
    return {{"pad", {14, 12, 9}, {0, 0, 0}, -1, false},
            {"crop", {5, 4, 4}, {0, 0, 0}, -1, false},
            {"crop even", {6, 4, 6}, {0, 0, 0}, -1, false},
            {"shift", {8, 7, 6}, {0.3, 0.71, 0.5}, -1, false},
            {"derivative", {8, 7, 6}, {0, 0, 0}, 0, false},
            {"derivative odd", {8, 7, 6}, {0, 0, 0}, 1, false},
            {"window", {8, 7, 6}, {0, 0, 0}, -1, true},
            {"pad shift deriv", {20, 15, 13}, {0.25, 0.9, 0.6}, 2, false},
            {"crop shift", {6, 5, 4}, {0.4, 0.2, 0.5}, 0, true}};
}

}  // namespace

// Every operation keeps a Hermitian spectrum Hermitian: after the C2C inverse the imaginary
// part is ~0 (double: ~1e-15 of the real part; float: <= 1e-6).
TEST(SpectralHermitian, OperationsPreserveSymmetry) {
    const Dims3 n{8, 7, 6};
    const auto xd = randomField<double>(n, 17);
    const std::vector<float> xf(xd.begin(), xd.end());
    double worstD = 0, worstF = 0;
    for (const Chain& c : chains()) {
        const Spectrum<double> D = applyChain(forwardFull(xd.data(), n), c, n);
        const Spectrum<float> F = applyChain(forwardFull(xf.data(), n), c, n);
        EXPECT_LT(hermitianError(D), 1e-14) << c.name;
        EXPECT_LT(hermitianError(F), 1e-6) << c.name;
        auto imagRel = [](const auto& z) {
            double re = 0, im = 0;
            for (const auto& v : z) {
                re = std::max(re, double(std::abs(v.real())));
                im = std::max(im, double(std::abs(v.imag())));
            }
            return im / re;
        };
        const double id = imagRel(inverseFull(D)), iff = imagRel(inverseFull(F));
        worstD = std::max(worstD, id);
        worstF = std::max(worstF, iff);
        EXPECT_LT(id, 1e-14) << c.name;
        EXPECT_LT(iff, 1e-6) << c.name;
    }
    std::printf("[ spectral ] Hermitian: worst imag/real double %.3g, float %.3g\n", worstD,
                worstF);
}

TEST(SpectralHermitian, FixupRestoresSymmetry) {
    for (const SpectrumShape shape :
         {SpectrumShape{{8, 7, 6}, Layout::Full}, SpectrumShape{{8, 7, 6}, Layout::Half},
          SpectrumShape{{7, 6, 5}, Layout::Half}}) {
        HermitianFixupProblem<double> p{shape, 1e-2};
        const Spectrum<double> in = p.makeInput(3);
        EXPECT_GT(hermitianError(in), 1e-3);
        const Spectrum<double> out = p.runCpu(in);
        EXPECT_EQ(hermitianError(out), 0.0);
        // The fixup only moves the input by the size of its asymmetry.
        EXPECT_LT(relativeMaxError(out.ptr(), in.ptr(), in.shape.storedSize()), 2e-2);
        if (shape.layout == Layout::Full) {
            double im = 0;
            for (const auto& v : inverseFull(out)) im = std::max(im, std::abs(v.imag()));
            EXPECT_LT(im, 1e-13);
        }
    }
}

// The R2C half-spectrum path equals the C2C path: on the stored bins, and after the inverse.
TEST(SpectralHalf, EqualsFullLayout) {
    for (const Dims3 n : {Dims3{8, 7, 6}, Dims3{7, 8, 5}, Dims3{16, 1, 1}, Dims3{15, 1, 1}}) {
        const auto xd = randomField<double>(n, 23);
        const std::vector<float> xf(xd.begin(), xd.end());
        for (Chain c : chains()) {
            for (int a = 1; a < 3; ++a)
                if (n[a] == 1) {
                    c.m[a] = 1;
                    c.shift[a] = 0;
                    if (c.deriv == a) c.deriv = 0;
                }
            auto check = [&](auto tag, const auto& x, double tolSpec, double tolReal) {
                using T = decltype(tag);
                const Spectrum<T> full = applyChain(forwardFull(x.data(), n), c, n);
                const Spectrum<T> half = applyChain(forwardHalf(x.data(), n), c, n);
                ASSERT_EQ(half.shape, (SpectrumShape{full.shape.n, Layout::Half}));
                // Stored bins of the half layout vs the same bins of the full one.
                const Dims3 s = half.shape.stored();
                std::vector<std::complex<T>> restricted;
                for (int64_t k2 = 0; k2 < s[2]; ++k2)
                    for (int64_t k1 = 0; k1 < s[1]; ++k1)
                        for (int64_t k0 = 0; k0 < s[0]; ++k0)
                            restricted.push_back(
                                full.data[k0 + full.shape.n[0] * (k1 + full.shape.n[1] * k2)]);
                EXPECT_LT(relativeMaxError(half.ptr(), restricted.data(), half.shape.storedSize()),
                          tolSpec)
                    << c.name << " n0=" << n[0];
                const auto zf = inverseFull(full);
                const auto zh = inverseHalf(half);
                std::vector<T> re;
                for (const auto& v : zf) re.push_back(v.real());
                EXPECT_LT(relativeMaxError(zh.data(), re.data(), int64_t(re.size())), tolReal)
                    << c.name << " n0=" << n[0];
            };
            check(double{}, xd, 1e-14, 1e-13);
            check(float{}, xf, 1e-6, 1e-5);
        }
    }
}

// crop(zeroPad(X, m), n) == X, every axis, both layouts, odd and even n and m.
TEST(SpectralResize, CropIsLeftInverseOfPad) {
    for (Layout layout : {Layout::Full, Layout::Half})
        for (const Dims3 n : {Dims3{8, 7, 6}, Dims3{7, 6, 5}})
            for (int axis = 0; axis < 3; ++axis)
                for (int64_t extra : {1, 2, 5, 10}) {
                    const SpectrumShape shape{n, layout};
                    Spectrum<double> X = randomSpectrum<double>(shape, 31);
                    enforceHermitian(X);
                    const Spectrum<double> back =
                        crop(zeroPad(X, axis, n[axis] + extra), axis, n[axis]);
                    ASSERT_EQ(back.shape, X.shape);
                    EXPECT_LT(relativeMaxError(back.ptr(), X.ptr(), shape.storedSize()), 1e-15)
                        << "axis " << axis << " n " << n[axis] << " +" << extra;
                    Spectrum<float> Xf(shape);
                    for (std::size_t i = 0; i < X.data.size(); ++i)
                        Xf.data[i] = std::complex<float>(X.data[i]);
                    const Spectrum<float> backf =
                        crop(zeroPad(Xf, axis, n[axis] + extra), axis, n[axis]);
                    EXPECT_LT(relativeMaxError(backf.ptr(), Xf.ptr(), shape.storedSize()), 4e-7);
                }
}

TEST(SpectralResize, PadMovesBinsByThePackingTheorem) {
    // 1D even n = 4 -> m = 7: bins 0, 1, -1 copied, Nyquist X[2] split onto +2 and -2.
    Spectrum<double> X(SpectrumShape{{4, 1, 1}, Layout::Full});
    X.data = {1.0, {2, 1}, 3.0, {2, -1}};
    const Spectrum<double> P = zeroPad(X, 0, 7);
    const double s = 7.0 / 4.0;
    const std::vector<std::complex<double>> want{
        s * 1.0, s * std::complex<double>(2, 1), s * 1.5, 0.0, 0.0,
        s * 1.5, s * std::complex<double>(2, -1)};
    for (int q = 0; q < 7; ++q) EXPECT_NEAR(std::abs(P.data[q] - want[q]), 0, 1e-15) << q;
    // Half layout: 0, 1 copied, Nyquist halved, zeros up to 7/2.
    Spectrum<double> H(SpectrumShape{{4, 1, 1}, Layout::Half});
    H.data = {1.0, {2, 1}, 3.0};
    const Spectrum<double> PH = zeroPad(H, 0, 7);
    ASSERT_EQ(PH.data.size(), 4u);
    for (int q = 0; q < 4; ++q) EXPECT_NEAR(std::abs(PH.data[q] - want[q]), 0, 1e-15) << q;
    // Crop 7 -> 4 folds +-2 back into one bin.
    const Spectrum<double> C = crop(P, 0, 4);
    for (int q = 0; q < 4; ++q) EXPECT_NEAR(std::abs(C.data[q] - X.data[q]), 0, 1e-15) << q;
    EXPECT_THROW(zeroPad(X, 0, 3), std::invalid_argument);
    EXPECT_THROW(crop(X, 0, 5), std::invalid_argument);
    EXPECT_THROW(zeroPad(X, 3, 8), std::invalid_argument);
}
