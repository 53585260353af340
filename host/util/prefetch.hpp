// Software prefetch of the taps a slice loop reads next. Sparse walks of a slice stack (early
// ray termination leaves a few open pixels per row) jump between rows and slices, a pattern
// the hardware prefetchers do not follow; the loops ask for the next slice's lines instead.
#pragma once
#include <cstddef>
#include <cstdint>

namespace fsw {

// Asks for the cache lines of taps [p + offset, p + offset + count) (unless `topRow` is
// false) and of the same taps one row below (rowStride taps; T: float or 8-bit codes). A loop over
// consecutive image rows of one slice asks for the top row only for its first image row: every
// later row's top tap row is the row below of the one before (asking twice costs time). Only
// a hint: nothing is read, and the address may lie outside any array (the last slice's "next"
// slice), so it is formed as an integer.
template <typename T>
inline void prefetchTapRows(const T* p, int64_t offset, int64_t count, int64_t rowStride,
                            bool topRow) {
#if defined(__GNUC__) || defined(__clang__)
    constexpr std::uintptr_t kLine = 64;
    constexpr int64_t kSize = int64_t(sizeof(T));
    const std::uintptr_t begin = std::uintptr_t(p) + std::uintptr_t(offset * kSize);
    const std::uintptr_t end = begin + std::uintptr_t(count * kSize);
    const std::uintptr_t below = std::uintptr_t(rowStride * kSize);
    // The first and last line without a loop (most runs span one or two: a loop's exit would
    // be mispredicted once per run), the lines between them, if any, in a loop.
    const std::uintptr_t first = begin & ~(kLine - 1), last = (end - 1) & ~(kLine - 1);
    if (topRow) {
        __builtin_prefetch(reinterpret_cast<const void*>(first), 0, 3);
        __builtin_prefetch(reinterpret_cast<const void*>(last), 0, 3);
    }
    __builtin_prefetch(reinterpret_cast<const void*>(first + below), 0, 3);
    __builtin_prefetch(reinterpret_cast<const void*>(last + below), 0, 3);
    for (std::uintptr_t a = first + kLine; a < last; a += kLine) {
        if (topRow) __builtin_prefetch(reinterpret_cast<const void*>(a), 0, 3);
        __builtin_prefetch(reinterpret_cast<const void*>(a + below), 0, 3);
    }
#else
    (void)p, (void)offset, (void)count, (void)rowStride, (void)topRow;
#endif
}

// prefetchTapRows of a stack row's coded taps where it has them, else of its floats.
inline void prefetchTapRows(const uint8_t* codes, const float* floats, int64_t offset,
                            int64_t count, int64_t rowStride, bool topRow) {
    if (codes)
        prefetchTapRows(codes, offset, count, rowStride, topRow);
    else
        prefetchTapRows(floats, offset, count, rowStride, topRow);
}

}  // namespace fsw
