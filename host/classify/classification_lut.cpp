// Sampled, opacity-corrected transfer function.
#include "classify/classification_lut.hpp"

namespace fsw {

ClassificationLut::ClassificationLut(const TransferFunction& tf, double distance)
    : rgba_(std::size_t(kEntries) * 4), prefix_(std::size_t(kEntries) + 1, 0) {
    for (int i = 0; i < kEntries; ++i) {
        const auto c = tf.evaluate(double(i) / (kEntries - 1));
        const double a = std::clamp(c[3], 0.0, 1.0);
        const double ac = a >= 1.0 ? 1.0 : 1.0 - std::pow(1.0 - a, distance);
        float* o = &rgba_[std::size_t(i) * 4];
        o[0] = float(c[0] * ac);
        o[1] = float(c[1] * ac);
        o[2] = float(c[2] * ac);
        o[3] = float(ac);
        prefix_[std::size_t(i) + 1] = prefix_[std::size_t(i)] + (ac > 0 ? 1 : 0);
    }
}

}  // namespace fsw
