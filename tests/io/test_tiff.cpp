// TIFF stacks (readTiffStack, OpenImageIO): multi-page TIFFs and folders of single-page TIFFs
// written with OpenImageIO read back equal; multichannel, mismatched and unsupported pages
// refused naming the page or file.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "fsw/error.hpp"
#include "fsw/image.hpp"
#include "fsw/volume.hpp"
#include "fsw/volume_io.hpp"
#include "support/temp_dir.hpp"
#include "support/volume_stacks.hpp"

using namespace fsw;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

class TiffStackTest : public test::TempDirTest {
  protected:
    TiffStackTest() : TempDirTest("fsw_tiff_") {}
};

void expectSameVolume(const Volume& expected, const Volume& actual) {
    ASSERT_EQ(actual.dims(), expected.dims());
    ASSERT_EQ(actual.type(), expected.type()) << scalarName(actual.type());
    EXPECT_EQ(actual.spacing(), (Vec3d{1, 1, 1}));
    ASSERT_EQ(actual.byteSize(), expected.byteSize());
    EXPECT_EQ(std::memcmp(actual.bytes(), expected.bytes(), expected.byteSize()), 0);
}

using test::inputErrorOf;

Volume floatMarschnerLobb(int n) {
    Volume v = MarschnerLobbField::standard(n).sample();
    v.setSpacing({1, 1, 1});
    return v;
}

}  // namespace

TEST_F(TiffStackTest, MultiPageTiffReadsBackEqual) {
    for (const ScalarType t :
         {ScalarType::UInt8, ScalarType::UInt16, ScalarType::Int16, ScalarType::Float32}) {
        SCOPED_TRACE(scalarName(t));
        const Volume v =
            t == ScalarType::Float32 ? floatMarschnerLobb(16) : test::quantizedMarschnerLobb(t, 16);
        const std::string p = path(std::string("stack_") + scalarName(t) + ".tiff");
        test::writeTiffStack(p, v);
        ASSERT_FALSE(HasFatalFailure());
        expectSameVolume(v, readTiffStack(p));
        expectSameVolume(v, readVolume(p));
    }
}

TEST_F(TiffStackTest, FolderOfPagesReadsInNaturalNameOrder) {
    // 12 slices named slice1.tif ... slice12.tif: by characters slice10 would come second.
    const Volume v = test::quantizedMarschnerLobb(ScalarType::UInt16, 12);
    for (int64_t z = 0; z < 12; ++z)
        test::writeTiff(path("slice" + std::to_string(z + 1) + ".tif"), {test::tiffSlice(v, z)});
    ASSERT_FALSE(HasFatalFailure());
    write("notes.txt", "ignored\n");
    expectSameVolume(v, readTiffStack(dir_.string()));
    expectSameVolume(v, readVolume(dir_.string()));
    // Zero-padded names sort the same way.
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    for (int64_t z = 0; z < 12; ++z)
        test::writeTiff(
            path("img_" + std::string(z + 1 < 10 ? "00" : "0") + std::to_string(z + 1) + ".TIF"),
            {test::tiffSlice(v, z)});
    expectSameVolume(v, readVolume(dir_.string()));
}

TEST_F(TiffStackTest, MultichannelPagesAreRefusedNamingTheChannelCount) {
    test::TiffPage rgb;
    rgb.width = rgb.height = 4;
    rgb.channels = 3;
    rgb.type = OIIO::TypeDesc::UINT8;
    rgb.samples.assign(4 * 4 * 3, 9);
    test::writeTiff(path("rgb.tif"), {rgb});
    ASSERT_FALSE(HasFatalFailure());
    const std::string m = inputErrorOf([&] { readVolume(path("rgb.tif")); });
    EXPECT_THAT(m, HasSubstr("rgb.tif: 3 channels (expected 1"));
}

TEST_F(TiffStackTest, MismatchedPagesAreRefusedNamingThePage) {
    const Volume a = test::quantizedMarschnerLobb(ScalarType::UInt16, 8);
    const Volume b = test::quantizedMarschnerLobb(ScalarType::UInt16, 6);
    test::writeTiff(path("sizes.tif"),
                    {test::tiffSlice(a, 0), test::tiffSlice(a, 1), test::tiffSlice(b, 2)});
    ASSERT_FALSE(HasFatalFailure());
    std::string m = inputErrorOf([&] { readTiffStack(path("sizes.tif")); });
    EXPECT_THAT(m, HasSubstr("sizes.tif page 3: page size 6x6 differs from"));
    EXPECT_THAT(m, HasSubstr("sizes.tif page 1 (8x8"));

    // A folder: a float page among uint16 pages.
    const fs::path folder = dir_ / "folder";
    fs::create_directories(folder);
    const Volume f = floatMarschnerLobb(8);
    for (int64_t z = 0; z < 4; ++z)
        test::writeTiff((folder / ("p" + std::to_string(z) + ".tif")).string(),
                        {z == 2 ? test::tiffSlice(f, z) : test::tiffSlice(a, z)});
    m = inputErrorOf([&] { readVolume(folder.string()); });
    EXPECT_THAT(m, HasSubstr("p2.tif: sample type float differs from"));
    EXPECT_THAT(m, HasSubstr("p0.tif (uint16"));

    // A multi-page file among single pages.
    test::writeTiff((folder / "p2.tif").string(), {test::tiffSlice(a, 2), test::tiffSlice(a, 3)});
    m = inputErrorOf([&] { readVolume(folder.string()); });
    EXPECT_THAT(m, HasSubstr("p2.tif: 2 pages (expected single-page TIFFs in a folder"));
}

TEST_F(TiffStackTest, UnsupportedSampleTypesAreRefused) {
    test::TiffPage p;
    p.width = p.height = 4;
    p.type = OIIO::TypeDesc::UINT32;
    p.samples.assign(4 * 4 * 4, 1);
    test::writeTiff(path("u32.tif"), {p});
    ASSERT_FALSE(HasFatalFailure());
    const std::string m = inputErrorOf([&] { readTiffStack(path("u32.tif")); });
    EXPECT_THAT(m, HasSubstr("u32.tif: unsupported sample type uint of 32 bits"));
    EXPECT_THAT(m, HasSubstr("expected uint8, uint16, int16 or float32"));
}

// Found with the tiff fuzz harness: OpenImageIO's ImageInput::open tries every format it has on
// a file its TIFF reader refuses, so a .tif holding a PNG (or a JPEG, an OpenEXR, ...) was read
// as that format (this PNG: refused for its 4 channels, not for being no TIFF), and fuzzed
// TIFFs reached every other reader (at some 50 inputs a second).
// Only a file with a TIFF header is opened, by OpenImageIO's TIFF reader only.
TEST_F(TiffStackTest, OtherFormatsNamedTifAreRefusedNotReadByAnotherReader) {
    const std::string png = path("page.png");
    writeImage(png, Image(4, 4));
    fs::rename(png, path("page.tif"));
    std::string m = inputErrorOf([&] { readTiffStack(path("page.tif")); });
    EXPECT_THAT(m, HasSubstr("page.tif: not a TIFF file (expected the header"));
    { std::ofstream(path("text.tif")) << "II"; }
    m = inputErrorOf([&] { readTiffStack(path("text.tif")); });
    EXPECT_THAT(m, HasSubstr("text.tif: not a TIFF file"));
    // A TIFF header the TIFF reader cannot read further.
    {
        std::ofstream(path("header.tif"), std::ios::binary)
            << std::string("II*\0\xff\xff\xff\x7f", 8);
    }
    m = inputErrorOf([&] { readTiffStack(path("header.tif")); });
    EXPECT_THAT(m, HasSubstr("header.tif: not a readable TIFF file ("));
}

// Found by the tiff fuzz harness (tests/fuzz/regressions/tiff/oom-huge-pages-in-a-small-file): a
// TIFF of a few hundred bytes declaring pages of 8 GiB in all, allocated before reading them.
TEST_F(TiffStackTest, PagesMoreThanTheFileCanHoldAreRefusedBeforeAllocating) {
    const std::string input = std::string(FSW_KERNELS_DIR) +
                              "/../tests/fuzz/regressions/tiff/oom-huge-pages-in-a-small-file";
    ASSERT_TRUE(fs::exists(input)) << input;
    fs::copy_file(input, path("huge.tif"));
    const std::string m = inputErrorOf([&] { readTiffStack(path("huge.tif")); });
    EXPECT_THAT(m, HasSubstr("huge.tif: "));
    EXPECT_THAT(m, HasSubstr("bytes of the file"));
}
