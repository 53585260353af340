// The Möller filters (fsw/filters.hpp): agreement with Teem's kernels, partition of unity,
// interpolation, polynomial reproduction of the promised order, continuity at the knots,
// symmetry, names, and the separable resampling helpers.
#include <gtest/gtest.h>
#include <teem/nrrd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <vector>

#include "fsw/error.hpp"
#include "fsw/filters.hpp"
#include "research/resample.hpp"

using namespace fsw;

namespace {

// Teem's Möller family: nrrdKernelTMF[D+1][C+1][A], D = -1 (n) for DN, 0 for DO.
const NrrdKernel* teemTmf(Filter f) {
    const FilterInfo& i = filterInfo(f);
    return nrrdKernelTMF[i.interpolating ? 1 : 0][i.continuity + 1][i.accuracy];
}

// Teem's hand-written kernels with exact constants (or null): value and derivative.
const NrrdKernel* teemExact(Filter f, bool derivative) {
    switch (f) {
        case Filter::DoC0_1EF:
            return derivative ? nrrdKernelForwDiff : nrrdKernelTent;
        case Filter::DoC1_3EF:
            return derivative ? nrrdKernelCatmullRomD : nrrdKernelCatmullRom;
        case Filter::DnC2_2EF:
            return derivative ? nrrdKernelBSpline3D : nrrdKernelBSpline3;
        default:
            return nullptr;
    }
}

double teemEval(const NrrdKernel* k, double t) {
    const double parm[NRRD_KERNEL_PARMS_NUM] = {1.0, 0.0, 0.5};  // scale 1 (cubic: B, C)
    return k->eval1_d(t, parm);
}

// Grid over [-R - 1/2, R + 1/2] in steps of 1/256 (knots included), or its midpoints.
std::vector<double> grid(Filter f, bool midpoints = false) {
    const int r = filterRadius(f);
    std::vector<double> t;
    for (int j = -256 * r - 128; j <= 256 * r + 128; ++j)
        t.push_back((j + (midpoints ? 0.5 : 0.0)) / 256.0);
    return t;
}

bool nearKnot(double t, double eps) {
    return std::abs(t - std::round(t)) < eps;
}

// One-sided derivatives at x from the side sigma (+1 right, -1 left) of a piecewise
// polynomial g of degree <= deg: fit through deg + 1 samples at x + sigma h j, j = 1..deg+1
// (all inside one piece; exact up to rounding) and differentiate at x. Returns g^(d)(x+-),
// d = 0..deg.
std::vector<double> oneSided(const std::function<double(double)>& g, double x, int sigma, int deg) {
    const double h = 0.1;
    const int n = deg + 1;
    // Vandermonde in u = j (j = 1..n): sum_q a_q u^q = g(x + sigma h u).
    std::vector<std::vector<double>> A(n, std::vector<double>(n + 1));
    for (int r = 0; r < n; ++r) {
        const double u = r + 1;
        for (int q = 0; q < n; ++q) A[r][q] = std::pow(u, q);
        A[r][n] = g(x + sigma * h * u);
    }
    for (int c = 0; c < n; ++c) {  // Gaussian elimination, partial pivoting
        int p = c;
        for (int r = c + 1; r < n; ++r)
            if (std::abs(A[r][c]) > std::abs(A[p][c])) p = r;
        std::swap(A[c], A[p]);
        for (int r = 0; r < n; ++r) {
            if (r == c) continue;
            const double m = A[r][c] / A[c][c];
            for (int q = c; q <= n; ++q) A[r][q] -= m * A[c][q];
        }
    }
    std::vector<double> d(n);
    double fact = 1;
    for (int q = 0; q < n; ++q) {
        if (q > 0) fact *= q;
        d[q] = fact * (A[q][n] / A[q][q]) / std::pow(sigma * h, q);  // d/dx = d/du / (s h)
    }
    return d;
}

// The highest power of the pieces (6 for DO C3 4EF).
int pieceDegree(Filter f) {
    switch (f) {
        case Filter::DoC0_1EF:
            return 1;
        case Filter::DoC2_2EF:
            return 4;
        case Filter::DoC3_4EF:
            return 6;
        case Filter::DnC3_4EF:
            return 5;
        default:
            return 3;
    }
}

// A polynomial of degree p with coefficients c_q = (-1)^q (q + 1) / 2^q, and its derivative.
double poly(int p, double x) {
    double r = 0;
    for (int q = p; q >= 0; --q) r = r * x + ((q % 2) ? -1.0 : 1.0) * (q + 1) / std::pow(2.0, q);
    return r;
}
double polyDerivative(int p, double x) {
    double r = 0;
    for (int q = p; q >= 1; --q)
        r = r * x + q * ((q % 2) ? -1.0 : 1.0) * (q + 1) / std::pow(2.0, q);
    return r;
}

// max over x in [-2, 2] of |sum_n P(n) k(x - n) - P(x)| (derivative: k' and P').
double reproductionError(Filter f, int p, bool derivative) {
    const int r = filterRadius(f);
    double err = 0;
    for (int j = -512; j <= 512; ++j) {
        const double x = j / 256.0 + 1.0 / 1024;  // off the knots (k' of the tent jumps there)
        double s = 0;
        for (int n = int(std::floor(x)) - r + 1; n <= int(std::floor(x)) + r; ++n)
            s += poly(p, n) * (derivative ? filterDerivative(f, x - n) : filterValue(f, x - n));
        err = std::max(err, std::abs(s - (derivative ? polyDerivative(p, x) : poly(p, x))));
    }
    return err;
}

}  // namespace

TEST(Filters, NamesAndInfo) {
    ASSERT_EQ(kAllFilters.size(), 6u);
    const char* names[] = {"do-c0-1ef", "do-c1-3ef", "dn-c2-2ef",
                           "do-c2-2ef", "do-c3-4ef", "dn-c3-4ef"};
    const int radius[] = {1, 2, 2, 2, 3, 3};
    for (std::size_t i = 0; i < kAllFilters.size(); ++i) {
        const Filter f = kAllFilters[i];
        EXPECT_EQ(filterName(f), names[i]);
        EXPECT_EQ(filterRadius(f), radius[i]) << names[i];
        EXPECT_EQ(filterSupport(f), 2 * radius[i]) << names[i];
        EXPECT_EQ(parseFilter(filterName(f)), f);
        EXPECT_EQ(parseFilter(filterDisplayName(f)), f);
        std::string underscores = filterDisplayName(f);
        std::replace(underscores.begin(), underscores.end(), ' ', '_');
        EXPECT_EQ(parseFilter(underscores), f) << underscores;  // "DO_C0_1EF" (plot legends)
        EXPECT_EQ(teemTmf(f)->support(nullptr), double(radius[i])) << names[i];
    }
    EXPECT_EQ(filterDisplayName(Filter::DoC3_4EF), "DO C3 4EF");
    EXPECT_EQ(filterDisplayName(Filter::DoC1_3EF, true), "DO C1 3EF (CR-Spline)");
    EXPECT_EQ(filterDisplayName(Filter::DnC2_2EF, true), "DN C2 2EF (B-Spline)");
    EXPECT_EQ(parseFilter("D0 C1 3EF"), Filter::DoC1_3EF);
    EXPECT_EQ(parseFilter("Linear"), Filter::DoC0_1EF);
    EXPECT_EQ(parseFilter("catmull-rom"), Filter::DoC1_3EF);
    EXPECT_EQ(parseFilter("b-spline"), Filter::DnC2_2EF);
    EXPECT_THROW(parseFilter("do-c4-4ef"), InputError);
    EXPECT_THROW(parseFilter(""), InputError);
}

// Teem agreement. Exact-constant Teem kernels (tent, its derivative ForwDiff, Catmull-Rom and
// its derivative, cubic B-spline and its derivative) and the TMF kernels whose generated
// source has only exact constants (d0_c0, d0_c1_3ef, d0_c2_2ef): 1e-12 on the grid. The other
// TMF kernels use OVER_6 = 0.16666666 (error 6.7e-9), OVER_3, OVER_12, OVER_2_3: dn_c2_2ef and
// dn_c3_4ef agree to 2e-8, d0_c3_4ef to 2e-10 (measured: 6.7e-9, 1.3e-8, 6.6e-11). The error
// is Teem's: the partition-of-unity test below prints that TMF dn_c2_2ef sums to 1 only within
// 1.3e-8 and dn_c3_4ef within 1.3e-10, ours within 1e-15.
TEST(Filters, ValueMatchesTeem) {
    for (Filter f : kAllFilters) {
        double tol = 1e-12;
        if (f == Filter::DnC2_2EF || f == Filter::DnC3_4EF) tol = 2e-8;
        if (f == Filter::DoC3_4EF) tol = 2e-10;
        double errTmf = 0, errExact = 0;
        const NrrdKernel* exact = teemExact(f, false);
        for (double t : grid(f)) {
            errTmf = std::max(errTmf, std::abs(filterValue(f, t) - teemEval(teemTmf(f), t)));
            if (exact)
                errExact = std::max(errExact, std::abs(filterValue(f, t) - teemEval(exact, t)));
        }
        EXPECT_LE(errTmf, tol) << filterName(f) << " vs " << teemTmf(f)->name;
        EXPECT_LE(errExact, 1e-12) << filterName(f);
        std::printf("[ teem ] %s value: |ours - %s| <= %.2e", filterName(f).c_str(),
                    teemTmf(f)->name, errTmf);
        if (exact) std::printf("; |ours - %s| <= %.2e", exact->name, errExact);
        std::printf("\n");
    }
}

// Derivatives: against Teem's analytic derivatives where it has them (ForwDiff = tent',
// CatmullRomD, BSpline3D: 1e-12), and against a Richardson-extrapolated central difference
// (h = 1e-3 and h / 2, error O(h^4) + rounding ~1e-12) of Teem's TMF value kernel at the grid
// midpoints (>= 1/512 from a knot, so the stencil stays inside one piece): 1e-10 for the
// TMF kernels with exact constants, 2e-7 for those with Teem's 8-10-digit constants.
TEST(Filters, DerivativeMatchesTeem) {
    const double h = 1e-3;
    for (Filter f : kAllFilters) {
        const NrrdKernel* exact = teemExact(f, true);
        const NrrdKernel* tmf = teemTmf(f);
        auto central = [tmf](double t, double step) {
            return (teemEval(tmf, t + step) - teemEval(tmf, t - step)) / (2 * step);
        };
        double errExact = 0, errDiff = 0;
        for (double t : grid(f, true)) {
            if (exact)
                errExact =
                    std::max(errExact, std::abs(filterDerivative(f, t) - teemEval(exact, t)));
            const double d = (4 * central(t, h / 2) - central(t, h)) / 3;
            errDiff = std::max(errDiff, std::abs(filterDerivative(f, t) - d));
        }
        const bool roundedConstants =
            f == Filter::DnC2_2EF || f == Filter::DoC3_4EF || f == Filter::DnC3_4EF;
        EXPECT_LE(errExact, 1e-12) << filterName(f);
        EXPECT_LE(errDiff, roundedConstants ? 2e-7 : 1e-10) << filterName(f);
        std::printf("[ teem ] %s derivative: |ours - d/dt %s| <= %.2e", filterName(f).c_str(),
                    tmf->name, errDiff);
        if (exact) std::printf("; |ours - %s| <= %.2e", exact->name, errExact);
        std::printf("\n");
    }
}

TEST(Filters, PartitionOfUnity) {
    for (Filter f : kAllFilters) {
        const int r = filterRadius(f);
        double err = 0, errD = 0, errTeem = 0;
        for (int j = 0; j < 512; ++j) {
            const double x = j / 512.0;
            double s = 0, sd = 0, st = 0;
            for (int n = -r; n <= r; ++n) {
                s += filterValue(f, x - n);
                sd += filterDerivative(f, x - n);
                st += teemEval(teemTmf(f), x - n);
            }
            err = std::max(err, std::abs(s - 1));
            errD = std::max(errD, std::abs(sd));
            errTeem = std::max(errTeem, std::abs(st - 1));
        }
        EXPECT_LE(err, 1e-14) << filterName(f);
        EXPECT_LE(errD, 1e-13) << filterName(f);
        std::printf("[ unity ] %s: |sum k - 1| <= %.1e (Teem's TMF: %.1e), |sum k'| <= %.1e\n",
                    filterName(f).c_str(), err, errTeem, errD);
    }
}

TEST(Filters, InterpolationAndSymmetry) {
    for (Filter f : kAllFilters) {
        const int r = filterRadius(f);
        if (filterInfo(f).interpolating) {
            EXPECT_EQ(filterValue(f, 0.0), 1.0) << filterName(f);
            for (int n = 1; n <= r + 1; ++n) {
                EXPECT_EQ(filterValue(f, n), 0.0) << filterName(f) << " n " << n;
                EXPECT_EQ(filterValue(f, -n), 0.0) << filterName(f) << " n " << -n;
            }
        } else {
            EXPECT_LT(filterValue(f, 0.0), 0.9) << filterName(f);  // B-spline 2/3, DN C3 33/40
        }
        for (double t : grid(f)) {
            EXPECT_NEAR(filterValue(f, -t), filterValue(f, t), 1e-15) << filterName(f) << t;
            if (!nearKnot(t, 1e-9)) {
                EXPECT_NEAR(filterDerivative(f, -t), -filterDerivative(f, t), 1e-14)
                    << filterName(f) << t;
            }
            if (std::abs(t) >= r) {
                EXPECT_EQ(filterValue(f, t), 0.0) << filterName(f) << t;
            }
            // k' at t = -R is the one-sided value from the right: 1 for the tent.
            if (std::abs(t) > r || t == r || (t == -r && filterInfo(f).continuity >= 1)) {
                EXPECT_EQ(filterDerivative(f, t), 0.0) << filterName(f) << t;
            }
        }
    }
    EXPECT_DOUBLE_EQ(filterValue(Filter::DnC2_2EF, 0.0), 2.0 / 3.0);
    EXPECT_DOUBLE_EQ(filterValue(Filter::DnC3_4EF, 0.0), 33.0 / 40.0);
    EXPECT_EQ(filterValue(Filter::DoC0_1EF, std::nan("")), 0.0);
}

// An N-EF filter reproduces polynomials of degree N - 1 (and its derivative kernel their
// derivatives); degree N is not reproduced, except by the tent (named 1EF, exact for
// linears: its next degree, 2, fails).
TEST(Filters, PolynomialReproduction) {
    for (Filter f : kAllFilters) {
        const int promised = filterInfo(f).accuracy - 1;
        const int exactDegree = f == Filter::DoC0_1EF ? 1 : promised;
        for (int p = 0; p <= exactDegree; ++p) {
            EXPECT_LE(reproductionError(f, p, false), 1e-13) << filterName(f) << " degree " << p;
            EXPECT_LE(reproductionError(f, p, true), 1e-12) << filterName(f) << " degree " << p;
        }
        EXPECT_GT(reproductionError(f, exactDegree + 1, false), 1e-3)
            << filterName(f) << " degree " << exactDegree + 1;
    }
}

// C^c: the one-sided derivatives k^(d)(x-) and k^(d)(x+) agree at every knot x in [-R, R]
// for d <= c (k^(d) of the pieces from exact fits of k and k'); d = c + 1 jumps at some knot.
TEST(Filters, ContinuityAtKnots) {
    for (Filter f : kAllFilters) {
        const int r = filterRadius(f), c = filterInfo(f).continuity, deg = pieceDegree(f);
        auto k = [f](double t) { return filterValue(f, t); };
        auto kd = [f](double t) { return filterDerivative(f, t); };
        std::vector<double> maxJump(c + 2, 0.0);
        for (int x = -r; x <= r; ++x) {
            const auto vl = oneSided(k, x, -1, deg), vr = oneSided(k, x, +1, deg);
            maxJump[0] = std::max(maxJump[0], std::abs(vl[0] - vr[0]));
            if (deg >= 1) {
                const auto dl = oneSided(kd, x, -1, deg - 1), dr = oneSided(kd, x, +1, deg - 1);
                for (int d = 1; d <= c + 1 && d - 1 < int(dl.size()); ++d)
                    maxJump[d] = std::max(maxJump[d], std::abs(dl[d - 1] - dr[d - 1]));
            }
        }
        for (int d = 0; d <= c; ++d)
            EXPECT_LE(maxJump[d], 1e-8) << filterName(f) << ": jump of derivative " << d;
        EXPECT_GT(maxJump[c + 1], 1e-2) << filterName(f) << ": derivative " << c + 1
                                        << " should jump (the filter is only C" << c << ")";
    }
}

TEST(Filters, Positions) {
    const auto z = zoomPositions(41, 82);
    ASSERT_EQ(z.size(), 82u);
    EXPECT_EQ(z[0], 0.0);
    EXPECT_EQ(z[1], 0.5);
    EXPECT_EQ(z[81], 40.5);
    const auto z3 = zoomPositions(4, 6);
    EXPECT_DOUBLE_EQ(z3[5], 20.0 / 6.0);
    const auto s = shiftPositions(5, 0.25);
    ASSERT_EQ(s.size(), 5u);
    EXPECT_EQ(s[4], 4.25);
}

// 1D resampling reproduces polynomials (and derivatives) wherever the support is inside the
// array, with either boundary; the boundaries differ only within the radius of an edge.
TEST(Filters, Resample1D) {
    const int n = 20;
    for (Filter f : kAllFilters) {
        const int r = filterRadius(f), p = filterInfo(f).accuracy - 1;
        std::vector<double> in(n);
        for (int i = 0; i < n; ++i) in[i] = poly(p, 0.1 * i);
        std::vector<double> x;
        for (double t = r - 1; t <= n - r; t += 0.0625) x.push_back(t);
        for (Boundary b : {Boundary::Zero, Boundary::Clamp}) {
            const auto v = resample1D(in.data(), n, x, f, b);
            const auto d = resample1D(in.data(), n, x, f, b, KernelPart::Derivative);
            for (std::size_t j = 0; j < x.size(); ++j) {
                if (nearKnot(x[j], 1e-9) && f == Filter::DoC0_1EF) continue;
                EXPECT_NEAR(v[j], poly(p, 0.1 * x[j]), 1e-12) << filterName(f) << x[j];
                // d/d(sample index) = 0.1 P'(0.1 x).
                EXPECT_NEAR(d[j], 0.1 * polyDerivative(p, 0.1 * x[j]), 1e-12)
                    << filterName(f) << x[j];
            }
        }
        // A constant: clamp keeps it everywhere, zero darkens the edges.
        const std::vector<double> one(n, 1.0);
        const std::vector<double> edge{-0.5, 0.0, 0.5, n - 1.0, n - 0.5};
        const auto clamp = resample1D(one.data(), n, edge, f, Boundary::Clamp);
        const auto zero = resample1D(one.data(), n, edge, f, Boundary::Zero);
        for (std::size_t j = 0; j < edge.size(); ++j)
            EXPECT_NEAR(clamp[j], 1.0, 1e-14) << filterName(f) << edge[j];
        EXPECT_LT(zero[0], 0.99) << filterName(f);
        EXPECT_LT(zero[4], 0.99) << filterName(f);
    }
    EXPECT_THROW(resample1D(nullptr, 0, {0.0}, Filter::DoC0_1EF, Boundary::Zero),
                 std::invalid_argument);
    const double one = 1;
    EXPECT_THROW(resample1D(&one, 1, {std::nan("")}, Filter::DoC0_1EF, Boundary::Zero),
                 std::invalid_argument);
}

// 2D resampling is separable: P(x) Q(y) is reproduced, partial derivatives too; shift by
// (0, 0) and by whole samples with a DO filter moves samples exactly.
TEST(Filters, Resample2D) {
    const int nx = 12, ny = 9;
    for (Filter f : kAllFilters) {
        const int r = filterRadius(f), p = filterInfo(f).accuracy - 1;
        auto P = [p](double x) { return poly(p, 0.1 * x); };
        auto Q = [p](double y) { return poly(p, -0.15 * y + 0.3); };
        std::vector<double> in(nx * ny);
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) in[i + nx * j] = P(i) * Q(j);
        std::vector<double> xs, ys;
        for (double t = r - 1 + 0.03; t <= nx - r; t += 0.37) xs.push_back(t);
        for (double t = r - 1 + 0.01; t <= ny - r; t += 0.29) ys.push_back(t);
        const auto v = resample2D(in.data(), nx, ny, xs, ys, f, Boundary::Zero);
        const auto dx = resample2D(in.data(), nx, ny, xs, ys, f, Boundary::Clamp,
                                   KernelPart::Derivative, KernelPart::Value);
        const auto dy = resample2D(in.data(), nx, ny, xs, ys, f, Boundary::Clamp, KernelPart::Value,
                                   KernelPart::Derivative);
        ASSERT_EQ(v.size(), xs.size() * ys.size());
        for (std::size_t j = 0; j < ys.size(); ++j)
            for (std::size_t i = 0; i < xs.size(); ++i) {
                const std::size_t o = i + xs.size() * j;
                EXPECT_NEAR(v[o], P(xs[i]) * Q(ys[j]), 1e-12) << filterName(f);
                EXPECT_NEAR(dx[o], 0.1 * polyDerivative(p, 0.1 * xs[i]) * Q(ys[j]), 1e-12)
                    << filterName(f);
                EXPECT_NEAR(dy[o], P(xs[i]) * -0.15 * polyDerivative(p, -0.15 * ys[j] + 0.3), 1e-12)
                    << filterName(f);
            }
        if (!filterInfo(f).interpolating) continue;
        const auto same = shift2D(in.data(), nx, ny, 0, 0, f, Boundary::Zero);
        for (int i = 0; i < nx * ny; ++i) EXPECT_EQ(same[i], in[i]) << filterName(f);
        const auto moved = shift2D(in.data(), nx, ny, 1, 2, f, Boundary::Zero);
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i)
                EXPECT_EQ(moved[i + nx * j],
                          (i + 1 < nx && j + 2 < ny) ? in[i + 1 + nx * (j + 2)] : 0.0);
        const auto zoomed = zoom2D(in.data(), nx, ny, 2 * nx, 3 * ny, f, Boundary::Clamp);
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i)
                EXPECT_NEAR(zoomed[2 * i + 2 * nx * 3 * j], in[i + nx * j], 1e-15);
    }
}
