// Software prefetch of the taps a slice loop reads next. Sparse walks of a slice stack (early
// ray termination leaves a few open pixels per row) jump between rows and slices, a pattern
// the hardware prefetchers do not follow; the loops ask for the next slice's lines instead.
#pragma once
#include <cstddef>
#include <cstdint>

namespace fsw {

// Asks for the cache lines of floats [p + offset, p + offset + count) (unless `topRow` is
// false) and of the same floats one row below (rowStride floats). A loop over consecutive image
// rows of one slice asks for the top row only for its first image row: every later row's top
// tap row is the row below of the one before (2-5% faster than asking twice). Only a hint:
// nothing is read, and the address may lie outside any array (the last slice's "next" slice),
// so it is formed as an integer.
inline void prefetchTapRows(const float* p, int64_t offset, int64_t count, int64_t rowStride,
                            bool topRow) {
#if defined(__GNUC__) || defined(__clang__)
    constexpr std::uintptr_t kLine = 64;
    const std::uintptr_t begin = std::uintptr_t(p) + std::uintptr_t(offset * 4);
    const std::uintptr_t end = begin + std::uintptr_t(count * 4);
    const std::uintptr_t below = std::uintptr_t(rowStride * 4);
    for (std::uintptr_t a = begin & ~(kLine - 1); a < end; a += kLine) {
        if (topRow) __builtin_prefetch(reinterpret_cast<const void*>(a), 0, 3);
        __builtin_prefetch(reinterpret_cast<const void*>(a + below), 0, 3);
    }
#else
    (void)p, (void)offset, (void)count, (void)rowStride, (void)topRow;
#endif
}

}  // namespace fsw
