// RGBA float images (premultiplied alpha) and writing them with OpenImageIO.
#pragma once
#include <array>
#include <atomic>
#include <string>
#include <utility>
#include <vector>

#include "fsw/export.hpp"

namespace fsw {

struct ImageSpanAccess;

class FSW_API Image {
  public:
    Image() = default;
    Image(int width, int height)
        : w_(width), h_(height), px_(std::size_t(width) * height * 4, 0.f) {}
    Image(const Image& o) : w_(o.w_), h_(o.h_), px_(o.px_), spans_(o.spans_), known_(o.known()) {}
    Image(Image&& o) noexcept
        : w_(o.w_),
          h_(o.h_),
          px_(std::move(o.px_)),
          spans_(std::move(o.spans_)),
          known_(o.known()) {
        o.w_ = o.h_ = 0;
        o.forgetSpans();
    }
    Image& operator=(const Image& o) {
        if (this != &o) {
            forgetSpans();  // until the copy is whole
            w_ = o.w_;
            h_ = o.h_;
            px_ = o.px_;
            spans_ = o.spans_;
            known_.store(o.known(), std::memory_order_relaxed);
        }
        return *this;
    }
    Image& operator=(Image&& o) noexcept {
        if (this != &o) {
            w_ = o.w_;
            h_ = o.h_;
            px_ = std::move(o.px_);
            spans_ = std::move(o.spans_);
            known_.store(o.known(), std::memory_order_relaxed);
            o.w_ = o.h_ = 0;
            o.px_.clear();
            o.forgetSpans();
        }
        return *this;
    }

    // Makes the image width x height and all zero (transparent black), reusing its memory
    // where it has room: for frames whose size changes a little, no allocation, no page faults.
    void reset(int width, int height) {
        forgetSpans();
        w_ = width;
        h_ = height;
        px_.assign(std::size_t(width) * std::size_t(height) * 4, 0.f);
    }

    // Makes the image width x height without clearing it (for a caller that writes every
    // pixel itself, e.g. row by row on its threads); memory reused as by reset.
    void resize(int width, int height) {
        forgetSpans();
        w_ = width;
        h_ = height;
        px_.resize(std::size_t(width) * std::size_t(height) * 4);
    }

    int width() const { return w_; }
    int height() const { return h_; }
    // Pixel (x, y), y down; 4 floats: premultiplied r, g, b and alpha.
    float* at(int x, int y) {
        forgetSpans();
        return &px_[(std::size_t(y) * w_ + x) * 4];
    }
    const float* at(int x, int y) const { return &px_[(std::size_t(y) * w_ + x) * 4]; }
    std::vector<float>& pixels() {
        forgetSpans();
        return px_;
    }
    const std::vector<float>& pixels() const { return px_; }

    // The library's writers (the warp) keep a record of where they drew, so that a frame
    // rendered into a reused image clears only what the last one drew; every mutable access
    // above drops it. A pointer into the pixels kept from before a render must therefore not
    // be written through after it without a call of forgetSpans() (else the next render into
    // the image may leave those pixels as they are).
    // Drops the record: the next render into the image clears all of it.
    void forgetSpans() {
        // Stored only when set: at() runs on several threads at once, and a store on every
        // call would move the flag's cache line between their cores.
        if (known()) known_.store(false, std::memory_order_relaxed);
    }

  private:
    friend struct ImageSpanAccess;  // the library's writers (internal)
    bool known() const { return known_.load(std::memory_order_relaxed); }

    int w_ = 0, h_ = 0;
    std::vector<float> px_;
    std::vector<std::array<int, 2>> spans_;
    std::atomic<bool> known_{false};
};

// Composites the image over an opaque background colour: result alpha 1.
FSW_API Image overBackground(const Image& img, const std::array<float, 3>& background);

// Writes by extension: .png (8-bit RGBA), .exr (float RGBA), .tif/.tiff (16-bit RGBA),
// also .jpg/.ppm (8-bit RGB, over black unless composited before). Colour is un-premultiplied
// for the integer formats. Writes to a temporary file and renames, so no half-written file is
// left. Throws InputError for an unknown extension, Error for a failed write.
FSW_API void writeImage(const std::string& path, const Image& img);
// Reads an image back (any format OpenImageIO reads) as premultiplied RGBA float.
FSW_API Image readImage(const std::string& path);

// Image comparison metrics over all four channels.
struct FSW_API ImageDiff {
    double rmse = 0, maxError = 0, psnr = 0;  // psnr in dB for a peak of 1
};
FSW_API ImageDiff compareImages(const Image& a, const Image& b);

}  // namespace fsw
