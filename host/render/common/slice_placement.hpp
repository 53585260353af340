// Where a slice lands on the intermediate image, and the opaque-pixel skip links of a row:
// shared by the classic and pre-integrated shear-warp renderers (the same placement, so
// their slices are sampled at the same positions).
#pragma once
#include <array>
#include <climits>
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

// The part of a bigger volume that a renderer holds (fsw/brick.hpp's Brick): the global
// voxel of its view's voxel (0, 0, 0) and the global voxels [ownBegin, ownEnd) whose samples
// it renders, x, y, z.
struct BrickGrid {
    std::array<int64_t, 3> global{0, 0, 0};
    std::array<int64_t, 3> origin{0, 0, 0};
    std::array<int64_t, 3> ownBegin{0, 0, 0}, ownEnd{0, 0, 0};
};

// The pixels [u0, u1] x [v0, v1] of a slice whose samples are a brick's own: those whose
// upper-left tap lies in the brick's owned voxels (every pixel outside a brick).
struct PixelWindow {
    int u0 = INT_MIN / 2, u1 = INT_MAX / 2, v0 = INT_MIN / 2, v1 = INT_MAX / 2;
};

// Every slice's placement along i and j for a view (slices 0..K-1 at their sheared offsets).
struct SlicePlacements {
    std::vector<AxisPlacement> i, j;
    // A brick's window of each slice (empty: the whole volume, no window). The pre-integrated
    // renderer takes the window of a slab's slice of lower k.
    std::vector<PixelWindow> owned;
    template <typename Factorization>
    SlicePlacements(const Factorization& sw, int K) : i(std::size_t(K)), j(std::size_t(K)) {
        for (int k = 0; k < K; ++k) {
            i[std::size_t(k)] = place(sw.offsetI(k));
            j[std::size_t(k)] = place(sw.offsetJ(k));
        }
    }
    // A brick's slices 0..K-1 on the global slice grid of `sw` (the factorization of the whole
    // volume): local slice k is global slice k + origin along k, placed where the global slice
    // is, shifted by the brick's origin along i and j (integers, so the weights are the
    // global ones bit for bit).
    template <typename Factorization>
    SlicePlacements(const Factorization& sw, int K, const BrickGrid& b)
        : i(std::size_t(K)), j(std::size_t(K)), owned(std::size_t(K)) {
        const std::array<int, 3>& p = sw.perm;
        const int64_t oi = b.origin[std::size_t(p[0])], oj = b.origin[std::size_t(p[1])];
        const int64_t ok = b.origin[std::size_t(p[2])];
        const auto own = [&](int a, int64_t& lo, int64_t& hi) {
            lo = b.ownBegin[std::size_t(p[std::size_t(a)])];
            hi = b.ownEnd[std::size_t(p[std::size_t(a)])];
        };
        int64_t i0, i1, j0, j1, k0, k1;
        own(0, i0, i1);
        own(1, j0, j1);
        own(2, k0, k1);
        for (int k = 0; k < K; ++k) {
            const double kg = double(k + ok);
            AxisPlacement pi = place(sw.offsetI(kg)), pj = place(sw.offsetJ(kg));
            PixelWindow& w = owned[std::size_t(k)];
            if (k + ok < k0 || k + ok >= k1) {
                w = PixelWindow{0, -1, 0, -1};
            } else {  // pixel c taps global voxel c - n (exact) or c - n - 1
                const int64_t di = pi.exact ? pi.n : pi.n + 1, dj = pj.exact ? pj.n : pj.n + 1;
                w = PixelWindow{int(i0 + di), int(i1 - 1 + di), int(j0 + dj), int(j1 - 1 + dj)};
            }
            pi.n += int(oi);
            pj.n += int(oj);
            i[std::size_t(k)] = pi;
            j[std::size_t(k)] = pj;
        }
    }
    // Slice k's own pixels (all of them outside a brick).
    PixelWindow window(int k) const {
        return owned.empty() ? PixelWindow{} : owned[std::size_t(k)];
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
