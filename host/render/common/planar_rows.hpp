// Rows of premultiplied RGBA pixels stored planar in blocks of eight, the compositing buffer of
// the classic and pre-integrated AVX2 loops: block b holds pixels 8b .. 8b + 7 as 32 floats, the
// eight reds, then the greens, blues and alphas. Within a channel the pixels lie in the order 0, 2,
// 4, 6, 1, 3, 5, 7, the order in which two-pixel RGBA registers transpose into planar ones (4
// unpacks and 4 shuffles, no lane crossing).
#pragma once
#include <array>
#include <cstddef>

#include "fsw/image.hpp"

namespace fsw::planar {

constexpr int kPixels = 8;            // pixels per block
constexpr int kFloats = 4 * kPixels;  // floats per block
constexpr int blocks(int width) {
    return (width + kPixels - 1) / kPixels;
}

// Position within a channel of the block's pixel p (0..7), and its inverse.
constexpr int laneOf(int p) {
    return (p & 1) ? 4 + p / 2 : p / 2;
}
constexpr int pixelOf(int lane) {
    return lane < 4 ? 2 * lane : 2 * (lane - 4) + 1;
}

// Position of channel ch of pixel x in a planar row.
constexpr int offset(int x, int ch) {
    return (x / kPixels) * kFloats + ch * kPixels + laneOf(x % kPixels);
}

// This thread's planar rows: at least `floats` floats, 32-byte aligned, kept between calls (one
// user at a time per thread).
float* bandBuffer(std::size_t floats);

// Pixels [0, width) of a planar row as interleaved RGBA (4 floats per pixel); returns the
// first and last pixel with a nonzero channel (first > last: none). Only call when
// avx2Enabled().
std::array<int, 2> toRgbaAvx2(const float* row, int width, float* rgba);

// A band of `rows` planar rows of an image `width` pixels wide, in this thread's buffer: the
// AVX2 loops composite into its rows, cleared first, and copy them into the image at the end.
class Band {
  public:
    Band(int width, int rows)
        : width_(width),
          floats_(std::size_t(blocks(width)) * kFloats),
          data_(bandBuffer(std::size_t(rows) * floats_)) {}
    float* row(int r) const { return data_ + std::size_t(r) * floats_; }
    // Rows [0, rows) to transparent black.
    void clear(int rows) const;
    // Rows [0, rows) into rows v0 .. v0 + rows - 1 of `image` (width_ wide), and their spans
    // of nonzero pixels into spans[v0 ..] (ImageSpanAccess::knownSpans; the caller sized them with
    // ImageSpanAccess::spans and declares them known when every band is done). Only call when
    // avx2Enabled().
    void copyInto(Image& image, std::array<int, 2>* spans, int v0, int rows) const;

  private:
    int width_;
    std::size_t floats_;  // per row
    float* data_;
};

}  // namespace fsw::planar
