// The frames sent to the page decode back to the image: PNG exactly, JPEG within a bound.
#include <gtest/gtest.h>
#include <png.h>
#include <turbojpeg.h>

#include <cmath>
#include <vector>

#include "encode.hpp"

namespace fsw::viewer {
namespace {

// A smooth premultiplied test image with a transparent corner.
Image testImage(int w, int h) {
    Image img(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            float* p = img.at(x, y);
            const float a = (x + y < 20) ? 0.f : 1.f;
            p[0] = a * float(x) / float(w - 1);
            p[1] = a * float(y) / float(h - 1);
            p[2] = a * 0.5f * (1 + std::sin(float(x + y) * 0.05f));
            p[3] = a;
        }
    return img;
}

TEST(ViewerEncode, Rgb8IsTheColourOverBlackRounded) {
    Image img(2, 1);
    float* p = img.at(0, 0);
    p[0] = 1.5f, p[1] = -0.2f, p[2] = 0.5f, p[3] = 1.f;
    img.at(1, 0)[0] = 0.25f;  // premultiplied, alpha 0.5
    img.at(1, 0)[3] = 0.5f;
    std::vector<uint8_t> rgb;
    toRgb8(img, rgb);
    EXPECT_EQ(rgb, (std::vector<uint8_t>{255, 0, 128, 64, 0, 0}));
}

TEST(ViewerEncode, PngDecodesToTheSameBytes) {
    const Image img = testImage(67, 45);
    std::vector<uint8_t> file, rgb;
    FrameEncoder encoder;
    encoder.png(img, file);
    toRgb8(img, rgb);
    png_image decoded{};
    decoded.version = PNG_IMAGE_VERSION;
    ASSERT_TRUE(png_image_begin_read_from_memory(&decoded, file.data(), file.size()));
    EXPECT_EQ(decoded.width, 67u);
    EXPECT_EQ(decoded.height, 45u);
    decoded.format = PNG_FORMAT_RGB;
    std::vector<uint8_t> back(PNG_IMAGE_SIZE(decoded));
    ASSERT_TRUE(png_image_finish_read(&decoded, nullptr, back.data(), 0, nullptr));
    EXPECT_EQ(back, rgb);
}

TEST(ViewerEncode, JpegDecodesWithinAFewLevels) {
    const Image img = testImage(128, 96);
    std::vector<uint8_t> file, rgb;
    FrameEncoder encoder;
    encoder.jpeg(img, 85, file);
    encoder.jpeg(img, 85, file);  // appends: two files, the first one checked
    toRgb8(img, rgb);
    tjhandle d = tjInitDecompress();
    int w = 0, h = 0, sub = 0, space = 0;
    ASSERT_EQ(tjDecompressHeader3(d, file.data(), file.size() / 2, &w, &h, &sub, &space), 0);
    EXPECT_EQ(w, 128);
    EXPECT_EQ(h, 96);
    std::vector<uint8_t> back(std::size_t(w * h * 3));
    ASSERT_EQ(tjDecompress2(d, file.data(), file.size() / 2, back.data(), w, 0, h, TJPF_RGB, 0), 0);
    tjDestroy(d);
    double sum = 0;
    for (std::size_t i = 0; i < back.size(); ++i) sum += std::abs(int(back[i]) - int(rgb[i]));
    // Quality 85, 4:2:0 on a smooth image: measured 0.9 levels mean; bound 3.
    EXPECT_LT(sum / double(back.size()), 3.0);
}

}  // namespace
}  // namespace fsw::viewer
