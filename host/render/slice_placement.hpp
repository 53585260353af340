// Where a slice lands on the intermediate image, and the opaque-pixel skip links of a row:
// shared by the classic and pre-integrated shear-warp renderers (the same placement, so
// their slices are sampled at the same positions).
#pragma once
#include <cmath>
#include <cstddef>
#include <numeric>
#include <vector>

namespace fsw {

// Placement of one slice along one axis: integer offset n and bilinear weight w of the upper
// tap, snapped so exact integer offsets give w == 0.
struct AxisPlacement {
    int n = 0;
    bool exact = true;
    float w = 0;  // weight of tap index0 + 1
    // Valid first/last intermediate coordinate and the tap index for coordinate c.
    int first(int = 0) const { return exact ? n : n + 1; }
    int last(int size) const { return n + size - 1; }
    int tap(int c) const { return exact ? c - n : c - n - 1; }
};

inline AxisPlacement place(double offset) {
    AxisPlacement p;
    double fl = std::floor(offset);
    double frac = offset - fl;
    if (frac > 1 - 1e-9) {
        fl += 1;
        frac = 0;
    }
    p.n = int(fl);
    p.exact = frac < 1e-9;
    p.w = p.exact ? 0.0f : float(1 - frac);
    return p;
}

// Skip links over a row: find(u) is the first pixel >= u that is not opaque.
class OpaqueLinks {
  public:
    void reset(int n) {
        next_.resize(std::size_t(n) + 1);
        std::iota(next_.begin(), next_.end(), 0);
    }
    int find(int u) {
        int r = u;
        while (next_[std::size_t(r)] != r) r = next_[std::size_t(r)];
        while (next_[std::size_t(u)] != r) {
            const int nx = next_[std::size_t(u)];
            next_[std::size_t(u)] = r;
            u = nx;
        }
        return r;
    }
    void markOpaque(int u) { next_[std::size_t(u)] = u + 1; }

  private:
    std::vector<int> next_;
};

}  // namespace fsw
