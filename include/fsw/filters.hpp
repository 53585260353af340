// Spatial-domain reconstruction filters of Möller, Mueller, Machiraju and Yagel ("Evaluation
// and design of filters using a Taylor series expansion", IEEE TVCG 1997), the comparison set
// of the thesis (ch. 6), each with its analytic first derivative (separable resampling with them,
// the thesis's experiments: host/research/resample.hpp).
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
// rounds 1/3, 1/6, 1/12 and 2/3 to 8-10 digits (tests/filters/test_filters.cpp compares with Teem).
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

#include "fsw/export.hpp"

namespace fsw {

enum class Filter { DoC0_1EF, DoC1_3EF, DnC2_2EF, DoC2_2EF, DoC3_4EF, DnC3_4EF };

inline constexpr std::array<Filter, 6> kAllFilters = {Filter::DoC0_1EF, Filter::DoC1_3EF,
                                                      Filter::DnC2_2EF, Filter::DoC2_2EF,
                                                      Filter::DoC3_4EF, Filter::DnC3_4EF};

struct FSW_API FilterInfo {
    const char* name;         // CLI name, "do-c0-1ef"
    const char* displayName;  // the thesis's name, "DO C0 1EF"
    const char* commonName;   // the thesis's: "Linear", "CR-Spline", "B-Spline" or ""
    bool interpolating;       // DO: k(0) = 1, k(n) = 0
    int continuity;           // c of Cc
    int accuracy;             // N of N-EF: polynomials of degree N - 1 are reproduced
    int radius;               // k(t) = 0 for |t| >= radius
};

FSW_API const FilterInfo& filterInfo(Filter f);
// "do-c0-1ef".
FSW_API std::string filterName(Filter f);
// "DO C0 1EF", or "DO C0 1EF (Linear)" with the common name where there is one.
FSW_API std::string filterDisplayName(Filter f, bool withCommonName = false);
// Accepts the CLI name, the display name, D0 for DO, any case, '-', '_' or ' ' as separator,
// and the common names ("linear", "cr-spline" or "catmull-rom", "b-spline"). Throws InputError
// naming the choices otherwise.
FSW_API Filter parseFilter(const std::string& text);

inline int filterRadius(Filter f) {
    return filterInfo(f).radius;
}
// Extent in samples: the number of samples that contribute to one reconstructed value.
inline int filterSupport(Filter f) {
    return 2 * filterRadius(f);
}

// k(t) and k'(t).
FSW_API double filterValue(Filter f, double t);
FSW_API double filterDerivative(Filter f, double t);

}  // namespace fsw
