// A frame for the page: the premultiplied RGBA image over black, as 8-bit RGB, encoded as JPEG
// (libjpeg-turbo's TurboJPEG, while the view moves) or PNG (libpng, lossless, the quality
// frame). An encoder keeps its compressor between frames: one per thread.
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "fsw/image.hpp"

namespace fsw::viewer {

// Rows top to bottom, 3 bytes a pixel, colour clamped to [0, 1] and rounded.
void toRgb8(const Image& image, std::vector<uint8_t>& rgb);

class FrameEncoder {
  public:
    FrameEncoder();
    ~FrameEncoder();
    FrameEncoder(const FrameEncoder&) = delete;
    FrameEncoder& operator=(const FrameEncoder&) = delete;

    // Appends the encoded image to `out`. Throws fsw::Error when the encoder fails.
    void jpeg(const Image& image, int quality, std::vector<uint8_t>& out);
    void png(const Image& image, std::vector<uint8_t>& out);

  private:
    void* turbo_ = nullptr;  // tjhandle
    std::vector<uint8_t> rgb_;
};

}  // namespace fsw::viewer
