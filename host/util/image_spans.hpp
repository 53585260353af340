// Writers that keep an Image's record of where it is zero (ImageSpanAccess::knownSpans): access to
// its pixels and its per-row spans without forgetting them.
#pragma once
#include <array>
#include <vector>

#include "fsw/image.hpp"

namespace fsw {

struct ImageSpanAccess {
    // Per row y, the columns [first, last] outside which every pixel of the row is zero
    // (first > last: the whole row), or nullptr when not known.
    static const std::vector<std::array<int, 2>>* knownSpans(const Image& img) {
        return img.known() && img.spans_.size() == std::size_t(img.h_) ? &img.spans_ : nullptr;
    }
    // The pixels, for writing, the record kept.
    static float* pixels(Image& img) { return img.px_.data(); }
    // The per-row spans, sized to the image's height (contents unspecified where they were not
    // known); the record stays forgotten until `declareKnown`.
    static std::vector<std::array<int, 2>>& spans(Image& img) {
        img.forgetSpans();
        img.spans_.resize(std::size_t(img.h_));
        return img.spans_;
    }
    // The spans written through `spans` describe the pixels now.
    static void declareKnown(Image& img) { img.known_.store(true, std::memory_order_relaxed); }
};

}  // namespace fsw
