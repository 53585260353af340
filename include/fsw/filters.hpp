// Spatial-domain reconstruction filters of Möller, Mueller, Machiraju and Yagel ("Evaluation
// and design of filters using a Taylor series expansion", IEEE TVCG 1997), the comparison set
// of the thesis (ch. 6), each with its analytic first derivative, and separable resampling of
// 1D and 2D arrays with them (zoom, sub-sample shift, derivatives).
//
// Names (Möller et al.; the thesis text reads "DO" for D0): D0 = interpolating (k(0) = 1,
// k(n) = 0 for integers n != 0), DN = approximating (not interpolating); Cc = the
// reconstruction is c times continuously differentiable; N-EF = the Taylor error term starts
// at order N: the filter reproduces polynomials of degree N - 1 exactly.
//
//   Filter      CLI name    common name              radius  degree of the pieces
//   DO C0 1EF   do-c0-1ef   Linear                   1       1 (also reproduces linears)
//   DO C1 3EF   do-c1-3ef   CR-Spline (Catmull-Rom)  2       3
//   DN C2 2EF   dn-c2-2ef   B-Spline (cubic)         2       3
//   DO C2 2EF   do-c2-2ef                            2       4
//   DO C3 4EF   do-c3-4ef                            3       6
//   DN C3 4EF   dn-c3-4ef                            3       5
//
// The coefficients are exact rationals (correctly rounded doubles); they are Teem's
// nrrdKernelTMF[D+1][C+1][A] polynomials (D = -1 for DN, 0 for DO), whose generated source
// rounds 1/3, 1/6, 1/12 and 2/3 to 8-10 digits (tests/test_filters.cpp compares with Teem).
//
// Kernel convention: a signal with samples s[n] is reconstructed as
// f(x) = sum_n s[n] k(x - n); the derivative kernel k' gives f'(x) = sum_n s[n] k'(x - n)
// (with respect to the sample index). k(t) = 0 for |t| >= radius; the support is 2 radius
// samples. At a knot where k' jumps (only DO C0 1EF) k' is the one-sided value from the right.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace fsw {

enum class Filter { DoC0_1EF, DoC1_3EF, DnC2_2EF, DoC2_2EF, DoC3_4EF, DnC3_4EF };

inline constexpr std::array<Filter, 6> kAllFilters = {Filter::DoC0_1EF, Filter::DoC1_3EF,
                                                      Filter::DnC2_2EF, Filter::DoC2_2EF,
                                                      Filter::DoC3_4EF, Filter::DnC3_4EF};

struct FilterInfo {
    const char* name;         // CLI name, "do-c0-1ef"
    const char* displayName;  // the thesis's name, "DO C0 1EF"
    const char* commonName;   // the thesis's: "Linear", "CR-Spline", "B-Spline" or ""
    bool interpolating;       // DO: k(0) = 1, k(n) = 0
    int continuity;           // c of Cc
    int accuracy;             // N of N-EF: polynomials of degree N - 1 are reproduced
    int radius;               // k(t) = 0 for |t| >= radius
};

const FilterInfo& filterInfo(Filter f);
// "do-c0-1ef".
std::string filterName(Filter f);
// "DO C0 1EF", or "DO C0 1EF (Linear)" with the common name where there is one.
std::string filterDisplayName(Filter f, bool withCommonName = false);
// Accepts the CLI name, the display name, D0 for DO, any case, '-', '_' or ' ' as separator,
// and the common names ("linear", "cr-spline" or "catmull-rom", "b-spline"). Throws InputError
// naming the choices otherwise.
Filter parseFilter(const std::string& text);

inline int filterRadius(Filter f) {
    return filterInfo(f).radius;
}
// Extent in samples: the number of samples that contribute to one reconstructed value.
inline int filterSupport(Filter f) {
    return 2 * filterRadius(f);
}

// k(t) and k'(t).
double filterValue(Filter f, double t);
double filterDerivative(Filter f, double t);

// ---- separable resampling ----

// Samples outside [0, n): Zero = 0 (the thesis's experiments), Clamp = the nearest edge sample.
enum class Boundary { Zero, Clamp };
// Which kernel an axis uses: k (values) or k' (derivative along that axis, per input sample).
enum class KernelPart { Value, Derivative };

// out[j] = sum_n in[n] k(x[j] - n), x in input sample units. Derivatives are per input
// sample. Throws std::invalid_argument for n < 1 or a position that is not finite or beyond
// 1e15 in magnitude.
std::vector<double> resample1D(const double* in, int64_t n, const std::vector<double>& x, Filter f,
                               Boundary boundary, KernelPart part = KernelPart::Value);
// in: nx * ny samples, x fastest. out[i + xs.size() j] =
// sum_{n,m} in[n + nx m] kx(xs[i] - n) ky(ys[j] - m), kx and ky chosen by partX and partY.
std::vector<double> resample2D(const double* in, int64_t nx, int64_t ny,
                               const std::vector<double>& xs, const std::vector<double>& ys,
                               Filter f, Boundary boundary, KernelPart partX = KernelPart::Value,
                               KernelPart partY = KernelPart::Value);

// The positions of a zoom from n to m samples, t_j = j n / m for j in [0, m): the same
// positions as a zero-padding zoom (spectral::zeroPad), so t_j > n - 1 for the last
// ceil(m / n) - 1 samples.
std::vector<double> zoomPositions(int64_t n, int64_t m);
// The positions of a shift by s samples, t_i = i + s for i in [0, n).
std::vector<double> shiftPositions(int64_t n, double s);

// Zoom of an nx * ny array to mx * my samples, and a shift by (sx, sy) samples.
std::vector<double> zoom2D(const double* in, int64_t nx, int64_t ny, int64_t mx, int64_t my,
                           Filter f, Boundary boundary, KernelPart partX = KernelPart::Value,
                           KernelPart partY = KernelPart::Value);
std::vector<double> shift2D(const double* in, int64_t nx, int64_t ny, double sx, double sy,
                            Filter f, Boundary boundary, KernelPart partX = KernelPart::Value,
                            KernelPart partY = KernelPart::Value);

}  // namespace fsw
