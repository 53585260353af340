// Sampled, opacity-corrected transfer function.
#include "classify/classification_lut.hpp"

#include <cmath>
#include <cstdint>

#include "util/parallel.hpp"

namespace fsw {

ClassificationLut::Samples ClassificationLut::sample(const TransferFunction& tf) {
    Samples s(static_cast<std::size_t>(kEntries));
    for (int i = 0; i < kEntries; ++i) {
        const auto c = tf.evaluate(double(i) / (kEntries - 1));
        s[std::size_t(i)] = {c[0], c[1], c[2], std::log1p(-std::clamp(c[3], 0.0, 1.0))};
    }
    return s;
}

ClassificationLut::ClassificationLut(const TransferFunction& tf, double distance)
    : ClassificationLut(sample(tf), distance) {}

ClassificationLut::ClassificationLut(const Samples& samples, double distance, int threads)
    : rgba_(std::size_t(kEntries) * 4), prefix_(std::size_t(kEntries) + 1, 0) {
    std::vector<uint8_t> positive(static_cast<std::size_t>(kEntries));  // ac > 0 (double)
    parallelFor(kEntries, threads, 512, [&](int64_t i0, int64_t i1) {
        for (int64_t i = i0; i < i1; ++i) {
            const std::array<double, 4>& c = samples[std::size_t(i)];
            // An opaque entry (log transparency -inf) stays opaque at any distance.
            const double ac = c[3] == -INFINITY ? 1.0 : 1.0 - std::exp(distance * c[3]);
            float* o = &rgba_[std::size_t(i) * 4];
            o[0] = float(c[0] * ac);
            o[1] = float(c[1] * ac);
            o[2] = float(c[2] * ac);
            o[3] = float(ac);
            positive[std::size_t(i)] = ac > 0 ? 1 : 0;
        }
    });
    for (int i = 0; i < kEntries; ++i)
        prefix_[std::size_t(i) + 1] = prefix_[std::size_t(i)] + positive[std::size_t(i)];
    int first = -1, last = -1;
    for (int i = 0; i < kEntries; ++i)
        if (rgba_[std::size_t(i) * 4 + 3] > 0) {
            if (first < 0) first = i;
            last = i;
        }
    const float step = 1.0f / float(kEntries - 1);
    if (first < 0) {  // nothing visible: an empty interval
        visibleLo_ = 1;
        visibleHi_ = 0;
    } else {
        // Entries interpolate linearly with their neighbours; the clamped ends reach to
        // infinity.
        visibleLo_ = first == 0 ? -INFINITY : float(first - 1) * step;
        visibleHi_ = last == kEntries - 1 ? INFINITY : float(last + 1) * step;
    }
}

}  // namespace fsw
