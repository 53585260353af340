// What the AVX2 row loops (avx2_row_blocks.hpp) are told of a row visit beyond its taps: the
// pixels, the row's blocks not yet all opaque, and the next slice's prefetch; and the band's
// bits of blocks not yet all opaque that they keep.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "render/common/planar_rows.hpp"

namespace fsw {

// Pixels [first, end] of a row visit; `openBlocks` (OpenBlocks::row) has the bit of each aligned
// block of eight pixels cleared once all its pixels are opaque: such blocks are not visited
// again. With `prefetch`, the next slice's taps of the visited pixels (`nextSlice` taps on) are
// asked for, their top row only with `prefetchTop`.
struct RowVisitPixels {
    int first = 0, end = -1;
    uint64_t* openBlocks = nullptr;
    bool prefetch = false, prefetchTop = false;
    int64_t nextSlice = 0;
};

// A band's rows of bits, one per aligned block of eight pixels of an image `width` wide.
class OpenBlocks {
  public:
    OpenBlocks(int width, int rows)
        : words_((planar::blocks(width) + 63) / 64),
          bits_(std::size_t(rows) * std::size_t(words_)) {}
    // Every block open again (a new band).
    void reset() { bits_.assign(bits_.size(), ~uint64_t(0)); }
    uint64_t* row(int r) { return &bits_[std::size_t(r) * std::size_t(words_)]; }

  private:
    int words_;
    std::vector<uint64_t> bits_;
};

}  // namespace fsw
