// Image writing and reading through OpenImageIO, compositing and comparison metrics.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "fsw/error.hpp"
#include "fsw/image.hpp"
#include "support/temp_dir.hpp"

using namespace fsw;
namespace fs = std::filesystem;

namespace {

class ImageIOFiles : public test::TempDirTest {
  protected:
    ImageIOFiles() : TempDirTest("fsw_img_") {}
};

// A premultiplied gradient: colour ramps in x / y, alpha 1 in the top half and a ramp from
// 0.2 to 1 in the bottom half.
Image gradientImage(int w = 64, int h = 32) {
    Image img(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float a = y < h / 2 ? 1.0f : 0.2f + 0.8f * float(x) / float(w - 1);
            float* p = img.at(x, y);
            p[0] = a * float(x) / float(w - 1);
            p[1] = a * float(y) / float(h - 1);
            p[2] = a * 0.5f;
            p[3] = a;
        }
    return img;
}

// Max error over the opaque rows (top half), all four channels.
double maxErrorOpaque(const Image& a, const Image& b) {
    double m = 0;
    for (int y = 0; y < a.height() / 2; ++y)
        for (int x = 0; x < a.width(); ++x)
            for (int c = 0; c < 4; ++c)
                m = std::max(m, double(std::fabs(a.at(x, y)[c] - b.at(x, y)[c])));
    return m;
}

}  // namespace

TEST_F(ImageIOFiles, PngRoundTrip8Bit) {
    const Image img = gradientImage();
    const std::string p = path("g.png");
    writeImage(p, img);
    EXPECT_EQ(fileCount(), 1u);  // no temporary left behind
    const Image back = readImage(p);
    ASSERT_EQ(back.width(), img.width());
    ASSERT_EQ(back.height(), img.height());
    EXPECT_LE(maxErrorOpaque(img, back), 0.5 / 255 + 1e-6);
    // Translucent pixels: un-premultiplied 8-bit colour, premultiplied again on reading.
    const ImageDiff d = compareImages(img, back);
    EXPECT_LE(d.maxError, 1.0 / 255);
    EXPECT_GT(d.psnr, 50);
}

TEST_F(ImageIOFiles, TiffRoundTrip16Bit) {
    const Image img = gradientImage();
    const std::string p = path("g.tif");
    writeImage(p, img);
    const Image back = readImage(p);
    ASSERT_EQ(back.width(), img.width());
    EXPECT_LE(maxErrorOpaque(img, back), 0.5 / 65535 + 1e-6);
    EXPECT_LE(compareImages(img, back).maxError, 1.0 / 65535 + 1e-6);
    EXPECT_EQ(fileCount(), 1u);
}

TEST_F(ImageIOFiles, ExrRoundTripFloat) {
    Image img = gradientImage();
    img.at(3, 3)[0] = 0.123456789f;
    const std::string p = path("g.exr");
    writeImage(p, img);
    const Image back = readImage(p);
    ASSERT_EQ(back.width(), img.width());
    // Float EXR: exact; a half EXR would be within 2^-11 relative.
    EXPECT_LE(compareImages(img, back).maxError, 1e-7);
}

TEST_F(ImageIOFiles, JpegAndPpmAreRgbOverBlack) {
    Image img(8, 8);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) {
            float* q = img.at(x, y);
            q[0] = 0.25f;  // premultiplied: 0.5 colour at alpha 0.5
            q[1] = 0.5f;
            q[2] = 0.0f;
            q[3] = 0.5f;
        }
    writeImage(path("a.ppm"), img);
    const Image ppm = readImage(path("a.ppm"));
    EXPECT_NEAR(ppm.at(2, 2)[0], 0.25, 0.5 / 255 + 1e-6);
    EXPECT_NEAR(ppm.at(2, 2)[1], 0.5, 0.5 / 255 + 1e-6);
    EXPECT_FLOAT_EQ(ppm.at(2, 2)[3], 1.0f);
    writeImage(path("a.JPG"), img);
    const Image jpg = readImage(path("a.JPG"));
    EXPECT_NEAR(jpg.at(4, 4)[0], 0.25, 0.03);
    EXPECT_FLOAT_EQ(jpg.at(4, 4)[3], 1.0f);
}

TEST_F(ImageIOFiles, UnknownExtensionIsInputErrorAndWritesNothing) {
    const Image img = gradientImage(4, 4);
    EXPECT_THROW(writeImage(path("x.bmpx"), img), InputError);
    EXPECT_THROW(writeImage(path("noext"), img), InputError);
    EXPECT_EQ(fileCount(), 0u);
}

TEST_F(ImageIOFiles, MissingDirectoryIsErrorAndWritesNothing) {
    const Image img = gradientImage(4, 4);
    const std::string p = path("nodir/sub/x.png");
    try {
        writeImage(p, img);
        ADD_FAILURE() << "no Error thrown";
    } catch (const InputError&) {
        ADD_FAILURE() << "a failed write is not an input error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(p));
    EXPECT_EQ(fileCount(), 0u);
}

TEST_F(ImageIOFiles, ReadingAMissingFileThrows) {
    EXPECT_THROW(readImage(path("none.png")), Error);
}

TEST(ImageIO, OverBackground) {
    Image img(1, 2);
    img.at(0, 0)[0] = 0.2f;  // premultiplied red 0.2 at alpha 0.5
    img.at(0, 0)[3] = 0.5f;
    const Image o = overBackground(img, {0.0f, 1.0f, 0.5f});
    EXPECT_FLOAT_EQ(o.at(0, 0)[0], 0.2f);
    EXPECT_FLOAT_EQ(o.at(0, 0)[1], 0.5f);
    EXPECT_FLOAT_EQ(o.at(0, 0)[2], 0.25f);
    EXPECT_FLOAT_EQ(o.at(0, 0)[3], 1.0f);
    EXPECT_FLOAT_EQ(o.at(0, 1)[1], 1.0f);  // fully transparent: the background
    EXPECT_FLOAT_EQ(o.at(0, 1)[3], 1.0f);
}

TEST(ImageIO, CompareImages) {
    Image a(5, 3), b(5, 3);
    for (float& v : a.pixels()) v = 0.3f;
    for (float& v : b.pixels()) v = 0.4f;
    const ImageDiff d = compareImages(a, b);
    EXPECT_NEAR(d.rmse, 0.1, 1e-6);
    EXPECT_NEAR(d.maxError, 0.1, 1e-6);
    EXPECT_NEAR(d.psnr, 20.0, 1e-4);
    const ImageDiff same = compareImages(a, a);
    EXPECT_EQ(same.rmse, 0.0);
    EXPECT_TRUE(std::isinf(same.psnr));
    // One channel of one pixel off by 1: rmse = sqrt(1 / 60).
    Image c = a;
    c.at(2, 1)[1] = 1.3f;
    EXPECT_NEAR(compareImages(a, c).rmse, std::sqrt(1.0 / 60.0), 1e-6);
    EXPECT_NEAR(compareImages(a, c).maxError, 1.0, 1e-6);
    EXPECT_THROW(compareImages(a, Image(3, 5)), Error);
}
