// Volume readers and writers: raw, NRRD, NIfTI-1, MetaImage, VolPack .den; round trips,
// bad input (each an InputError naming the file and the problem) and real data sets.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nifti/nifti1.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "fsw/error.hpp"
#include "fsw/volume.hpp"
#include "fsw/volume_io.hpp"
#include "io/io_util.hpp"
#include "support/file_bytes.hpp"
#include "support/temp_dir.hpp"

using namespace fsw;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

// A fresh folder per test, removed afterwards.
class VolumeIOTest : public test::TempDirTest {
  protected:
    VolumeIOTest() : TempDirTest("fsw_volume_io_") {}
};

using test::writeFile;

std::string bytesOf(const void* p, std::size_t n) {
    return std::string(static_cast<const char*>(p), n);
}
std::string bytesOf(const Volume& v) {
    return bytesOf(v.bytes(), v.byteSize());
}

using test::gzip;
using test::zlib;

// Samples in the byte order opposite to the native one.
std::string swapped(const Volume& v) {
    std::string b = bytesOf(v);
    io::swapBytes(b.data(), std::size_t(v.voxelCount()), scalarSize(v.type()));
    return b;
}

// A test volume whose values span the type's range (negative for int16, fractions for float).
Volume pattern(ScalarType t, const Dims& d = {5, 4, 3}, const Vec3d& sp = {1, 1, 1}) {
    Volume v(d, t, sp);
    for (int64_t i = 0; i < v.voxelCount(); ++i) {
        double x = 0;
        switch (t) {
            case ScalarType::UInt8:
                x = double((i * 37) % 256);
                break;
            case ScalarType::UInt16:
                x = double((i * 4099) % 65536);
                break;
            case ScalarType::Int16:
                x = double((i * 2731) % 65536) - 32768;
                break;
            case ScalarType::Float32:
                x = double(i) * 0.37 - 9.5;
                break;
            case ScalarType::Int8:
                x = double((i * 37) % 256) - 128;
                break;
            case ScalarType::Int32:
                x = double((i * 2731) % 65536) * 40000.0 - 2.0e9;
                break;
            case ScalarType::UInt32:
                x = double((i * 4099) % 65536) * 65000.0 + 7;
                break;
            case ScalarType::Float64:
                x = double(i) * 0.123456789012345 - 1e10;
                break;
        }
        v.setValueAt(i, x);
    }
    v.updateRange();
    return v;
}

void expectSameVolume(const Volume& a, const Volume& b) {
    EXPECT_EQ(a.dims(), b.dims());
    EXPECT_EQ(a.type(), b.type());
    ASSERT_EQ(a.byteSize(), b.byteSize());
    EXPECT_EQ(std::memcmp(a.bytes(), b.bytes(), a.byteSize()), 0);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a.spacing()[k], b.spacing()[k], 1e-6);
    EXPECT_EQ(a.rangeMin(), b.rangeMin());
    EXPECT_EQ(a.rangeMax(), b.rangeMax());
}

// Runs fn, expects an InputError whose message holds every substring.
void expectInputError(const std::function<void()>& fn, const std::vector<std::string>& parts) {
    try {
        fn();
        ADD_FAILURE() << "no InputError thrown (expected one mentioning '" << parts.at(0) << "')";
    } catch (const InputError& e) {
        const std::string msg = e.what();
        for (const std::string& p : parts) EXPECT_THAT(msg, HasSubstr(p));
    } catch (const std::exception& e) {
        ADD_FAILURE() << "wrong exception type: " << e.what();
    }
}

const char* nrrdType(ScalarType t) {
    switch (t) {
        case ScalarType::UInt8:
            return "uint8";
        case ScalarType::UInt16:
            return "uint16";
        case ScalarType::Int16:
            return "int16";
        case ScalarType::Float32:
            return "float";
        case ScalarType::Int8:
            return "int8";
        case ScalarType::Int32:
            return "int32";
        case ScalarType::UInt32:
            return "uint32";
        case ScalarType::Float64:
            return "double";
    }
    return "?";
}

std::string nrrdHeader(const Volume& v, const std::string& encoding, const std::string& extra,
                       const std::string& endian = "little") {
    std::ostringstream h;
    h << "NRRD0004\n# test\ntype: " << nrrdType(v.type())
      << "\ndimension: 3\nsizes: " << v.dims()[0] << " " << v.dims()[1] << " " << v.dims()[2]
      << "\nendian: " << endian << "\nencoding: " << encoding << "\n"
      << extra;
    return h.str();
}

// ---- NIfTI-1 written by hand (independent of the reader's library) ----
std::string niftiFile(const Volume& v, int datatype, int bitpix, const std::string& data,
                      float slope = 0, float inter = 0, int nt = 0, bool bigEndian = false) {
    nifti_1_header h;
    std::memset(&h, 0, sizeof h);
    static_assert(sizeof(nifti_1_header) == 348, "NIfTI-1 header is 348 bytes");
    h.sizeof_hdr = 348;
    h.dim[0] = nt > 0 ? 4 : 3;
    for (int a = 0; a < 3; ++a) h.dim[a + 1] = short(v.dims()[a]);
    h.dim[4] = short(nt > 0 ? nt : 1);
    for (int a = 5; a < 8; ++a) h.dim[a] = 1;
    h.datatype = short(datatype);
    h.bitpix = short(bitpix);
    h.pixdim[0] = 1;
    for (int a = 0; a < 3; ++a) h.pixdim[a + 1] = float(v.spacing()[a]);
    h.vox_offset = 352;
    h.scl_slope = slope;
    h.scl_inter = inter;
    h.xyzt_units = NIFTI_UNITS_MM;
    std::memcpy(h.magic, "n+1\0", 4);
    if (bigEndian) {
        auto sw = [](auto& x) { io::swapBytes(&x, 1, sizeof x); };
        sw(h.sizeof_hdr);
        for (auto& d : h.dim) sw(d);
        sw(h.datatype);
        sw(h.bitpix);
        for (auto& p : h.pixdim) sw(p);
        sw(h.vox_offset);
        sw(h.scl_slope);
        sw(h.scl_inter);
    }
    return bytesOf(&h, sizeof h) + std::string(4, '\0') + data;
}

std::string niftiFile(const Volume& v) {
    switch (v.type()) {
        case ScalarType::UInt8:
            return niftiFile(v, DT_UINT8, 8, bytesOf(v));
        case ScalarType::UInt16:
            return niftiFile(v, DT_UINT16, 16, bytesOf(v));
        case ScalarType::Int16:
            return niftiFile(v, DT_INT16, 16, bytesOf(v));
        case ScalarType::Float32:
            return niftiFile(v, DT_FLOAT32, 32, bytesOf(v));
        case ScalarType::Int8:
            return niftiFile(v, DT_INT8, 8, bytesOf(v));
        case ScalarType::Int32:
            return niftiFile(v, DT_INT32, 32, bytesOf(v));
        case ScalarType::UInt32:
            return niftiFile(v, DT_UINT32, 32, bytesOf(v));
        case ScalarType::Float64:
            return niftiFile(v, DT_FLOAT64, 64, bytesOf(v));
    }
    return "";
}

const char* metType(ScalarType t) {
    switch (t) {
        case ScalarType::UInt8:
            return "MET_UCHAR";
        case ScalarType::UInt16:
            return "MET_USHORT";
        case ScalarType::Int16:
            return "MET_SHORT";
        case ScalarType::Float32:
            return "MET_FLOAT";
        case ScalarType::Int8:
            return "MET_CHAR";
        case ScalarType::Int32:
            return "MET_INT";
        case ScalarType::UInt32:
            return "MET_UINT";
        case ScalarType::Float64:
            return "MET_DOUBLE";
    }
    return "?";
}

std::string mhdHeader(const Volume& v, const std::string& dataFile, const std::string& extra = "",
                      bool msb = false) {
    std::ostringstream h;
    h << "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = "
      << (msb ? "True" : "False") << "\nDimSize = " << v.dims()[0] << " " << v.dims()[1] << " "
      << v.dims()[2] << "\nElementSpacing = " << v.spacing()[0] << " " << v.spacing()[1] << " "
      << v.spacing()[2] << "\nElementType = " << metType(v.type()) << "\n"
      << extra << "ElementDataFile = " << dataFile << "\n";
    return h.str();
}

// A .den file as VolPack's write_den produces it, in either byte order.
std::string denFile(const Volume& v, bool bigEndian, int16_t magic = 1) {
    std::vector<int16_t> s;
    const int16_t x = int16_t(v.dims()[0]), y = int16_t(v.dims()[1]), z = int16_t(v.dims()[2]);
    s.push_back(magic);
    for (int rep = 0; rep < 3; ++rep) {
        s.insert(s.end(), {0, 0, 0});
        s.insert(s.end(), {int16_t(x - 1), int16_t(y - 1), int16_t(z - 1)});
        s.insert(s.end(), {x, y, z});
    }
    s.push_back(0);  // warps
    int32_t len = int32_t(v.voxelCount());
    const bool swap = bigEndian == io::nativeIsLittleEndian();
    if (swap) {
        io::swapBytes(s.data(), s.size(), 2);
        io::swapBytes(&len, 1, 4);
    }
    std::string out = bytesOf(s.data(), s.size() * 2) + bytesOf(&len, 4);
    EXPECT_EQ(out.size(), 62u);
    return out + bytesOf(v);
}

std::string sharedData(const std::string& name) {
    return (fs::path(FSW_SHARED_DATA_DIR) / name).string();
}

const ScalarType kAllTypes[] = {ScalarType::UInt8,  ScalarType::UInt16, ScalarType::Int16,
                                ScalarType::Float32, ScalarType::Int8,   ScalarType::Int32,
                                ScalarType::UInt32, ScalarType::Float64};

ReadOptions refuseNan() {
    ReadOptions o;
    o.nan = NanPolicy::Refuse;
    return o;
}

}  // namespace

// ================================= raw =================================

using VolumeIORaw = VolumeIOTest;

TEST_F(VolumeIORaw, RoundTripLittleAndBigEndianAllTypes) {
    for (ScalarType t : kAllTypes) {
        SCOPED_TRACE(scalarName(t));
        const Volume v = pattern(t, {6, 5, 4}, {0.5, 1, 2});
        const std::string le = path(std::string("le_") + scalarName(t) + ".raw");
        writeRaw(le, v);
        RawLayout layout;
        layout.dims = v.dims();
        layout.type = t;
        layout.spacing = v.spacing();
        expectSameVolume(readVolume(le, &layout), v);

        const std::string be = path(std::string("be_") + scalarName(t) + ".raw");
        writeFile(be, swapped(v));
        layout.endian = Endian::Big;
        expectSameVolume(readRaw(be, layout), v);
    }
}

TEST_F(VolumeIORaw, SkipsHeaderBytesAndReadsOtherExtensionsWithALayout) {
    const Volume v = pattern(ScalarType::UInt16);
    const std::string p = path("with_header.dat");
    writeFile(p, std::string(17, 'h') + bytesOf(v));
    RawLayout layout;
    layout.dims = v.dims();
    layout.type = ScalarType::UInt16;
    layout.headerBytes = 17;
    expectSameVolume(readVolume(p, &layout), v);
}

TEST_F(VolumeIORaw, FileSizeMustMatchTheLayoutExactly) {
    const Volume v = pattern(ScalarType::Int16);
    const std::string p = path("short.raw");
    const std::string b = bytesOf(v);
    writeFile(p, b.substr(0, b.size() - 3));
    RawLayout layout;
    layout.dims = v.dims();
    layout.type = ScalarType::Int16;
    expectInputError([&] { readVolume(p, &layout); },
                     {"short.raw", "expected 120 bytes", "actual 117 bytes", "truncated"});
    writeFile(p, b + "xx");
    expectInputError([&] { readVolume(p, &layout); }, {"short.raw", "expected 120", "actual 122"});
    // The header bytes count too.
    writeFile(p, b);
    layout.headerBytes = 4;
    expectInputError([&] { readVolume(p, &layout); }, {"short.raw", "expected 124"});
}

TEST_F(VolumeIORaw, NeedsALayoutAndSaneDims) {
    const std::string p = path("nolayout.raw");
    writeFile(p, std::string(64, '\0'));
    expectInputError([&] { readVolume(p); }, {"nolayout.raw", "RawLayout", "dims and type"});
    RawLayout layout;
    layout.dims = {4000000000, 4000000000, 4000000000};
    expectInputError([&] { readVolume(p, &layout); }, {"nolayout.raw", "exceed"});
    layout.dims = {100000, 100000, 1000};
    expectInputError([&] { readVolume(p, &layout); }, {"nolayout.raw", "limit"});
    layout.dims = {4, 0, 4};
    expectInputError([&] { readVolume(p, &layout); }, {"nolayout.raw", "positive"});
}

TEST_F(VolumeIORaw, RefusesNanAndInfWithTheVoxelPosition) {
    Volume v = pattern(ScalarType::Float32, {3, 3, 3});
    v.setValueAt(v.index(2, 1, 0), std::numeric_limits<double>::quiet_NaN());
    const std::string p = path("nan.raw");
    writeRaw(p, v);
    RawLayout layout;
    layout.dims = v.dims();
    layout.type = ScalarType::Float32;
    expectInputError([&] { readVolume(p, &layout, refuseNan()); },
                     {"nan.raw: ", "NaN", "(2, 1, 0)"});
    v.setValueAt(v.index(2, 1, 0), std::numeric_limits<double>::infinity());
    writeRaw(p, v);
    expectInputError([&] { readVolume(p, &layout); }, {"nan.raw: ", "Inf"});
}

// ================================= NRRD =================================

using VolumeIONrrd = VolumeIOTest;

TEST_F(VolumeIONrrd, WriteNrrdRoundTripAllTypes) {
    for (ScalarType t : kAllTypes) {
        SCOPED_TRACE(scalarName(t));
        const Volume v = pattern(t, {7, 3, 5}, {0.25, 1.5, 3});
        const std::string p = path(std::string("v_") + scalarName(t) + ".nrrd");
        writeNrrd(p, v);
        expectSameVolume(readVolume(p), v);
    }
}

TEST_F(VolumeIONrrd, AttachedGzipAndBigEndian) {
    const Volume v = pattern(ScalarType::UInt16, {9, 8, 7}, {1, 2, 3});
    const std::string p = path("gz.nrrd");
    writeFile(p, nrrdHeader(v, "gzip", "spacings: 1 2 3\n\n", "big") + gzip(swapped(v)));
    expectSameVolume(readVolume(p), v);
    // Case-insensitive extension.
    const std::string q = path("GZ_UPPER.NRRD");
    fs::copy_file(p, q);
    expectSameVolume(readVolume(q), v);
}

TEST_F(VolumeIONrrd, DetachedGzipWithAndWithoutLineSkip) {
    const Volume v = pattern(ScalarType::Int16, {6, 5, 4}, {1, 1, 1});
    writeFile(path("d.raw.gz"), gzip(bytesOf(v)));
    writeFile(path("d.nhdr"), nrrdHeader(v, "gz", "data file: d.raw.gz\n\n"));
    expectSameVolume(readVolume(path("d.nhdr")), v);
    // A line skip before the gzip stream: read by Teem itself.
    writeFile(path("skip.raw.gz"), "a text line\n" + gzip(bytesOf(v)));
    writeFile(path("skip.nhdr"), nrrdHeader(v, "gzip", "line skip: 1\ndata file: skip.raw.gz\n\n"));
    expectSameVolume(readVolume(path("skip.nhdr")), v);
    // More samples in the stream than the sizes say.
    writeFile(path("more.nrrd"), nrrdHeader(v, "gzip", "\n") + gzip(bytesOf(v) + "extra"));
    expectInputError([&] { readVolume(path("more.nrrd")); }, {"more.nrrd: ", "disagree"});
}

TEST_F(VolumeIONrrd, DetachedHeaderWithSpaceDirections) {
    const Volume v = pattern(ScalarType::Float32, {4, 5, 6}, {0.5, 2, 1.25});
    fs::create_directories(dir_ / "sub");
    writeFile(path("sub/data.raw"), bytesOf(v));
    // Axis 0 direction (0.3, 0.4, 0) has length 0.5; the others are axis-aligned.
    const std::string hdr = nrrdHeader(
        v, "raw",
        "space: right-anterior-superior\nspace directions: (0.3,0.4,0) (0,0,-2) (1.25,0,0)\n"
        "space origin: (0,0,0)\ndata file: sub/data.raw\n\n");
    writeFile(path("detached.nhdr"), hdr);
    expectSameVolume(readVolume(path("detached.nhdr")), v);
}

TEST_F(VolumeIONrrd, ReadsSignedCharAndDoubleNatively) {
    std::string hdr = "NRRD0005\ntype: signed char\ndimension: 3\nsizes: 2 2 1\nencoding: raw\n\n";
    writeFile(path("c.nrrd"), hdr + std::string("\x80\xff\x00\x7f", 4));
    Volume c = readNrrd(path("c.nrrd"));
    EXPECT_EQ(c.type(), ScalarType::Int8);
    EXPECT_EQ(c.valueAt(0), -128);
    EXPECT_EQ(c.valueAt(1), -1);
    EXPECT_EQ(c.valueAt(3), 127);

    const double d[4] = {1.5, -2.25, 1e30, 0};
    hdr =
        "NRRD0005\ntype: double\ndimension: 3\nsizes: 1 2 2\nspacings: 2 2 2\nendian: little\n"
        "encoding: raw\n\n";
    writeFile(path("d.nrrd"), hdr + bytesOf(d, sizeof d));
    Volume f = readNrrd(path("d.nrrd"));
    EXPECT_EQ(f.type(), ScalarType::Float64);
    EXPECT_EQ(f.valueAt(1), -2.25);
    EXPECT_EQ(f.valueAt(2), 1e30);
    EXPECT_EQ(f.rangeMax(), 1e30);
    EXPECT_EQ(f.spacing()[1], 2);
}

TEST_F(VolumeIONrrd, RefusesBadHeaders) {
    const Volume v = pattern(ScalarType::UInt8);
    const std::string body = bytesOf(v);
    const std::string p = path("bad.nrrd");
    auto check = [&](const std::string& file, const std::vector<std::string>& parts) {
        writeFile(p, file);
        std::vector<std::string> all{"bad.nrrd: "};
        all.insert(all.end(), parts.begin(), parts.end());
        expectInputError([&] { readVolume(p); }, all);
    };
    check("garbage\n" + body, {"magic", "NRRD000"});
    check(
        "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4000000000 4000000000 4000000000\n"
        "encoding: raw\n\n",
        {"exceed"});
    check("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 100000 100000 1000\nencoding: raw\n\n",
          {"limit"});
    check(
        "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 99999999999999999999999 2 2\n"
        "encoding: raw\n\n",
        {"sizes"});
    check("NRRD0004\ntype: int64\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n" +
              std::string(64, '\0'),
          {"unsupported type", "int64", "uchar"});
    check("NRRD0004\ntype: quaternion\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n",
          {"unknown type", "quaternion"});
    check("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 5 4 3\nencoding: fancy\n\n" + body,
          {"encoding", "fancy"});
    check("NRRD0004\ntype: uchar\ndimension: 6\nsizes: 1 1 3 5 4 3\nencoding: raw\n\n" + body,
          {"dimension is 6", "expected 3"});
    check("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 5 4\nencoding: raw\n\n" + body,
          {"sizes", "expected 3"});
}

TEST_F(VolumeIONrrd, RefusesTruncatedData) {
    const Volume v = pattern(ScalarType::UInt16, {8, 8, 8});
    const std::string b = bytesOf(v);
    writeFile(path("trunc.nrrd"), nrrdHeader(v, "raw", "\n") + b.substr(0, b.size() / 2));
    expectInputError([&] { readVolume(path("trunc.nrrd")); }, {"trunc.nrrd: ", "Teem", "expected"});
    const std::string gz = gzip(b);
    writeFile(path("trunc_gz.nrrd"), nrrdHeader(v, "gzip", "\n") + gz.substr(0, gz.size() / 2));
    expectInputError([&] { readVolume(path("trunc_gz.nrrd")); },
                     {"trunc_gz.nrrd: ", "gzip", "truncated", "expected 1024", "got"});
    // Dims that disagree with the data (more samples claimed than present).
    writeFile(path("dims.nrrd"),
              "NRRD0004\ntype: ushort\ndimension: 3\nsizes: 8 8 9\nendian: little\n"
              "encoding: raw\n\n" +
                  b);
    expectInputError([&] { readVolume(path("dims.nrrd")); }, {"dims.nrrd: "});
}

TEST_F(VolumeIONrrd, MissingDetachedDataFileIsNamed) {
    const Volume v = pattern(ScalarType::UInt8);
    writeFile(path("lonely.nhdr"), nrrdHeader(v, "raw", "data file: nowhere.raw\n\n"));
    expectInputError([&] { readVolume(path("lonely.nhdr")); },
                     {"lonely.nhdr: ", "nowhere.raw", "not found"});
    writeFile(path("nodata.nhdr"), nrrdHeader(v, "raw", "\n"));
    expectInputError([&] { readVolume(path("nodata.nhdr")); }, {"nodata.nhdr: ", "data file"});
}

TEST_F(VolumeIONrrd, RefusesNan) {
    Volume v = pattern(ScalarType::Float32);
    v.setValueAt(v.index(1, 2, 2), std::nan(""));
    writeNrrd(path("nan.nrrd"), v);
    expectInputError([&] { readVolume(path("nan.nrrd"), nullptr, refuseNan()); },
                     {"nan.nrrd: ", "NaN", "(1, 2, 2)"});
}

// ================================= NIfTI =================================

using VolumeIONifti = VolumeIOTest;

TEST_F(VolumeIONifti, RoundTripNiiAndNiiGzAllTypes) {
    for (ScalarType t : kAllTypes) {
        SCOPED_TRACE(scalarName(t));
        const Volume v = pattern(t, {6, 7, 3}, {0.75, 0.8, 2.5});
        const std::string nii = path(std::string("v_") + scalarName(t) + ".nii");
        writeFile(nii, niftiFile(v));
        expectSameVolume(readVolume(nii), v);
        const std::string gz = nii + ".gz";
        writeFile(gz, gzip(niftiFile(v)));
        expectSameVolume(readVolume(gz), v);
    }
}

TEST_F(VolumeIONifti, ExtensionsInAnyCase) {
    const Volume v = pattern(ScalarType::UInt8, {4, 3, 2}, {2, 2, 2});
    writeFile(path("Mixed.Nii"), niftiFile(v));
    expectSameVolume(readVolume(path("Mixed.Nii")), v);
    writeFile(path("UPPER.NII.GZ"), gzip(niftiFile(v)));
    expectSameVolume(readVolume(path("UPPER.NII.GZ")), v);
}

TEST_F(VolumeIONifti, BigEndianAndSingleTimePoint) {
    const Volume v = pattern(ScalarType::Int16, {5, 3, 4}, {1, 1, 3});
    writeFile(path("be.nii"), niftiFile(v, DT_INT16, 16, swapped(v), 0, 0, 1, true));
    expectSameVolume(readVolume(path("be.nii")), v);
}

TEST_F(VolumeIONifti, AppliesSlopeAndInterceptAsFloat) {
    const Volume v = pattern(ScalarType::UInt8);
    writeFile(path("scaled.nii"), niftiFile(v, DT_UINT8, 8, bytesOf(v), 0.5f, -10.0f));
    const Volume s = readVolume(path("scaled.nii"));
    EXPECT_EQ(s.type(), ScalarType::Float32);
    for (int64_t i = 0; i < v.voxelCount(); ++i) ASSERT_EQ(s.valueAt(i), 0.5 * v.valueAt(i) - 10);
    // slope 1, intercept 0: no conversion.
    writeFile(path("unit.nii"), niftiFile(v, DT_UINT8, 8, bytesOf(v), 1.0f, 0.0f));
    EXPECT_EQ(readVolume(path("unit.nii")).type(), ScalarType::UInt8);
}

TEST_F(VolumeIONifti, RefusesBadFiles) {
    const Volume v = pattern(ScalarType::UInt16, {8, 8, 8});
    const std::string full = niftiFile(v);
    writeFile(path("trunc.nii"), full.substr(0, full.size() - 100));
    expectInputError([&] { readVolume(path("trunc.nii")); }, {"trunc.nii: ", "truncated"});
    const std::string gz = gzip(full);
    writeFile(path("trunc.nii.gz"), gz.substr(0, gz.size() / 2));
    expectInputError([&] { readVolume(path("trunc.nii.gz")); }, {"trunc.nii.gz: ", "truncated"});
    writeFile(path("hdr.nii"), full.substr(0, 200));
    expectInputError([&] { readVolume(path("hdr.nii")); }, {"hdr.nii: ", "truncated"});

    writeFile(path("int64.nii"), niftiFile(v, DT_INT64, 64, bytesOf(v) + bytesOf(v) +
                                                                bytesOf(v) + bytesOf(v)));
    expectInputError([&] { readVolume(path("int64.nii")); },
                     {"int64.nii: ", "datatype", "INT64", "DT_UINT8", "DT_FLOAT64"});

    std::string bad = full;
    std::memcpy(&bad[344], "abc", 3);
    writeFile(path("magic.nii"), bad);
    expectInputError([&] { readVolume(path("magic.nii")); }, {"magic.nii: ", "magic", "n+1"});
    writeFile(path("junk.nii"), std::string(400, 'j'));
    expectInputError([&] { readVolume(path("junk.nii")); }, {"junk.nii: ", "sizeof_hdr"});

    Volume f = pattern(ScalarType::Float32);
    f.setValueAt(3, std::nan(""));
    writeFile(path("nan.nii.gz"), gzip(niftiFile(f)));
    expectInputError([&] { readVolume(path("nan.nii.gz"), nullptr, refuseNan()); },
                     {"nan.nii.gz: ", "NaN"});
}

// ================================= MetaImage =================================

using VolumeIOMetaImage = VolumeIOTest;

TEST_F(VolumeIOMetaImage, DetachedMhdAllTypesBothByteOrders) {
    for (ScalarType t : kAllTypes) {
        SCOPED_TRACE(scalarName(t));
        const Volume v = pattern(t, {5, 6, 7}, {0.5, 0.25, 4});
        const std::string name = std::string("v_") + scalarName(t);
        writeFile(path(name + ".raw"), bytesOf(v));
        writeFile(path(name + ".mhd"), mhdHeader(v, name + ".raw"));
        expectSameVolume(readVolume(path(name + ".mhd")), v);
        writeFile(path(name + "_msb.raw"), swapped(v));
        writeFile(path(name + "_msb.mhd"), mhdHeader(v, name + "_msb.raw", "", true));
        expectSameVolume(readVolume(path(name + "_msb.mhd")), v);
    }
}

TEST_F(VolumeIOMetaImage, LocalMhaAndHeaderSize) {
    const Volume v = pattern(ScalarType::Float32, {4, 4, 4}, {1, 2, 3});
    writeFile(path("local.mha"), mhdHeader(v, "LOCAL") + bytesOf(v));
    expectSameVolume(readVolume(path("local.mha")), v);
    writeFile(path("skip.raw"), std::string(10, 's') + bytesOf(v));
    writeFile(path("skip.mhd"), mhdHeader(v, "skip.raw", "HeaderSize = 10\n"));
    expectSameVolume(readVolume(path("skip.mhd")), v);
    writeFile(path("end.mhd"), mhdHeader(v, "skip.raw", "HeaderSize = -1\n"));
    expectSameVolume(readVolume(path("end.mhd")), v);
    // ElementSize stands in for a missing ElementSpacing.
    std::string h = mhdHeader(v, "LOCAL");
    h.replace(h.find("ElementSpacing"), std::string("ElementSpacing").size(), "ElementSize");
    writeFile(path("size.mha"), h + bytesOf(v));
    expectSameVolume(readVolume(path("size.mha")), v);
}

TEST_F(VolumeIOMetaImage, CompressedData) {
    const Volume v = pattern(ScalarType::Int16, {10, 9, 8}, {1, 1, 2});
    const std::string z = zlib(bytesOf(v));
    writeFile(path("c.mha"), mhdHeader(v, "LOCAL",
                                       "CompressedData = True\nCompressedDataSize = " +
                                           std::to_string(z.size()) + "\n") +
                                 z);
    expectSameVolume(readVolume(path("c.mha")), v);
    writeFile(path("c.zraw"), z);
    writeFile(path("c.mhd"), mhdHeader(v, "c.zraw", "CompressedData = True\n"));
    expectSameVolume(readVolume(path("c.mhd")), v);
    // Truncated stream; stream with more samples than DimSize says.
    writeFile(path("t.mha"),
              mhdHeader(v, "LOCAL", "CompressedData = True\n") + z.substr(0, z.size() / 2));
    expectInputError([&] { readVolume(path("t.mha")); }, {"t.mha: ", "truncated"});
    const std::string big = zlib(bytesOf(v) + "xxxx");
    writeFile(path("big.mha"), mhdHeader(v, "LOCAL", "CompressedData = True\n") + big);
    expectInputError([&] { readVolume(path("big.mha")); }, {"big.mha: ", "disagree"});
}

TEST_F(VolumeIOMetaImage, RefusesBadInput) {
    const Volume v = pattern(ScalarType::UInt8);
    const std::string b = bytesOf(v);
    writeFile(path("trunc.mha"), mhdHeader(v, "LOCAL") + b.substr(0, 10));
    expectInputError([&] { readVolume(path("trunc.mha")); }, {"trunc.mha: ", "truncated", "60"});
    writeFile(path("more.mha"), mhdHeader(v, "LOCAL") + b + b);
    expectInputError([&] { readVolume(path("more.mha")); }, {"more.mha: ", "disagrees"});
    writeFile(path("missing.mhd"), mhdHeader(v, "gone.raw"));
    expectInputError([&] { readVolume(path("missing.mhd")); },
                     {"missing.mhd: ", "gone.raw", "not found"});

    std::string h = mhdHeader(v, "LOCAL");
    h.replace(h.find("MET_UCHAR"), 9, "MET_LONG");
    writeFile(path("long.mha"), h + b + b + b + b + b + b + b + b);
    expectInputError([&] { readVolume(path("long.mha")); },
                     {"long.mha: ", "ElementType", "MET_LONG", "MET_UCHAR"});
    h = mhdHeader(v, "LOCAL");
    h.replace(h.find("NDims = 3"), 9, "NDims = 2");
    writeFile(path("2d.mha"), h + b);
    expectInputError([&] { readVolume(path("2d.mha")); }, {"2d.mha: ", "NDims", "expected 3"});
    h = mhdHeader(v, "LOCAL");
    h.replace(h.find("DimSize = 5 4 3"), 15, "DimSize = 4000000000 4000000000 4000000000");
    writeFile(path("huge.mha"), h);
    expectInputError([&] { readVolume(path("huge.mha")); }, {"huge.mha: ", "exceed"});
    writeFile(path("nofile.mhd"), "NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\n");
    expectInputError([&] { readVolume(path("nofile.mhd")); }, {"nofile.mhd: ", "ElementDataFile"});
    writeFile(path("bin.mha"), std::string("\x01\x02\x03garbage\n", 11) + b);
    expectInputError([&] { readVolume(path("bin.mha")); }, {"bin.mha: ", "MetaImage"});

    Volume f = pattern(ScalarType::Float32);
    f.setValueAt(7, -std::numeric_limits<double>::infinity());
    writeFile(path("inf.mha"), mhdHeader(f, "LOCAL") + bytesOf(f));
    expectInputError([&] { readVolume(path("inf.mha")); }, {"inf.mha: ", "Inf"});
}

// ================================= VolPack .den =================================

using VolumeIODen = VolumeIOTest;

TEST_F(VolumeIODen, BothByteOrders) {
    const Volume v = pattern(ScalarType::UInt8, {7, 5, 3});
    writeFile(path("le.den"), denFile(v, false));
    expectSameVolume(readVolume(path("le.den")), v);
    writeFile(path("be.den"), denFile(v, true));
    expectSameVolume(readVolume(path("be.den")), v);
}

TEST_F(VolumeIODen, RefusesBadMagicAndTruncation) {
    const Volume v = pattern(ScalarType::UInt8, {7, 5, 3});
    writeFile(path("magic.den"), denFile(v, false, 0x0b1f));
    expectInputError([&] { readVolume(path("magic.den")); }, {"magic.den: ", "magic"});
    const std::string full = denFile(v, false);
    writeFile(path("trunc.den"), full.substr(0, full.size() - 1));
    expectInputError([&] { readVolume(path("trunc.den")); },
                     {"trunc.den: ", "truncated", "167", "166"});
    writeFile(path("hdr.den"), full.substr(0, 30));
    expectInputError([&] { readVolume(path("hdr.den")); }, {"hdr.den: ", "truncated"});
    std::string bad = full;
    bad[58] = 9;  // map_length no longer the product of map_len
    writeFile(path("len.den"), bad);
    expectInputError([&] { readVolume(path("len.den")); }, {"len.den: ", "map_length"});
}

// ================================= dispatch =================================

using VolumeIODispatch = VolumeIOTest;

TEST_F(VolumeIODispatch, UnknownExtensionAndMissingFile) {
    writeFile(path("volume.xyz"), "whatever");
    expectInputError([&] { readVolume(path("volume.xyz")); },
                     {"volume.xyz: ", "unknown extension", ".xyz", ".nrrd"});
    expectInputError([&] { readVolume(path("absent.nrrd")); }, {"absent.nrrd: ", "not found"});
    expectInputError([&] { readVolume(path("absent.nii.gz")); }, {"absent.nii.gz: ", "not found"});
    expectInputError([&] { readNifti(path("absent.nii")); }, {"absent.nii: ", "not found"});
    expectInputError([&] { readMetaImage(path("absent.mha")); }, {"absent.mha: ", "not found"});
    expectInputError([&] { readDen(path("absent.den")); }, {"absent.den: ", "not found"});
    fs::create_directories(dir_ / "folder.nrrd");
    expectInputError([&] { readVolume(path("folder.nrrd")); }, {"folder.nrrd: ", "directory"});
}

// ================================= real data =================================

TEST(VolumeIORealData, EngineNiftiGz) {
    const std::string p = sharedData("engine.nii.gz");
    if (!fs::exists(p)) GTEST_SKIP() << "real data file missing: " << p;
    const Volume v = readVolume(p);
    EXPECT_EQ(v.dims(), (Dims{256, 256, 128}));
    EXPECT_EQ(v.type(), ScalarType::UInt8);
    int64_t zeros = 0;
    for (std::size_t i = 0; i < v.byteSize(); ++i) zeros += v.bytes()[i] == 0;
    const double frac = double(zeros) / double(v.voxelCount());
    EXPECT_NEAR(frac, 0.81, 0.01);
    EXPECT_EQ(v.rangeMin(), 0);
    EXPECT_GT(v.rangeMax(), 200);
}

TEST(VolumeIORealData, BonsaiNiftiHeaderOnly) {
    const std::string p = sharedData("bonsai.nii.gz");
    if (!fs::exists(p)) GTEST_SKIP() << "real data file missing: " << p;
    const std::vector<uint8_t> h = io::readMaybeGzipPrefix(p, 348);
    ASSERT_EQ(h.size(), 348u);
    nifti_1_header hdr;
    std::memcpy(&hdr, h.data(), 348);
    EXPECT_EQ(hdr.sizeof_hdr, 348);
    EXPECT_EQ(hdr.dim[1], 256);
    EXPECT_EQ(hdr.dim[2], 256);
    EXPECT_EQ(hdr.dim[3], 256);
    EXPECT_EQ(hdr.datatype, DT_UINT8);
}

TEST(VolumeIORealData, NucleonRaw) {
    const std::string p = sharedData("nucleon-41x41x41-uint8.raw");
    if (!fs::exists(p)) GTEST_SKIP() << "real data file missing: " << p;
    RawLayout layout;
    layout.dims = {41, 41, 41};
    layout.type = ScalarType::UInt8;
    const Volume v = readVolume(p, &layout);
    EXPECT_EQ(v.dims(), (Dims{41, 41, 41}));
    EXPECT_EQ(v.rangeMin(), 0);
    EXPECT_EQ(v.rangeMax(), 249);
    // The wrong dims are refused with the actual size.
    layout.dims = {40, 41, 41};
    expectInputError([&] { readVolume(p, &layout); }, {"nucleon", "68921"});
}

TEST(VolumeIORealData, BrainsmallDen) {
    const std::string p = "/usr/share/doc/libvolpack1-dev/examples/brainsmall.den";
    if (!fs::exists(p)) GTEST_SKIP() << "real data file missing: " << p;
    const Volume v = readVolume(p);
    EXPECT_EQ(v.dims(), (Dims{128, 128, 84}));
    EXPECT_EQ(v.type(), ScalarType::UInt8);
    EXPECT_EQ(v.rangeMin(), 0);
    EXPECT_GT(v.rangeMax(), 100);
    // Mostly background air around the head.
    int64_t zeros = 0;
    for (std::size_t i = 0; i < v.byteSize(); ++i) zeros += v.bytes()[i] < 10;
    EXPECT_GT(zeros, v.voxelCount() / 10);
}
