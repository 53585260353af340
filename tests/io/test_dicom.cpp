// DICOM series (readDicom, GDCM): series written with GDCM from the generators read back
// equal (values, dims, spacing), in shuffled file order, tilted, rescaled, multi-frame and
// compressed; each refusal an InputError naming the files and the field.
#include <gdcmFragment.h>
#include <gdcmSequenceOfFragments.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "fsw/error.hpp"
#include "fsw/volume.hpp"
#include "fsw/volume_io.hpp"
#include "support/temp_dir.hpp"
#include "support/volume_stacks.hpp"

using namespace fsw;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

class DicomTest : public test::TempDirTest {
  protected:
    DicomTest() : TempDirTest("fsw_dicom_") {}

    // Writes every slice of `v` to its own file, slice z named by the shuffled `order`
    // (names sort differently from z). Returns the file names by z.
    std::vector<std::string> writeSeries(const Volume& v,
                                         const std::array<double, 6>& orientation = {1, 0, 0, 0, 1,
                                                                                     0},
                                         double slope = 1, double intercept = 0) {
        std::vector<std::string> names;
        const std::string uid = test::newUid();
        const int64_t n = v.dims()[2];
        for (int64_t z = 0; z < n; ++z) {
            const int64_t shuffled = (z * 7 + 3) % n;  // 7 is prime to the test sizes
            names.push_back(path("im" + std::to_string(1000 + shuffled) + ".dcm"));
            test::DicomImage d = test::dicomSlice(v, z, orientation, {-12.5, 40, 7}, uid);
            d.slope = slope;
            d.intercept = intercept;
            test::writeDicom(names.back(), d);
        }
        return names;
    }
};

void expectSameVolume(const Volume& expected, const Volume& actual) {
    ASSERT_EQ(actual.dims(), expected.dims());
    ASSERT_EQ(actual.type(), expected.type()) << scalarName(actual.type());
    for (int a = 0; a < 3; ++a)
        EXPECT_NEAR(actual.spacing()[a], expected.spacing()[a], 1e-7 * expected.spacing()[a])
            << "xyz"[a];
    ASSERT_EQ(actual.byteSize(), expected.byteSize());
    int64_t bad = 0;
    for (int64_t i = 0; i < expected.voxelCount(); ++i)
        if (actual.valueAt(i) != expected.valueAt(i) && bad++ < 5)
            ADD_FAILURE() << "voxel " << i << ": " << actual.valueAt(i) << " (expected "
                          << expected.valueAt(i) << ")";
    EXPECT_EQ(bad, 0);
}

using test::inputErrorOf;

}  // namespace

TEST_F(DicomTest, SeriesInShuffledFileOrderReadsBackEqual) {
    for (const ScalarType t : {ScalarType::UInt16, ScalarType::Int16, ScalarType::UInt8}) {
        SCOPED_TRACE(scalarName(t));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        const Volume v = test::quantizedMarschnerLobb(t, 16, {0.7, 0.9, 1.25});
        const std::vector<std::string> names = writeSeries(v);
        ASSERT_FALSE(HasFatalFailure());
        expectSameVolume(v, readDicom(dir_.string()));
        // One file of the series reads the whole series; so does readVolume on the folder.
        expectSameVolume(v, readDicom(names[5]));
        expectSameVolume(v, readVolume(dir_.string()));
        expectSameVolume(v, readVolume(names[0]));
    }
}

TEST_F(DicomTest, TiltedSeriesIsSortedAlongTheSliceNormal) {
    // Oblique slices: rows along x, columns along (0, 1, -1) / sqrt 2; the normal (row x
    // column) is (0, 1, 1) / sqrt 2: the positions move in y and z together.
    const Volume v = test::quantizedMarschnerLobb(ScalarType::UInt16, 12, {0.5, 0.5, 2});
    const double c = std::sqrt(0.5);
    writeSeries(v, {1, 0, 0, 0, c, -c});
    ASSERT_FALSE(HasFatalFailure());
    expectSameVolume(v, readDicom(dir_.string()));
}

TEST_F(DicomTest, RescaleSlopeAndInterceptGiveFloat32) {
    const Volume stored = test::quantizedMarschnerLobb(ScalarType::Int16, 16, {1, 1, 1});
    writeSeries(stored, {1, 0, 0, 0, 1, 0}, 0.25, -1024);
    ASSERT_FALSE(HasFatalFailure());
    Volume expected(stored.dims(), ScalarType::Float32, stored.spacing());
    for (int64_t i = 0; i < stored.voxelCount(); ++i)
        expected.setValueAt(i, stored.valueAt(i) * 0.25 - 1024);
    expectSameVolume(expected, readDicom(dir_.string()));
}

TEST_F(DicomTest, MultiFrameFileReadsBackEqual) {
    const Volume v = test::quantizedMarschnerLobb(ScalarType::UInt16, 16, {0.8, 0.6, 1.5});
    test::DicomImage d;
    d.columns = d.rows = d.frames = 16;
    d.samples = test::sliceBytes(v, 0, 16);
    d.spacing = {0.8, 0.6, 1.5};
    d.origin = {3, -4, 100};
    d.sopClass = "";  // GDCM's multi-frame class, with a position per frame
    test::writeDicom(path("multi.dcm"), d);
    ASSERT_FALSE(HasFatalFailure());
    expectSameVolume(v, readDicom(path("multi.dcm")));
    expectSameVolume(v, readVolume(dir_.string()));
    // Rescaled: float32.
    d.slope = 2;
    d.intercept = -5;
    test::writeDicom(path("multi.dcm"), d);
    Volume expected(v.dims(), ScalarType::Float32, v.spacing());
    for (int64_t i = 0; i < v.voxelCount(); ++i) expected.setValueAt(i, v.valueAt(i) * 2 - 5);
    expectSameVolume(expected, readDicom(path("multi.dcm")));
}

TEST_F(DicomTest, CompressedTransferSyntaxesReadBackEqual) {
    const Volume v = test::quantizedMarschnerLobb(ScalarType::UInt16, 8, {1, 1, 2});
    for (const auto ts :
         {gdcm::TransferSyntax::RLELossless, gdcm::TransferSyntax::JPEGLosslessProcess14_1,
          gdcm::TransferSyntax::JPEGLSLossless, gdcm::TransferSyntax::JPEG2000Lossless,
          gdcm::TransferSyntax::ImplicitVRLittleEndian,
          gdcm::TransferSyntax::ExplicitVRBigEndian}) {
        SCOPED_TRACE(gdcm::TransferSyntax::GetTSString(ts));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        const std::string uid = test::newUid();
        for (int64_t z = 0; z < 8; ++z) {
            test::DicomImage d = test::dicomSlice(v, z, {1, 0, 0, 0, 1, 0}, {0, 0, 0}, uid);
            d.syntax = ts;
            test::writeDicom(path("s" + std::to_string(z) + ".dcm"), d);
        }
        ASSERT_FALSE(HasFatalFailure());
        expectSameVolume(v, readDicom(dir_.string()));
    }
}

TEST_F(DicomTest, FileWithTheMagicButNoExtensionIsReadAsDicom) {
    const Volume v = test::quantizedMarschnerLobb(ScalarType::UInt16, 8, {1, 1, 1});
    const std::string uid = test::newUid();
    for (int64_t z = 0; z < 8; ++z)
        test::writeDicom(path("IM" + std::to_string(z)),
                         test::dicomSlice(v, z, {1, 0, 0, 0, 1, 0}, {0, 0, 0}, uid));
    ASSERT_FALSE(HasFatalFailure());
    write("README.txt", "not an image\n");
    expectSameVolume(v, readVolume(path("IM3")));
    expectSameVolume(v, readVolume(dir_.string()));
}

TEST_F(DicomTest, TwoSeriesInAFolderAreRefusedUnlessAFileChoosesOne) {
    const Volume a = test::quantizedMarschnerLobb(ScalarType::UInt16, 8, {1, 1, 1});
    const Volume b = test::quantizedMarschnerLobb(ScalarType::UInt16, 6, {1, 1, 1});
    const std::string ua = test::newUid(), ub = test::newUid();
    for (int64_t z = 0; z < 8; ++z)
        test::writeDicom(path("a" + std::to_string(z) + ".dcm"),
                         test::dicomSlice(a, z, {1, 0, 0, 0, 1, 0}, {0, 0, 0}, ua));
    for (int64_t z = 0; z < 6; ++z)
        test::writeDicom(path("b" + std::to_string(z) + ".dcm"),
                         test::dicomSlice(b, z, {1, 0, 0, 0, 1, 0}, {0, 0, 0}, ub));
    ASSERT_FALSE(HasFatalFailure());
    const std::string m = inputErrorOf([&] { readDicom(dir_.string()); });
    EXPECT_THAT(m, HasSubstr("2 DICOM series"));
    EXPECT_THAT(m, HasSubstr(ua));
    EXPECT_THAT(m, HasSubstr(ub));
    expectSameVolume(a, readDicom(path("a2.dcm")));
    expectSameVolume(b, readDicom(path("b4.dcm")));
}

TEST_F(DicomTest, MixedSizesAreRefusedNamingTheFiles) {
    const Volume a = test::quantizedMarschnerLobb(ScalarType::UInt16, 8, {1, 1, 1});
    const Volume b = test::quantizedMarschnerLobb(ScalarType::UInt16, 6, {1, 1, 1});
    const std::string uid = test::newUid();
    for (int64_t z = 0; z < 4; ++z)
        test::writeDicom(path("a" + std::to_string(z) + ".dcm"),
                         test::dicomSlice(a, z, {1, 0, 0, 0, 1, 0}, {0, 0, 0}, uid));
    test::writeDicom(path("a4.dcm"), test::dicomSlice(b, 4, {1, 0, 0, 0, 1, 0}, {0, 0, 0}, uid));
    ASSERT_FALSE(HasFatalFailure());
    const std::string m = inputErrorOf([&] { readDicom(dir_.string()); });
    EXPECT_THAT(m, HasSubstr("mixed image sizes"));
    EXPECT_THAT(m, HasSubstr("a0.dcm is 8x8"));
    EXPECT_THAT(m, HasSubstr("a4.dcm is 6x6"));
}

TEST_F(DicomTest, MissingAndDuplicatedPositionsAreRefusedNamingTheFiles) {
    const Volume v = test::quantizedMarschnerLobb(ScalarType::UInt16, 8, {1, 1, 1});
    const std::vector<std::string> names = writeSeries(v);
    ASSERT_FALSE(HasFatalFailure());
    // Slice 3 at slice 4's position.
    test::editDicom(names[3], [](gdcm::File& f) {
        test::insertText(f.GetDataSet(), gdcm::Tag(0x0020, 0x0032), "-12.5\\40\\11", gdcm::VR::DS);
    });
    std::string m = inputErrorOf([&] { readDicom(dir_.string()); });
    EXPECT_THAT(m, HasSubstr("duplicated slice position"));
    EXPECT_THAT(m, HasSubstr(fs::path(names[3]).filename().string()));
    EXPECT_THAT(m, HasSubstr(fs::path(names[4]).filename().string()));
    EXPECT_THAT(m, HasSubstr("-12.5\\40\\11"));
    // Slice 3 without a position.
    test::editDicom(names[3],
                    [](gdcm::File& f) { f.GetDataSet().Remove(gdcm::Tag(0x0020, 0x0032)); });
    m = inputErrorOf([&] { readDicom(dir_.string()); });
    EXPECT_THAT(m, HasSubstr(names[3] + " has no ImagePositionPatient (0020,0032)"));
}

TEST_F(DicomTest, UnevenSpacingIsRefusedWithBothSpacingsAndTheFiles) {
    const Volume v = test::quantizedMarschnerLobb(ScalarType::UInt16, 8, {1, 1, 1});
    const std::vector<std::string> names = writeSeries(v);
    ASSERT_FALSE(HasFatalFailure());
    fs::remove(names[5]);  // a missing slice: 1 mm, then 2 mm between slices 4 and 6
    const std::string m = inputErrorOf([&] { readDicom(dir_.string()); });
    EXPECT_THAT(m, HasSubstr("uneven slice spacing: 1 between"));
    EXPECT_THAT(m, HasSubstr(", 2 between " + names[4] + " and " + names[6]));
    EXPECT_THAT(m, HasSubstr("0.001"));
    // Within the tolerance: read, the spacing the mean step.
    writeSeries(v);
    test::editDicom(names[5], [](gdcm::File& f) {
        test::insertText(f.GetDataSet(), gdcm::Tag(0x0020, 0x0032), "-12.5\\40\\12.0004",
                         gdcm::VR::DS);
    });
    EXPECT_NEAR(readDicom(dir_.string()).spacing()[2], 1.0, 1e-9);
}

TEST_F(DicomTest, ColourAndUnsupportedBitsAreRefused) {
    test::DicomImage rgb;
    rgb.columns = rgb.rows = 4;
    rgb.format = gdcm::PixelFormat(3, 8, 8, 7, 0);
    rgb.photometric = gdcm::PhotometricInterpretation::RGB;
    rgb.samples.assign(4 * 4 * 3, 7);
    rgb.sopClass = "1.2.840.10008.5.1.4.1.1.7";  // secondary capture
    test::writeDicom(path("rgb.dcm"), rgb);
    ASSERT_FALSE(HasFatalFailure());
    std::string m = inputErrorOf([&] { readDicom(path("rgb.dcm")); });
    EXPECT_THAT(m, HasSubstr("rgb.dcm: unsupported PhotometricInterpretation RGB with "));
    EXPECT_THAT(m, HasSubstr("expected MONOCHROME1 or MONOCHROME2"));
    fs::remove(path("rgb.dcm"));

    test::DicomImage wide;
    wide.columns = wide.rows = 4;
    wide.format = gdcm::PixelFormat::UINT32;
    wide.samples.assign(4 * 4 * 4, 1);
    wide.sopClass = "1.2.840.10008.5.1.4.1.1.7";
    test::writeDicom(path("wide.dcm"), wide);
    ASSERT_FALSE(HasFatalFailure());
    m = inputErrorOf([&] { readVolume(dir_.string()); });
    EXPECT_THAT(m, HasSubstr("wide.dcm: unsupported pixel format: BitsAllocated 32"));
}

TEST_F(DicomTest, TruncatedPixelDataIsRefusedBeforeAllocating) {
    test::DicomImage d = test::squareUint16Image(64);
    test::writeDicom(path("cut.dcm"), d);
    ASSERT_FALSE(HasFatalFailure());
    fs::resize_file(path("cut.dcm"), fs::file_size(path("cut.dcm")) - 1000);
    const std::string m = inputErrorOf([&] { readVolume(path("cut.dcm")); });
    EXPECT_THAT(m, HasSubstr("cut.dcm: truncated pixel data: 64x64x1 samples of 16 bits need "
                             "8192 bytes"));
}

// Found by the dicom fuzz harness
// (tests/fuzz/regressions/dicom/truncated-pixel-data-read-as-zeros): a file cut by fewer bytes than
// its header holds was as long as its pixel data, and GDCM reads the missing samples as zeros. The
// samples are counted from the PixelData element's value on.
TEST_F(DicomTest, PixelDataCutByLessThanTheHeaderIsRefusedNotReadAsZeros) {
    test::DicomImage d = test::squareUint16Image(64);
    test::writeDicom(path("cut.dcm"), d);
    ASSERT_FALSE(HasFatalFailure());
    const auto size = fs::file_size(path("cut.dcm"));
    ASSERT_GT(size, 8192u + 100);
    fs::resize_file(path("cut.dcm"), size - 100);
    ASSERT_GE(fs::file_size(path("cut.dcm")), 8192u);  // the old check: the file's size
    const std::string m = inputErrorOf([&] { readVolume(path("cut.dcm")); });
    EXPECT_THAT(m, HasSubstr("cut.dcm: truncated pixel data: 64x64x1 samples of 16 bits need "
                             "8192 bytes, the file has only 8092 after its PixelData"));
}

// Found by the dicom fuzz harness (tests/fuzz/regressions/dicom/crash-gdcm-assert-*): files on
// which GDCM (Debian's build keeps its assertions) aborted the process, in fsw's header pass or
// in its own image reader. fsw checks them before GDCM parses them: each is an InputError.
TEST_F(DicomTest, FilesGdcmWouldAbortOnAreRefusedBeforeGdcmReadsThem) {
    const auto write = [&](const std::string& name,
                           const std::function<void(gdcm::DataSet&)>& edit) {
        test::DicomImage d = test::squareUint16Image(4);
        test::writeDicom(path(name), d);
        if (edit) test::editDicom(path(name), [&](gdcm::File& f) { edit(f.GetDataSet()); });
        return path(name);
    };
    const auto us = [](gdcm::DataSet& ds, uint16_t element, const char* vr, uint16_t value) {
        gdcm::DataElement de(gdcm::Tag(0x0028, element));
        de.SetByteValue(reinterpret_cast<const char*>(&value), 2);
        de.SetVR(gdcm::VR::GetVRType(vr));
        ds.Replace(de);
    };
    // BitsStored (0028,0101) of VR AS: gdcm::Attribute asserts its VR is US.
    std::string f = write("vr.dcm", [&](gdcm::DataSet& ds) { us(ds, 0x0101, "AS", 12); });
    ASSERT_FALSE(HasFatalFailure());
    std::string m = inputErrorOf([&] { readDicom(f); });
    EXPECT_THAT(m, HasSubstr("vr.dcm: malformed DICOM file: element (0028,0101) of VR AS "
                             "(expected US)"));
    // A photometric interpretation GDCM does not know: gdcm::ImageHelper asserts.
    f = write("pi.dcm", [](gdcm::DataSet& ds) {
        test::insertText(ds, gdcm::Tag(0x0028, 0x0004), "MONOHCROME2", gdcm::VR::CS);
    });
    ASSERT_FALSE(HasFatalFailure());
    m = inputErrorOf([&] { readDicom(f); });
    EXPECT_THAT(m, HasSubstr("pi.dcm: unsupported PhotometricInterpretation MONOHCROME2 with "
                             "SamplesPerPixel 1"));
    // BitsAllocated 0: GDCM's pixel format asserts on its BitsStored.
    f = write("bits.dcm", [&](gdcm::DataSet& ds) { us(ds, 0x0100, "US", 0); });
    ASSERT_FALSE(HasFatalFailure());
    m = inputErrorOf([&] { readDicom(f); });
    EXPECT_THAT(m, HasSubstr("bits.dcm: unsupported pixel format: BitsAllocated 0"));
    // SamplesPerPixel 2: GDCM's pixel format asserts it is 1, 3 or 4.
    f = write("spp.dcm", [&](gdcm::DataSet& ds) { us(ds, 0x0002, "US", 2); });
    ASSERT_FALSE(HasFatalFailure());
    m = inputErrorOf([&] { readDicom(f); });
    EXPECT_THAT(m, HasSubstr("spp.dcm: unsupported PhotometricInterpretation MONOCHROME2 with "
                             "SamplesPerPixel 2"));
    // A RecognitionCode (0008,0010) that does not name ACR-NEMA: gdcm::PixmapReader asserts.
    f = write("acr.dcm", [](gdcm::DataSet& ds) {
        test::insertText(ds, gdcm::Tag(0x0008, 0x0010), "1.2.3.4", gdcm::VR::UI);
    });
    ASSERT_FALSE(HasFatalFailure());
    m = inputErrorOf([&] { readDicom(f); });
    EXPECT_THAT(m, HasSubstr("acr.dcm: malformed DICOM file: RecognitionCode (0008,0010)"));
    // Cut short inside the data set's first elements: GDCM's fallback reader asserts on the
    // stream it could not read.
    f = write("cut.dcm", nullptr);
    ASSERT_FALSE(HasFatalFailure());
    fs::resize_file(f, 300);
    m = inputErrorOf([&] { readDicom(f); });
    EXPECT_THAT(m, HasSubstr("cut.dcm: malformed DICOM file: "));
    // RescaleIntercept without RescaleSlope: gdcm::ImageHelper asserts on the slope of 0.
    f = write("icpt.dcm", [](gdcm::DataSet& ds) {
        test::insertText(ds, gdcm::Tag(0x0028, 0x1052), "-100", gdcm::VR::DS);
        ds.Remove(gdcm::Tag(0x0028, 0x1053));
    });
    ASSERT_FALSE(HasFatalFailure());
    for (const auto& e : fs::directory_iterator(dir_))  // a file is read with its folder
        if (e.path().filename() != "icpt.dcm") fs::remove(e.path());
    m = inputErrorOf([&] { readDicom(f); });
    EXPECT_THAT(m, HasSubstr("icpt.dcm: RescaleIntercept (0028,1052) without RescaleSlope"));
    // Not a DICOM file at all, named .dcm.
    { std::ofstream(path("text.dcm")) << "just some text, no preamble and no DICM magic"; }
    m = inputErrorOf([&] { readDicom(path("text.dcm")); });
    EXPECT_THAT(m, HasSubstr("text.dcm: not a DICOM file"));
}

// Found by the dicom fuzz harness (tests/fuzz/regressions/dicom/oom-pixel-data-length-past-the-
// end): PixelData declaring far more bytes than the file holds, the samples the image needs all
// there: GDCM allocated the declared length (2.6 GiB) while reading the pixels.
TEST_F(DicomTest, PixelDataDeclaringMoreBytesThanTheFileHoldsIsRefusedBeforeGdcmAllocates) {
    test::DicomImage d = test::squareUint16Image(4);
    test::writeDicom(path("long.dcm"), d);
    ASSERT_FALSE(HasFatalFailure());
    std::string bytes;
    {
        std::ifstream in(path("long.dcm"), std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    const std::string pixelData("\xe0\x7f\x10\x00OW\0\0", 8);
    const std::size_t at = bytes.rfind(pixelData);
    ASSERT_NE(at, std::string::npos);
    const uint32_t length = 0xA0000000u;
    std::memcpy(&bytes[at + 8], &length, 4);
    { std::ofstream(path("long.dcm"), std::ios::binary) << bytes; }
    const std::string m = inputErrorOf([&] { readDicom(path("long.dcm")); });
    EXPECT_THAT(m, HasSubstr("long.dcm: truncated pixel data: PixelData (7FE0,0010) declares "
                             "2684354560 bytes, the file has only 32 after its header"));
}

// Found by the dicom fuzz harness (tests/fuzz/regressions/dicom/crash-gdcm-rle-division-by-
// zero): an RLE frame header GDCM's RLE codec divided by zero on (SIGFPE). The headers are
// checked first: 1 to 15 segments at valid offsets, one per byte of a sample.
TEST_F(DicomTest, RleFrameHeadersAreCheckedBeforeGdcmDecodesThem) {
    test::DicomImage d = test::squareUint16Image(4);
    d.syntax = gdcm::TransferSyntax::RLELossless;
    test::writeDicom(path("rle.dcm"), d);
    ASSERT_FALSE(HasFatalFailure());
    std::string bytes;
    {
        std::ifstream in(path("rle.dcm"), std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    // The frame's header: the segment count (2: 16-bit samples), then offset 64.
    const std::string header("\x02\0\0\0\x40\0\0\0", 8);
    const std::size_t at = bytes.rfind(header);
    ASSERT_NE(at, std::string::npos);
    for (const uint32_t segments : {0u, 16u, 1u}) {
        std::string edited = bytes;
        std::memcpy(&edited[at], &segments, 4);
        { std::ofstream(path("rle.dcm"), std::ios::binary) << edited; }
        const std::string m = inputErrorOf([&] { readDicom(path("rle.dcm")); });
        EXPECT_THAT(m, HasSubstr("rle.dcm: ")) << segments;
        EXPECT_THAT(m, HasSubstr(segments == 1 ? "RLE pixel data of 1 fragments (segments 1"
                                               : "an RLE frame header whose segment count"))
            << segments;
    }
}

TEST_F(DicomTest, PixelDataGdcmCannotDecodeIsRefusedNamingTheSyntax) {
    test::DicomImage d = test::squareUint16Image(4);
    test::writeDicom(path("mpeg.dcm"), d);
    ASSERT_FALSE(HasFatalFailure());
    // The same file declared MPEG-2 (no GDCM codec), its pixel data one encapsulated fragment.
    test::editDicom(path("mpeg.dcm"), [](gdcm::File& f) {
        f.GetHeader().SetDataSetTransferSyntax(gdcm::TransferSyntax::MPEG2MainProfile);
        gdcm::SmartPointer<gdcm::SequenceOfFragments> sq = new gdcm::SequenceOfFragments;
        gdcm::Fragment frag;
        const std::string junk(64, 'x');
        frag.SetByteValue(junk.data(), uint32_t(junk.size()));
        sq->AddFragment(frag);
        gdcm::DataElement px(gdcm::Tag(0x7fe0, 0x0010));
        px.SetVR(gdcm::VR::OB);
        px.SetValue(*sq);
        f.GetDataSet().Replace(px);
    });
    const std::string m = inputErrorOf([&] { readDicom(path("mpeg.dcm")); });
    EXPECT_THAT(m, HasSubstr("mpeg.dcm: GDCM "));
    EXPECT_THAT(m, HasSubstr("MPEG2"));
}

TEST_F(DicomTest, FolderWithDicomAndTiffOrNeitherIsRefusedSayingWhatItHolds) {
    const Volume v = test::quantizedMarschnerLobb(ScalarType::UInt16, 4, {1, 1, 1});
    writeSeries(v);
    test::writeTiffStack(path("stack.tif"), v);
    ASSERT_FALSE(HasFatalFailure());
    std::string m = inputErrorOf([&] { readVolume(dir_.string()); });
    EXPECT_THAT(m, HasSubstr("both DICOM files (4, e.g. "));
    EXPECT_THAT(m, HasSubstr("TIFF files (1, e.g. stack.tif)"));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    write("notes.txt", "x");
    m = inputErrorOf([&] { readVolume(dir_.string()); });
    EXPECT_THAT(m, HasSubstr(dir_.string() + ": a directory holding no DICOM"));
    EXPECT_THAT(m, HasSubstr("1 other file, e.g. notes.txt"));
}
