// Möller et al.'s piecewise-polynomial filters: exact coefficients, names, evaluation.
//
// Each kernel is 2R polynomial pieces; piece i covers t in [i - R, i - R + 1) and is a
// polynomial in the local coordinate u = t - (i - R) in [0, 1), stored as coefficients of
// u^0 .. u^6. The pieces are Teem's TMF kernels (src/nrrd/tmfKernel.c, generated from
// Möller's designs) with every rounded constant (OVER_3 = 0.33333333, ...) replaced by the
// exact rational, expanded to monomials. The exact rationals satisfy every design property
// exactly (symmetry, k(0) = 1 and k(n) = 0 for DO, C^c at every knot, reproduction of
// polynomials of degree N - 1), which the rounded ones do only to ~1e-8.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <iterator>
#include <string>

#include "fsw/error.hpp"
#include "fsw/filters.hpp"

namespace fsw {

namespace {

constexpr int kMaxPieces = 6;
constexpr int kMaxCoefficients = 7;

struct Pieces {
    int radius;
    double c[kMaxPieces][kMaxCoefficients];  // c[piece][power of u]
};

// DO C0 1EF (TMF d0_c0_1ef = d0_c0_2ef): the tent.
constexpr Pieces kDoC0_1EF = {1,
                              {
                                  {0, 1},
                                  {1, -1},
                              }};
// DO C1 3EF (TMF d0_c1_3ef): Catmull-Rom.
constexpr Pieces kDoC1_3EF = {2,
                              {
                                  {0, 0, -1.0 / 2, 1.0 / 2},
                                  {0, 1.0 / 2, 2, -3.0 / 2},
                                  {1, 0, -5.0 / 2, 3.0 / 2},
                                  {0, -1.0 / 2, 1, -1.0 / 2},
                              }};
// DN C2 2EF (TMF dn_c2_2ef): the cubic B-spline.
constexpr Pieces kDnC2_2EF = {2,
                              {
                                  {0, 0, 0, 1.0 / 6},
                                  {1.0 / 6, 1.0 / 2, 1.0 / 2, -1.0 / 2},
                                  {2.0 / 3, 0, -1, 1.0 / 2},
                                  {1.0 / 6, -1.0 / 2, 1.0 / 2, -1.0 / 6},
                              }};
// DO C2 2EF (TMF d0_c2_2ef): quartic pieces.
constexpr Pieces kDoC2_2EF = {2,
                              {
                                  {0, 0, 0, -1.0 / 2, 1.0 / 2},
                                  {0, 1.0 / 2, 3.0 / 2, -1.0 / 2, -1.0 / 2},
                                  {1, 0, -3, 5.0 / 2, -1.0 / 2},
                                  {0, -1.0 / 2, 3.0 / 2, -3.0 / 2, 1.0 / 2},
                              }};
// DO C3 4EF (TMF d0_c3_4ef): sextic pieces.
constexpr Pieces kDoC3_4EF = {
    3,
    {
        {0, 0, 0, 0, 11.0 / 48, -3.0 / 8, 7.0 / 48},
        {0, -1.0 / 12, -3.0 / 16, 1.0 / 12, -3.0 / 8, 1, -7.0 / 16},
        {0, 2.0 / 3, 5.0 / 4, -1.0 / 6, -19.0 / 24, -1.0 / 4, 7.0 / 24},
        {1, 0, -17.0 / 8, 0, 7.0 / 3, -3.0 / 2, 7.0 / 24},
        {0, -2.0 / 3, 5.0 / 4, 1.0 / 6, -31.0 / 16, 13.0 / 8, -7.0 / 16},
        {0, 1.0 / 12, -3.0 / 16, -1.0 / 12, 13.0 / 24, -1.0 / 2, 7.0 / 48},
    }};
// DN C3 4EF (TMF dn_c3_4ef): quintic pieces.
constexpr Pieces kDnC3_4EF = {3,
                              {
                                  {0, 0, 0, 0, -1.0 / 16, 1.0 / 30},
                                  {-7.0 / 240, -1.0 / 12, -1.0 / 24, 1.0 / 12, 17.0 / 48, -1.0 / 6},
                                  {7.0 / 60, 2.0 / 3, 2.0 / 3, -1.0 / 6, -19.0 / 24, 1.0 / 3},
                                  {33.0 / 40, 0, -5.0 / 4, 0, 7.0 / 8, -1.0 / 3},
                                  {7.0 / 60, -2.0 / 3, 2.0 / 3, 1.0 / 6, -23.0 / 48, 1.0 / 6},
                                  {-7.0 / 240, 1.0 / 12, -1.0 / 24, -1.0 / 12, 5.0 / 48, -1.0 / 30},
                              }};

struct Entry {
    Filter id;
    FilterInfo info;
    const Pieces* pieces;
};

const Entry kEntries[] = {
    {Filter::DoC0_1EF, {"do-c0-1ef", "DO C0 1EF", "Linear", true, 0, 1, 1}, &kDoC0_1EF},
    {Filter::DoC1_3EF, {"do-c1-3ef", "DO C1 3EF", "CR-Spline", true, 1, 3, 2}, &kDoC1_3EF},
    {Filter::DnC2_2EF, {"dn-c2-2ef", "DN C2 2EF", "B-Spline", false, 2, 2, 2}, &kDnC2_2EF},
    {Filter::DoC2_2EF, {"do-c2-2ef", "DO C2 2EF", "", true, 2, 2, 2}, &kDoC2_2EF},
    {Filter::DoC3_4EF, {"do-c3-4ef", "DO C3 4EF", "", true, 3, 4, 3}, &kDoC3_4EF},
    {Filter::DnC3_4EF, {"dn-c3-4ef", "DN C3 4EF", "", false, 3, 4, 3}, &kDnC3_4EF},
};

const Entry& entry(Filter f) {
    const auto i = std::size_t(f);
    if (i >= std::size(kEntries) || kEntries[i].id != f)
        throw Error("unknown filter id " + std::to_string(int(f)));
    return kEntries[i];
}

// The piece index and local coordinate of t, or false outside the support.
bool locate(const Pieces& p, double t, int& piece, double& u) {
    const double v = t + p.radius;
    if (!(v >= 0.0 && v < 2.0 * p.radius)) return false;  // also rejects NaN
    piece = std::min(int(v), 2 * p.radius - 1);
    u = v - piece;
    return true;
}

// Lower-case, '_' and ' ' to '-', "d0" to "do", "catmull-rom" to "cr-spline".
std::string normalize(const std::string& text) {
    std::string s;
    for (char ch : text) {
        if (ch == '_' || ch == ' ')
            s += '-';
        else
            s += char(std::tolower(static_cast<unsigned char>(ch)));
    }
    if (s.rfind("d0-", 0) == 0) s[1] = 'o';
    return s;
}

}  // namespace

const FilterInfo& filterInfo(Filter f) {
    return entry(f).info;
}

std::string filterName(Filter f) {
    return filterInfo(f).name;
}

std::string filterDisplayName(Filter f, bool withCommonName) {
    const FilterInfo& i = filterInfo(f);
    std::string s = i.displayName;
    if (withCommonName && i.commonName[0]) s += std::string(" (") + i.commonName + ")";
    return s;
}

Filter parseFilter(const std::string& text) {
    const std::string s = normalize(text);
    for (const Entry& e : kEntries) {
        if (s == e.info.name || s == normalize(e.info.displayName)) return e.id;
        if (e.info.commonName[0] && s == normalize(e.info.commonName)) return e.id;
    }
    if (s == "catmull-rom" || s == "catmullrom") return Filter::DoC1_3EF;
    if (s == "bspline" || s == "cubic-b-spline") return Filter::DnC2_2EF;
    if (s == "tent") return Filter::DoC0_1EF;
    std::string names;
    for (const Entry& e : kEntries) names += std::string(names.empty() ? "" : ", ") + e.info.name;
    throw InputError("unknown filter '" + text + "' (expected one of " + names +
                     ", linear, catmull-rom, b-spline)");
}

double filterValue(Filter f, double t) {
    const Pieces& p = *entry(f).pieces;
    int i = 0;
    double u = 0;
    if (!locate(p, t, i, u)) return 0.0;
    double r = 0;
    for (int k = kMaxCoefficients - 1; k >= 0; --k) r = r * u + p.c[i][k];
    return r;
}

double filterDerivative(Filter f, double t) {
    const Pieces& p = *entry(f).pieces;
    int i = 0;
    double u = 0;
    if (!locate(p, t, i, u)) return 0.0;
    double r = 0;
    for (int k = kMaxCoefficients - 1; k >= 1; --k) r = r * u + k * p.c[i][k];
    return r;
}

}  // namespace fsw
