// The pre-integrated renderer's view of its table: inline nearest / bilinear lookups for the
// inner loops (PreintegrationTable's layout: entry (q_f, q_b) at (q_b * size + q_f) * 4,
// scalar q / (size - 1); the same results as PreintegrationTable::lookup to float rounding),
// a range test that tells when every entry a slab could look up is fully transparent, and a
// faster repeated opacity correction.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "fsw/preintegration.hpp"

namespace fsw {

struct TableView {
    const float* rgba = nullptr;  // size x size x 4, premultiplied
    int size = 0;
    float scale = 0;  // size - 1

    TableView() = default;
    explicit TableView(const PreintegrationTable& t)
        : rgba(t.rgba.data()), size(t.size), scale(float(t.size - 1)) {}

    // Clamped to [0, 1]; NaN reads as 0.
    static float clamp01(float s) { return s > 0.0f ? std::min(s, 1.0f) : 0.0f; }

    // Entry nearest to (sf, sb).
    void nearest(float sf, float sb, float out[4]) const {
        const int qf = int(clamp01(sf) * scale + 0.5f);
        const int qb = int(clamp01(sb) * scale + 0.5f);
        const float* e = rgba + (std::size_t(qb) * std::size_t(size) + std::size_t(qf)) * 4;
        for (int c = 0; c < 4; ++c) out[c] = e[c];
    }

    // Bilinear interpolation between the four entries around (sf, sb).
    void bilinear(float sf, float sb, float out[4]) const {
        const float xf = clamp01(sf) * scale;
        const float xb = clamp01(sb) * scale;
        const int qf = std::min(int(xf), size - 2), qb = std::min(int(xb), size - 2);
        const float wf = xf - float(qf), wb = xb - float(qb);
        const float* e0 = rgba + (std::size_t(qb) * std::size_t(size) + std::size_t(qf)) * 4;
        const float* e1 = e0 + std::size_t(size) * 4;
        for (int c = 0; c < 4; ++c) {
            const float t = e0[c] + wf * (e0[c + 4] - e0[c]);
            const float b = e1[c] + wf * (e1[c + 4] - e1[c]);
            out[c] = t + wb * (b - t);
        }
    }
};

// Which index ranges of a table are entirely zero: zero(a, b) (a <= b) is true when every
// entry (q_f, q_b) with q_f, q_b in [a, b] is (0, 0, 0, 0).
class ZeroRanges {
  public:
    ZeroRanges() = default;
    explicit ZeroRanges(const PreintegrationTable& t);
    // True when every lookup (nearest or bilinear) of scalars interpolated from values in
    // [lo, hi] (normalized) returns exactly zero. Interpolation a + w (b - a) may round past
    // max(a, b) by an ulp: a margin of 1e-3 entries absorbs it; equal taps interpolate
    // exactly, so lo == hi needs none (and an all-zero block tests entry (0, 0) alone).
    bool transparent(float lo, float hi) const {
        const float m = lo < hi ? 1e-3f : 0.0f;
        const float x0 = TableView::clamp01(lo) * scale_ - m;
        const float x1 = TableView::clamp01(hi) * scale_ + m;
        // floor(x0) clamped to >= 0 and ceil(x1), without libm calls (x1 >= 0).
        const int a = std::min(int(std::max(x0, 0.0f)), size_ - 1);
        const int t = int(x1);
        const int b = std::min(t + (float(t) < x1 ? 1 : 0), size_ - 1);
        return zero_[std::size_t(a) * std::size_t(size_) + std::size_t(b)] != 0;
    }

  private:
    int size_ = 0;
    float scale_ = 0;
    std::vector<uint8_t> zero_;  // [a * size + b], a <= b
};

// correctForLength (fsw/preintegration.hpp) for many lengths of one table: log(1 - a) per
// entry computed once (logTransmittance), then each correction is one expm1 per entry. The
// result equals correctForLength(table, newLength) bit for bit; `out` is reused.
std::vector<double> logTransmittance(const PreintegrationTable& table);
void correctForLength(const PreintegrationTable& table, const std::vector<double>& logT,
                      double newLength, int threads, PreintegrationTable& out);

}  // namespace fsw
