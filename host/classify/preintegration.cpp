// Pre-integration tables on the CPU (design.md §4; Schulze et al. 2003, sections 2.2, 2.4):
// the exact build, the fast build (Engel et al. 2001), table lookup and length correction.
// kernels/preintegration.cl repeats exactEntry() and fastEntry() operation for operation.
//
// Exact build, per entry (s_f, s_b): the segment is cut at every TF control point between s_f
// and s_b, so each piece sees colour and opacity linear in the scalar (a peak between s_f and
// s_b is a piece of its own, never stepped over). Within a piece u = 1 - alpha_tf is linear,
// and the optical depth d int tau dw with tau = -ln u integrates in closed form (meanNegLog),
// so opacity is exact for any substep count. Colour is composited front to back over n
// substeps; each substep's emission is exact for constant extinction with linearly varying
// colour (emissionSkew), so colour is exact where either extinction or colour is constant in
// the piece. Where both vary, the error is about dc * lam * dtau / (12 n^2) (dc: the colour
// change over the piece, lam = d * piece length in w, dtau the extinction change, all weighted
// by the transmittance in front of the piece); n is chosen to keep that below
// kPreintegrationColourTolerance (at most kMaxSubsteps). Compositing stops once the
// transmittance falls below kMinTransmittance.
//
// Fast build: the integral functions T(s) = int tau and K(s) = int tau c at the table nodes
// (fastIntegrals); the segment's optical depth D = d (T(s_b) - T(s_f)) / (s_b - s_f) is exact
// too, so alpha equals the exact build's; colour neglects self-attenuation: the tau-weighted
// mean colour (K(s_b) - K(s_f)) / (T(s_b) - T(s_f)) times alpha. That is Engel's
// d (K(s_b) - K(s_f)) / (s_b - s_f) to first order in the opacity, but stays within [0, alpha]
// for opaque segments and is exact for constant colour.
//
// alpha_tf >= 1 - 1e-6 is clamped to kPreintegrationMaxAlpha (u >= 1e-6): a very large finite
// extinction (13.8 per unit length) instead of an infinite one.
#include "fsw/preintegration.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "classify/preintegration_opencl.hpp"
#include "fsw/error.hpp"
#include "util/parallel.hpp"

namespace fsw {

namespace preint {

namespace {

constexpr double kUMin = 1e-6;              // 1 - kPreintegrationMaxAlpha
constexpr double kMinTransmittance = 1e-9;  // exact build: early termination

double clampU(double u) {
    return u > kUMin ? u : kUMin;
}

// -(1 / (u1 - u0)) int_u0^u1 ln u du: the mean extinction over a substep where u = 1 - alpha
// is linear (exact, including the integrable singularity of an opaque end). A series in
// r = |u1 - u0| / (u0 + u1) where the divided difference would cancel.
double meanNegLog(double u0, double u1) {
    const double m = 0.5 * (u0 + u1);
    const double r = 0.5 * std::fabs(u1 - u0) / m;
    if (r < 0.1) {
        const double r2 = r * r;
        return -(std::log(m) -
                 r2 * (1.0 / 6 + r2 * (1.0 / 20 + r2 * (1.0 / 42 + r2 * (1.0 / 72)))));
    }
    return -((u1 * std::log(u1) - u1) - (u0 * std::log(u0) - u0)) / (u1 - u0);
}

// g(x) = (1 - e^-x (1 + x)) / x - (1 - e^-x) / 2: a substep of optical depth x with constant
// extinction and colour c0 + (c1 - c0) t emits c_mid (1 - e^-x) + (c1 - c0) g(x). `al` is
// 1 - e^-x and `e` e^-x. A series below x = 0.1 (truncation < 1e-13).
double emissionSkew(double x, double al, double e) {
    if (x < 0.1)
        return x * x *
               (-1.0 / 12 +
                x * (1.0 / 24 +
                     x * (-1.0 / 80 + x * (1.0 / 360 + x * (-1.0 / 2016 + x * (1.0 / 13440))))));
    return (al - x * e) / x - 0.5 * al;
}

// Point sampling with opacity correction (the diagonal s_f == s_b): a = 1 - u^d, C = c a.
void pointEntry(const double* node, double d, float out[4]) {
    const double al = -std::expm1(d * std::log(clampU(node[3])));
    out[0] = float(node[0] * al);
    out[1] = float(node[1] * al);
    out[2] = float(node[2] * al);
    out[3] = float(al);
}

// The TF values (r, g, b, u) at scalar s inside piece p.
void pieceValues(const double* p, double s, double v[4]) {
    const double w = (s - p[0]) / (p[1] - p[0]);
    for (int c = 0; c < 4; ++c) v[c] = p[2 + c] + (p[6 + c] - p[2 + c]) * w;
}

// Composites the part [a, b] (travel order) of piece p onto (T, C); lam = d * |b - a| in
// units of the segment parameter w. Returns true once the transmittance is negligible.
bool integratePiece(const double* p, double a, double b, double lam, double& T, double C[3]) {
    double va[4], vb[4];
    pieceValues(p, a, va);
    pieceValues(p, b, vb);
    const double ua = clampU(va[3]), ub = clampU(vb[3]);
    const double dc = std::max(std::fabs(vb[0] - va[0]),
                               std::max(std::fabs(vb[1] - va[1]), std::fabs(vb[2] - va[2])));
    const double dtau = std::fabs(std::log(ua) - std::log(ub));
    const double est = T * dc * lam * dtau / (12.0 * kPreintegrationColourTolerance);
    const int n = est > 1.0 ? int(std::min(std::ceil(std::sqrt(est)), double(kMaxSubsteps))) : 1;
    const double h = 1.0 / double(n);
    double u0 = ua, c0[3] = {va[0], va[1], va[2]};
    for (int j = 0; j < n; ++j) {
        const int last = j + 1 == n;
        const double t = double(j + 1) * h;
        const double u1 = last ? ub : ua + (ub - ua) * t;
        double c1[3];
        for (int c = 0; c < 3; ++c) c1[c] = last ? vb[c] : va[c] + (vb[c] - va[c]) * t;
        const double x = lam * h * meanNegLog(u0, u1);
        const double em1 = std::expm1(-x);
        const double al = -em1, e = 1.0 + em1;
        const double g = emissionSkew(x, al, e);
        for (int c = 0; c < 3; ++c) C[c] += T * (0.5 * (c0[c] + c1[c]) * al + (c1[c] - c0[c]) * g);
        T *= e;
        if (T < kMinTransmittance) return true;
        u0 = u1;
        for (int c = 0; c < 3; ++c) c0[c] = c1[c];
    }
    return false;
}

// Exact entry (s_f, s_b) = (qf, qb) / (size - 1).
void exactEntry(const double* pieces, int nPieces, const double* nodes, int qf, int qb, int size,
                double d, float out[4]) {
    if (qf == qb) {
        pointEntry(nodes + 4 * qf, d, out);
        return;
    }
    const double sf = double(qf) / double(size - 1), sb = double(qb) / double(size - 1);
    const double inv = 1.0 / std::fabs(sb - sf);
    const int forward = qb > qf;
    double T = 1.0, C[3] = {0.0, 0.0, 0.0};
    for (int i = 0; i < nPieces; ++i) {
        const double* p = pieces + kPieceStride * (forward ? i : nPieces - 1 - i);
        double a, b;
        if (forward) {
            if (p[1] <= sf) continue;
            if (p[0] >= sb) break;
            a = std::max(p[0], sf);
            b = std::min(p[1], sb);
        } else {
            if (p[0] >= sf) continue;
            if (p[1] <= sb) break;
            a = std::min(p[1], sf);
            b = std::max(p[0], sb);
        }
        if (integratePiece(p, a, b, d * std::fabs(b - a) * inv, T, C)) break;
    }
    out[0] = float(C[0]);
    out[1] = float(C[1]);
    out[2] = float(C[2]);
    out[3] = float(1.0 - T);
}

// Fast entry from the integral functions.
void fastEntry(const FastIntegrals& F, const double* nodes, int qf, int qb, int size, double d,
               float out[4]) {
    if (qf == qb) {
        pointEntry(nodes + 4 * qf, d, out);
        return;
    }
    const int lo = std::min(qf, qb), hi = std::max(qf, qb);
    const double dT = (F.tHi[std::size_t(hi)] - F.tHi[std::size_t(lo)]) +
                      (F.tLo[std::size_t(hi)] - F.tLo[std::size_t(lo)]);
    const double D = d * dT * double(size - 1) / double(hi - lo);
    const double al = -std::expm1(-D);
    for (int c = 0; c < 3; ++c) {
        const std::size_t ih = std::size_t(3 * hi + c), il = std::size_t(3 * lo + c);
        const double dK = (F.kHi[ih] - F.kHi[il]) + (F.kLo[ih] - F.kLo[il]);
        const double mean = dT > 0.0 ? std::min(std::max(dK / dT, 0.0), 1.0) : 0.0;
        out[c] = float(al * mean);
    }
    out[3] = float(al);
}

}  // namespace

std::vector<double> tfPieces(const TransferFunction& tf) {
    const std::vector<TFPoint>& pts = tf.points();
    std::vector<double> out;
    auto emit = [&out](double x0, double x1, const double a[4], const double b[4]) {
        if (!(x1 > x0)) return;
        const double v[kPieceStride] = {x0,           x1,   a[0], a[1], a[2],
                                        clampU(a[3]), b[0], b[1], b[2], clampU(b[3])};
        for (double x : v) out.push_back(x);
    };
    // A linear piece from point a to point b; split where u = 1 - alpha crosses kUMin, so that
    // the clamped u is linear in every piece (constant kUMin beyond the crossing).
    auto push = [&emit](double x0, double x1, const TFPoint& a, const TFPoint& b) {
        const double va[4] = {a.r, a.g, a.b, 1.0 - std::clamp(a.alpha, 0.0, 1.0)};
        const double vb[4] = {b.r, b.g, b.b, 1.0 - std::clamp(b.alpha, 0.0, 1.0)};
        if ((va[3] - kUMin) * (vb[3] - kUMin) < 0.0) {
            const double w = (va[3] - kUMin) / (va[3] - vb[3]);
            double vm[4];
            for (int c = 0; c < 4; ++c) vm[c] = va[c] + (vb[c] - va[c]) * w;
            vm[3] = kUMin;
            const double xm = x0 + (x1 - x0) * w;
            emit(x0, xm, va, vm);
            emit(xm, x1, vm, vb);
            return;
        }
        emit(x0, x1, va, vb);
    };
    if (pts.empty()) {
        const TFPoint zero{0, 0, 0, 0, 0};
        push(0.0, 1.0, zero, zero);
        return out;
    }
    push(0.0, pts.front().position, pts.front(), pts.front());
    for (std::size_t i = 0; i + 1 < pts.size(); ++i)
        push(pts[i].position, pts[i + 1].position, pts[i], pts[i + 1]);
    push(pts.back().position, 1.0, pts.back(), pts.back());
    if (out.empty()) push(0.0, 1.0, pts.front(), pts.front());  // unreachable for valid TFs
    return out;
}

std::vector<double> nodeValues(const TransferFunction& tf, int size) {
    std::vector<double> out(std::size_t(size) * 4);
    for (int q = 0; q < size; ++q) {
        const auto v = tf.evaluate(double(q) / double(size - 1));
        double* o = &out[std::size_t(q) * 4];
        o[0] = v[0];
        o[1] = v[1];
        o[2] = v[2];
        o[3] = 1.0 - std::clamp(v[3], 0.0, 1.0);
    }
    return out;
}

FastIntegrals fastIntegrals(const std::vector<double>& pieces, int size, bool splitForFloat) {
    const int nPieces = int(pieces.size()) / kPieceStride;
    std::vector<double> T(std::size_t(size), 0.0), K(std::size_t(size) * 3, 0.0);
    for (int q = 0; q + 1 < size; ++q) {
        const double s0 = double(q) / double(size - 1), s1 = double(q + 1) / double(size - 1);
        double dT = 0.0, dK[3] = {0.0, 0.0, 0.0};
        for (int i = 0; i < nPieces; ++i) {
            const double* p = &pieces[std::size_t(kPieceStride) * std::size_t(i)];
            if (p[1] <= s0) continue;
            if (p[0] >= s1) break;
            const double a = std::max(p[0], s0), b = std::min(p[1], s1);
            double va[4], vb[4];
            pieceValues(p, a, va);
            pieceValues(p, b, vb);
            const double L = b - a;
            const int n = std::max(1, int(std::ceil(L * double(kFastGridCells))));
            const double h = 1.0 / double(n);
            const double ua = clampU(va[3]), ub = clampU(vb[3]);
            double u0 = ua, l0 = std::log(u0), c0[3] = {va[0], va[1], va[2]};
            for (int j = 0; j < n; ++j) {
                const int last = j + 1 == n;
                const double t = double(j + 1) * h;
                const double u1 = last ? ub : ua + (ub - ua) * t;
                const double l1 = std::log(u1);
                double c1[3];
                for (int c = 0; c < 3; ++c) c1[c] = last ? vb[c] : va[c] + (vb[c] - va[c]) * t;
                const double G = meanNegLog(u0, u1);
                dT += L * h * G;
                // int tau c over the substep: mean colour times int tau, plus the colour slope
                // against the extinction slope (h^2 / 12 of their product).
                for (int c = 0; c < 3; ++c)
                    dK[c] +=
                        L * h * (0.5 * (c0[c] + c1[c]) * G + (c1[c] - c0[c]) * (l0 - l1) / 12.0);
                u0 = u1;
                l0 = l1;
                for (int c = 0; c < 3; ++c) c0[c] = c1[c];
            }
        }
        T[std::size_t(q) + 1] = T[std::size_t(q)] + dT;
        for (int c = 0; c < 3; ++c)
            K[std::size_t(q + 1) * 3 + std::size_t(c)] =
                K[std::size_t(q) * 3 + std::size_t(c)] + dK[c];
    }
    FastIntegrals F;
    F.tHi = T;
    F.kHi = K;
    F.tLo.assign(T.size(), 0.0);
    F.kLo.assign(K.size(), 0.0);
    if (splitForFloat) {
        for (std::size_t i = 0; i < T.size(); ++i) {
            F.tHi[i] = double(float(T[i]));
            F.tLo[i] = double(float(T[i] - F.tHi[i]));
        }
        for (std::size_t i = 0; i < K.size(); ++i) {
            F.kHi[i] = double(float(K[i]));
            F.kLo[i] = double(float(K[i] - F.kHi[i]));
        }
    }
    return F;
}

void validate(int size, double length, const char* what) {
    if (size < 2 || size > 4096)
        throw InputError(std::string(what) + ": table size " + std::to_string(size) +
                         " (expected 2 to 4096 entries per axis)");
    if (!(length > 0.0) || !std::isfinite(length))
        throw InputError(std::string(what) + ": segment length " + std::to_string(length) +
                         " (expected a positive finite number)");
}

}  // namespace preint

PreintegrationTable buildPreintegrationTable(const TransferFunction& tf, double length, int size,
                                             PreintegrationMethod method, int threads) {
    preint::validate(size, length, "pre-integration table");
    PreintegrationTable table;
    table.size = size;
    table.length = length;
    table.method = method;
    table.rgba.assign(std::size_t(size) * std::size_t(size) * 4, 0.0f);
    const std::vector<double> pieces = preint::tfPieces(tf);
    const std::vector<double> nodes = preint::nodeValues(tf, size);
    const int nPieces = int(pieces.size()) / preint::kPieceStride;
    float* out = table.rgba.data();
    if (method == PreintegrationMethod::Exact) {
        parallelFor(size, threads, 1, [&](int64_t b0, int64_t b1) {
            for (int qb = int(b0); qb < int(b1); ++qb)
                for (int qf = 0; qf < size; ++qf)
                    preint::exactEntry(
                        pieces.data(), nPieces, nodes.data(), qf, qb, size, length,
                        out + (std::size_t(qb) * std::size_t(size) + std::size_t(qf)) * 4);
        });
    } else {
        const preint::FastIntegrals F = preint::fastIntegrals(pieces, size, false);
        parallelFor(size, threads, 8, [&](int64_t b0, int64_t b1) {
            for (int qb = int(b0); qb < int(b1); ++qb)
                for (int qf = 0; qf < size; ++qf)
                    preint::fastEntry(
                        F, nodes.data(), qf, qb, size, length,
                        out + (std::size_t(qb) * std::size_t(size) + std::size_t(qf)) * 4);
        });
    }
    return table;
}

void PreintegrationTable::lookup(float sf, float sb, TableLookup mode, float out[4]) const {
    if (size < 2) {
        out[0] = out[1] = out[2] = out[3] = 0.0f;
        return;
    }
    // Clamped to [0, 1]; NaN reads as 0.
    const float n = float(size - 1);
    const float xf = (sf > 0.0f ? std::min(sf, 1.0f) : 0.0f) * n;
    const float xb = (sb > 0.0f ? std::min(sb, 1.0f) : 0.0f) * n;
    const std::size_t N = std::size_t(size);
    if (mode == TableLookup::Nearest) {
        const std::size_t i = std::size_t(xf + 0.5f), j = std::size_t(xb + 0.5f);
        const float* e = &rgba[(j * N + i) * 4];
        for (int c = 0; c < 4; ++c) out[c] = e[c];
        return;
    }
    const int i = std::min(int(xf), size - 2), j = std::min(int(xb), size - 2);
    const float wf = xf - float(i), wb = xb - float(j);
    const float* e00 = &rgba[(std::size_t(j) * N + std::size_t(i)) * 4];
    const float* e01 = e00 + 4;
    const float* e10 = e00 + N * 4;
    const float* e11 = e10 + 4;
    for (int c = 0; c < 4; ++c)
        out[c] = (1.0f - wb) * ((1.0f - wf) * e00[c] + wf * e01[c]) +
                 wb * ((1.0f - wf) * e10[c] + wf * e11[c]);
}

void correctEntryForLength(const float in[4], double ratio, float out[4]) {
    const double a = in[3];
    if (!(a > 0.0)) {
        out[0] = out[1] = out[2] = out[3] = 0.0f;
        return;
    }
    if (a >= 1.0) {
        for (int c = 0; c < 4; ++c) out[c] = in[c];
        return;
    }
    const double a2 = -std::expm1(ratio * std::log1p(-a));
    const double f = a2 / a;
    for (int c = 0; c < 3; ++c) out[c] = float(double(in[c]) * f);
    out[3] = float(a2);
}

PreintegrationTable correctForLength(const PreintegrationTable& table, double newLength,
                                     int threads) {
    preint::validate(table.size, newLength, "pre-integration length correction");
    if (!(table.length > 0.0) || !std::isfinite(table.length))
        throw InputError("pre-integration length correction: the table's segment length " +
                         std::to_string(table.length) + " is not positive and finite");
    const std::size_t N = std::size_t(table.size);
    if (table.rgba.size() != N * N * 4)
        throw InputError("pre-integration length correction: the table holds " +
                         std::to_string(table.rgba.size()) + " floats (expected " +
                         std::to_string(N * N * 4) + ")");
    PreintegrationTable out = table;
    out.length = newLength;
    const double ratio = newLength / table.length;
    parallelFor(int64_t(N), threads, 16, [&](int64_t b0, int64_t b1) {
        for (std::size_t k = std::size_t(b0) * N; k < std::size_t(b1) * N; ++k)
            correctEntryForLength(&table.rgba[k * 4], ratio, &out.rgba[k * 4]);
    });
    return out;
}

}  // namespace fsw
