// Zero-range test and repeated opacity correction of pre-integration tables.
#include "render/preintegrated/preintegrated_table.hpp"

#include "util/parallel.hpp"

namespace fsw {

ZeroRanges::ZeroRanges(const PreintegrationTable& t)
    : size_(t.size), scale_(float(t.size - 1)), zero_(std::size_t(t.size) * t.size, 0) {
    const int n = t.size;
    auto isZero = [&](int qf, int qb) {
        const float* e = &t.rgba[(std::size_t(qb) * n + qf) * 4];
        return e[0] == 0 && e[1] == 0 && e[2] == 0 && e[3] == 0;
    };
    // [a, b]^2 = [a + 1, b]^2 u [a, b - 1]^2 u {(a, b), (b, a)}: by increasing width.
    for (int a = 0; a < n; ++a) zero_[std::size_t(a) * n + a] = isZero(a, a) ? 1 : 0;
    for (int w = 1; w < n; ++w)
        for (int a = 0; a + w < n; ++a) {
            const int b = a + w;
            zero_[std::size_t(a) * n + b] = zero_[std::size_t(a + 1) * n + b] &&
                                                    zero_[std::size_t(a) * n + b - 1] &&
                                                    isZero(a, b) && isZero(b, a)
                                                ? 1
                                                : 0;
        }
}

std::vector<double> logTransmittance(const PreintegrationTable& t) {
    std::vector<double> logT(std::size_t(t.size) * std::size_t(t.size), 0.0);
    for (std::size_t e = 0; e < logT.size(); ++e) {
        const double a = t.rgba[e * 4 + 3];
        logT[e] = a > 0.0 && a < 1.0 ? std::log1p(-a) : 0.0;  // unused outside (0, 1)
    }
    return logT;
}

void correctForLength(const PreintegrationTable& t, const std::vector<double>& logT,
                      double newLength, int threads, PreintegrationTable& out) {
    if (!(newLength > 0.0) || !std::isfinite(newLength) || !(t.length > 0.0) ||
        logT.size() != std::size_t(t.size) * std::size_t(t.size)) {
        out = correctForLength(t, newLength, threads);  // validates (throws InputError)
        return;
    }
    out.size = t.size;
    out.method = t.method;
    out.length = newLength;
    out.rgba.resize(t.rgba.size());
    const double ratio = newLength / t.length;
    const int64_t N = t.size;
    // correctEntryForLength (host/classify/preintegration.cpp) with log1p(-a) looked up. The
    // opacity of a slab does not depend on its direction, so entries (f, b) and (b, f) mostly
    // hold the same alpha: their correction factor is computed once (where the two alphas are
    // equal as floats, so the result is the same bit for bit).
    auto correct = [&](std::size_t e, double& a2, double& f) {
        const float* in = &t.rgba[e * 4];
        float* o = &out.rgba[e * 4];
        const double a = in[3];
        if (!(a > 0.0)) {
            o[0] = o[1] = o[2] = o[3] = 0.0f;
            return false;
        }
        if (a >= 1.0) {
            for (int c = 0; c < 4; ++c) o[c] = in[c];
            return false;
        }
        a2 = -std::expm1(ratio * logT[e]);
        f = a2 / a;
        for (int c = 0; c < 3; ++c) o[c] = float(double(in[c]) * f);
        o[3] = float(a2);
        return true;
    };
    parallelFor(N, threads, 8, [&](int64_t i0, int64_t i1) {
        for (int64_t i = i0; i < i1; ++i)
            for (int64_t j = i; j < N; ++j) {
                const std::size_t e = std::size_t(i * N + j), m = std::size_t(j * N + i);
                double a2 = 0, f = 0;
                const bool corrected = correct(e, a2, f);
                if (m == e) continue;
                if (corrected && t.rgba[m * 4 + 3] == t.rgba[e * 4 + 3]) {
                    const float* in = &t.rgba[m * 4];
                    float* o = &out.rgba[m * 4];
                    for (int c = 0; c < 3; ++c) o[c] = float(double(in[c]) * f);
                    o[3] = float(a2);
                } else {
                    correct(m, a2, f);
                }
            }
    });
}

}  // namespace fsw
