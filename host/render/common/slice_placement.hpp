// Where a slice lands on the intermediate image, and the opaque-pixel skip links of a row:
// shared by the classic and pre-integrated shear-warp renderers (the same placement, so
// their slices are sampled at the same positions).
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>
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

// Where slice k lands on the intermediate image (the CPU renderer's placement, so both
// backends snap offsets identically): pixel (u, v) is covered when firstU <= u <= lastU and
// firstV <= v <= lastV, its upper-left tap is (u - offU, v - offV) and wi, wj are the bilinear
// weights of the taps +1. Layout shared with SlicePlace in kernels/common.cl.
struct SlicePlacement {
    int32_t firstU = 0, lastU = -1, firstV = 0, lastV = -1;
    int32_t offU = 0, offV = 0;
    float wi = 0, wj = 0;
};

// Every slice's placement along i and j for a view (slices 0..K-1 at their sheared offsets).
struct SlicePlacements {
    std::vector<AxisPlacement> i, j;
    template <typename Factorization>
    SlicePlacements(const Factorization& sw, int K) : i(std::size_t(K)), j(std::size_t(K)) {
        for (int k = 0; k < K; ++k) {
            i[std::size_t(k)] = place(sw.offsetI(k));
            j[std::size_t(k)] = place(sw.offsetJ(k));
        }
    }
    // The same for the OpenCL kernels, for slices of I x J samples.
    std::vector<SlicePlacement> forDevice(int I, int J) const {
        std::vector<SlicePlacement> sp(i.size());
        for (std::size_t k = 0; k < sp.size(); ++k) {
            const AxisPlacement &PI = i[k], &PJ = j[k];
            sp[k] = {PI.first(), PI.last(I), PJ.first(), PJ.last(J),
                     -PI.tap(0), -PJ.tap(0), PI.w,       PJ.w};
        }
        return sp;
    }
};

// Skip links over a row: find(u) is the first pixel >= u that is not opaque.
class OpaqueLinks {
  public:
    // Entries past pixel n a vector loop may read (always "not opaque").
    static constexpr int kPad = 8;
    void reset(int n) {
        next_.resize(std::size_t(n) + 1 + kPad);
        std::iota(next_.begin(), next_.end(), 0);
    }
    // Pixel u is opaque when data()[u] != u; valid for u < n + 1 + kPad.
    const int* data() const { return next_.data(); }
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
    // The links themselves, for vector loops that mark several pixels at once (pixel u opaque:
    // data()[u] = u + 1, what markOpaque writes).
    int* data() { return next_.data(); }

  private:
    std::vector<int> next_;
};

}  // namespace fsw
