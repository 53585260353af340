// RGBA float images (premultiplied alpha) and writing them with OpenImageIO.
#pragma once
#include <array>
#include <string>
#include <vector>

namespace fsw {

class Image {
  public:
    Image() = default;
    Image(int width, int height)
        : w_(width), h_(height), px_(std::size_t(width) * height * 4, 0.f) {}

    // Makes the image width x height and all zero (transparent black), reusing its memory
    // where it has room: for frames whose size changes a little, no allocation, no page faults.
    void reset(int width, int height) {
        w_ = width;
        h_ = height;
        px_.assign(std::size_t(width) * std::size_t(height) * 4, 0.f);
    }

    // Makes the image width x height without clearing it (for a caller that writes every
    // pixel itself, e.g. row by row on its threads); memory reused as by reset.
    void resize(int width, int height) {
        w_ = width;
        h_ = height;
        px_.resize(std::size_t(width) * std::size_t(height) * 4);
    }

    int width() const { return w_; }
    int height() const { return h_; }
    // Pixel (x, y), y down; 4 floats: premultiplied r, g, b and alpha.
    float* at(int x, int y) { return &px_[(std::size_t(y) * w_ + x) * 4]; }
    const float* at(int x, int y) const { return &px_[(std::size_t(y) * w_ + x) * 4]; }
    std::vector<float>& pixels() { return px_; }
    const std::vector<float>& pixels() const { return px_; }

  private:
    int w_ = 0, h_ = 0;
    std::vector<float> px_;
};

// Composites the image over an opaque background colour: result alpha 1.
Image overBackground(const Image& img, const std::array<float, 3>& background);

// Writes by extension: .png (8-bit RGBA), .exr (float RGBA), .tif/.tiff (16-bit RGBA),
// also .jpg/.ppm (8-bit RGB, over black unless composited before). Colour is un-premultiplied
// for the integer formats. Writes to a temporary file and renames, so no half-written file is
// left. Throws InputError for an unknown extension, Error for a failed write.
void writeImage(const std::string& path, const Image& img);
// Reads an image back (any format OpenImageIO reads) as premultiplied RGBA float.
Image readImage(const std::string& path);

// Image comparison metrics over all four channels.
struct ImageDiff {
    double rmse = 0, maxError = 0, psnr = 0;  // psnr in dB for a peak of 1
};
ImageDiff compareImages(const Image& a, const Image& b);

}  // namespace fsw
