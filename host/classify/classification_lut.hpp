// A sampled transfer function for the renderers' inner loops: premultiplied RGBA with the
// opacity already corrected for the sample distance, linear interpolation between entries,
// and a prefix count of non-transparent entries to test whole scalar intervals at once.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "fsw/transfer_function.hpp"

namespace fsw {

class ClassificationLut {
  public:
    static constexpr int kEntries = 4096;

    // The transfer function at the entries' scalars: colour and the logarithm of the
    // transparency, log(1 - alpha) with alpha clamped to [0, 1] (-inf for an opaque entry):
    // what a table depends on besides the distance, to keep across frames of one transfer
    // function. Per frame, a' = 1 - exp(distance log(1 - a)) costs an exp per entry instead of
    // a pow (2.5x cheaper; the same floats as 1 - pow(1 - a, distance) on every entry of a
    // ramp, tested).
    using Samples = std::vector<std::array<double, 4>>;
    static Samples sample(const TransferFunction& tf);

    // `distance`: the sample distance in units of the TF's reference length (opacity is
    // given per unit length): a' = 1 - (1 - a)^distance, premultiplied colour c a'.
    ClassificationLut(const TransferFunction& tf, double distance);
    // The same table from sample(tf); `threads` share the corrections.
    ClassificationLut(const Samples& samples, double distance, int threads = 1);

    // Premultiplied RGBA at normalized scalar s (clamped to [0, 1]).
    void lookup(float s, float out[4]) const {
        float x = std::clamp(s, 0.0f, 1.0f) * float(kEntries - 1);
        int i = std::min(int(x), kEntries - 2);
        const float w = x - float(i);
        const float* a = &rgba_[std::size_t(i) * 4];
        for (int c = 0; c < 4; ++c) out[c] = a[c] + w * (a[c + 4] - a[c]);
    }
    // True when every scalar in [lo, hi] classifies as fully transparent (one entry of
    // margin on each side absorbs rounding of interpolated samples).
    bool transparent(float lo, float hi) const {
        const int a = std::clamp(int(std::floor(lo * float(kEntries - 1))) - 1, 0, kEntries - 1);
        const int b = std::clamp(int(std::ceil(hi * float(kEntries - 1))) + 1, 0, kEntries - 1);
        return prefix_[std::size_t(b) + 1] - prefix_[std::size_t(a)] == 0;
    }

    // False only when lookup(s) is certainly fully transparent: a one-compare pre-test for
    // the inner loops (scalars outside the open interval around the non-transparent entries).
    bool mayBeVisible(float s) const { return s > visibleLo_ && s < visibleHi_; }
    float visibleLo() const { return visibleLo_; }
    float visibleHi() const { return visibleHi_; }
    // The table itself (kEntries x 4 floats), e.g. to upload it to a device.
    const std::vector<float>& table() const { return rgba_; }

  private:
    std::vector<float> rgba_;  // kEntries x 4, premultiplied, corrected
    std::vector<int> prefix_;  // prefix_[n] = entries < n with alpha > 0
    float visibleLo_ = 0, visibleHi_ = 0;
};

}  // namespace fsw
