// What real files hold beyond one 3D scalar volume (issue 19): 4D files and vector volumes
// read one frame / component (ReadOptions), NIfTI-2, NaN as "no data" in the readers.
// Every file is written here, byte by byte.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nifti/nifti1.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "fsw/brick.hpp"
#include "fsw/error.hpp"
#include "fsw/volume.hpp"
#include "fsw/volume_io.hpp"
#include "io/io_util.hpp"
#include "support/file_bytes.hpp"
#include "support/temp_dir.hpp"

using namespace fsw;
using ::testing::HasSubstr;

namespace {

class VolumeFramesTest : public test::TempDirTest {
  protected:
    VolumeFramesTest() : TempDirTest("fsw_volume_frames_") {}
};

using test::gzip;
using test::writeFile;
using test::zlib;

std::string bytesOf(const void* p, std::size_t n) {
    return std::string(static_cast<const char*>(p), n);
}
std::string bytesOf(const Volume& v) {
    return bytesOf(v.bytes(), v.byteSize());
}

void expectInputError(const std::function<void()>& fn, const std::vector<std::string>& parts) {
    try {
        fn();
        ADD_FAILURE() << "no InputError thrown (expected one mentioning '" << parts.at(0) << "')";
    } catch (const InputError& e) {
        for (const std::string& p : parts) EXPECT_THAT(std::string(e.what()), HasSubstr(p));
    } catch (const std::exception& e) {
        ADD_FAILURE() << "wrong exception type: " << e.what();
    }
}

// Frame f, component c of a test series: in [0, 120) (every type holds it), each frame and
// component shifted.
double seriesValue(int64_t i, int64_t f, int64_t c) {
    return double((i * 7 + f * 31 + c * 13) % 120);
}
Volume seriesVolume(const Dims& d, ScalarType t, int64_t f, int64_t c,
                    const Vec3d& sp = {1, 1, 1}) {
    Volume v(d, t, sp);
    for (int64_t i = 0; i < v.voxelCount(); ++i) v.setValueAt(i, seriesValue(i, f, c));
    v.updateRange();
    return v;
}

void expectVolume(const Volume& got, const Volume& want) {
    EXPECT_EQ(got.dims(), want.dims());
    EXPECT_EQ(got.type(), want.type());
    ASSERT_EQ(got.byteSize(), want.byteSize());
    EXPECT_EQ(std::memcmp(got.bytes(), want.bytes(), got.byteSize()), 0);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(got.spacing()[k], want.spacing()[k], 1e-6);
    EXPECT_EQ(got.rangeMin(), want.rangeMin());
    EXPECT_EQ(got.rangeMax(), want.rangeMax());
}

ReadOptions pick(int64_t frame, int64_t component = 0) {
    ReadOptions o;
    o.frame = frame;
    o.component = component;
    return o;
}

// Samples of `frames` x `components` volumes, x y z fastest, then frame, then component
// (NIfTI's order), or with the component fastest (interleaved: MetaImage channels, NRRD
// "vector" first).
std::string seriesBytes(const Dims& d, ScalarType t, int64_t frames, int64_t components,
                        bool interleaved) {
    std::vector<Volume> vols;
    for (int64_t c = 0; c < components; ++c)
        for (int64_t f = 0; f < frames; ++f) vols.push_back(seriesVolume(d, t, f, c));
    if (!interleaved) {
        std::string out;
        for (const Volume& v : vols) out += bytesOf(v);
        return out;
    }
    // frame slowest, then voxel, then component.
    const std::size_t e = scalarSize(t);
    const int64_t n = d[0] * d[1] * d[2];
    std::string out;
    for (int64_t f = 0; f < frames; ++f)
        for (int64_t i = 0; i < n; ++i)
            for (int64_t c = 0; c < components; ++c)
                out += bytesOf(vols[std::size_t(c * frames + f)].bytes() + std::size_t(i) * e, e);
    return out;
}

// ---- NIfTI-1 and NIfTI-2 headers written by hand ----
std::string nifti1(const Dims& d, int64_t nt, int64_t nu, int datatype, int bitpix,
                   const std::string& data, const Vec3d& sp = {1, 1, 1}) {
    nifti_1_header h;
    std::memset(&h, 0, sizeof h);
    h.sizeof_hdr = 348;
    h.dim[0] = short(nu > 1 ? 5 : nt > 1 ? 4 : 3);
    for (int a = 0; a < 3; ++a) h.dim[a + 1] = short(d[a]);
    h.dim[4] = short(nt);
    h.dim[5] = short(nu);
    h.dim[6] = h.dim[7] = 1;
    h.datatype = short(datatype);
    h.bitpix = short(bitpix);
    h.pixdim[0] = 1;
    for (int a = 0; a < 3; ++a) h.pixdim[a + 1] = float(sp[a]);
    h.vox_offset = 352;
    std::memcpy(h.magic, "n+1\0", 4);
    return bytesOf(&h, sizeof h) + std::string(4, '\0') + data;
}

template <typename T>
void put(std::string& b, std::size_t off, T v, bool swap) {
    if (swap) io::swapBytes(&v, 1, sizeof v);
    std::memcpy(&b[off], &v, sizeof v);
}

// The 540-byte NIfTI-2 header (offsets of nifti2.h), the 4-byte extension flag, the data.
std::string nifti2(const Dims& d, int64_t nt, int datatype, int bitpix, const std::string& data,
                   const Vec3d& sp = {1, 1, 1}, double slope = 0, double inter = 0,
                   bool bigEndian = false) {
    std::string b(540, '\0');
    const bool sw = bigEndian == io::nativeIsLittleEndian();
    put<int32_t>(b, 0, 540, sw);
    std::memcpy(&b[4], "n+2\0\r\n\032\n", 8);
    put<int16_t>(b, 12, int16_t(datatype), sw);
    put<int16_t>(b, 14, int16_t(bitpix), sw);
    const int64_t dim[8] = {nt > 1 ? 4 : 3, d[0], d[1], d[2], nt, 1, 1, 1};
    for (int i = 0; i < 8; ++i) put<int64_t>(b, 16 + 8 * std::size_t(i), dim[i], sw);
    put<double>(b, 104, 1.0, sw);
    for (int a = 0; a < 3; ++a) put<double>(b, 112 + 8 * std::size_t(a), sp[a], sw);
    put<int64_t>(b, 168, 544, sw);
    put<double>(b, 176, slope, sw);
    put<double>(b, 184, inter, sw);
    put<int32_t>(b, 500, NIFTI_UNITS_MM, sw);
    return b + std::string(4, '\0') + data;
}

std::string swappedBytes(std::string b, std::size_t elem) {
    io::swapBytes(b.data(), b.size() / elem, elem);
    return b;
}

}  // namespace

// ================================= NRRD =================================

TEST_F(VolumeFramesTest, NrrdFourthAxisIsTheFrameAndOutOfRangeNamesTheCount) {
    const Dims d{5, 4, 3};
    const std::string data = seriesBytes(d, ScalarType::Int16, 3, 1, false);
    const std::string hdr =
        "NRRD0004\ntype: short\ndimension: 4\nsizes: 5 4 3 3\nspacings: 0.5 1 2 NaN\n"
        "endian: little\n";
    writeFile(path("t.nrrd"), hdr + "encoding: raw\n\n" + data);
    writeFile(path("tgz.nrrd"), hdr + "encoding: gzip\n\n" + gzip(data));
    for (const char* name : {"t.nrrd", "tgz.nrrd"}) {
        SCOPED_TRACE(name);
        for (int64_t f = 0; f < 3; ++f) {
            ReadInfo info;
            expectVolume(readVolume(path(name), nullptr, pick(f), &info),
                         seriesVolume(d, ScalarType::Int16, f, 0, {0.5, 1, 2}));
            EXPECT_EQ(info.frames, 3);
            EXPECT_EQ(info.components, 1);
        }
        // The forms without options read frame 0.
        expectVolume(readVolume(path(name)), seriesVolume(d, ScalarType::Int16, 0, 0, {0.5, 1, 2}));
        expectInputError([&] { readVolume(path(name), nullptr, pick(3)); },
                         {name, "frame 3", "has 3 frames", "0..2"});
        expectInputError([&] { readVolume(path(name), nullptr, pick(-1)); }, {"frame -1"});
        expectInputError([&] { readVolume(path(name), nullptr, pick(0, 1)); },
                         {"component 1", "has 1 component", "expected 0)"});
    }
}

TEST_F(VolumeFramesTest, NrrdVectorAxisIsTheComponentAndATimeAxisTheFrame) {
    const Dims d{4, 3, 2};
    // "kinds: 3-vector space space space": 3 interleaved components, no frames.
    writeFile(path("vec.nrrd"),
              "NRRD0005\ntype: float\ndimension: 4\nsizes: 3 4 3 2\nkinds: 3-vector space "
              "space space\nendian: little\nencoding: raw\n\n" +
                  seriesBytes(d, ScalarType::Float32, 1, 3, true));
    for (int64_t c = 0; c < 3; ++c) {
        ReadInfo info;
        expectVolume(readNrrd(path("vec.nrrd"), pick(0, c), &info),
                     seriesVolume(d, ScalarType::Float32, 0, c));
        EXPECT_EQ(info.components, 3);
        EXPECT_EQ(info.frames, 1);
    }
    expectInputError([&] { readNrrd(path("vec.nrrd"), pick(0, 3)); },
                     {"vec.nrrd", "component 3", "3 components"});
    // 5D: list first, time last (x y z in between), uint32.
    writeFile(path("five.nrrd"),
              "NRRD0005\ntype: uint\ndimension: 5\nsizes: 2 4 3 2 3\nkinds: list space space "
              "space time\nendian: little\nencoding: raw\n\n" +
                  seriesBytes(d, ScalarType::UInt32, 3, 2, true));
    for (int64_t f = 0; f < 3; ++f)
        for (int64_t c = 0; c < 2; ++c)
            expectVolume(readNrrd(path("five.nrrd"), pick(f, c)),
                         seriesVolume(d, ScalarType::UInt32, f, c));
    // A time axis first: the frame, whatever its place.
    std::string tfirst;
    for (int64_t i = 0; i < d[0] * d[1] * d[2]; ++i)
        for (int64_t f = 0; f < 2; ++f) {
            const int32_t v = int32_t(seriesValue(i, f, 0));
            tfirst += bytesOf(&v, 4);
        }
    writeFile(path("tfirst.nrrd"),
              "NRRD0005\ntype: int\ndimension: 4\nsizes: 2 4 3 2\nkinds: time space space "
              "space\nendian: little\nencoding: raw\n\n" +
                  tfirst);
    expectVolume(readNrrd(path("tfirst.nrrd"), pick(1)), seriesVolume(d, ScalarType::Int32, 1, 0));
    // Two range axes cannot both be the component.
    writeFile(path("two.nrrd"),
              "NRRD0005\ntype: uchar\ndimension: 5\nsizes: 2 2 4 3 2\nkinds: vector list space "
              "space space\nencoding: raw\n\n" +
                  std::string(96, '\0'));
    expectInputError([&] { readNrrd(path("two.nrrd")); }, {"two.nrrd", "range kind"});
}

// ================================= NIfTI =================================

TEST_F(VolumeFramesTest, NiftiTimeSeriesAndComponentsReadOneFrame) {
    const Dims d{6, 5, 4};
    const std::string data = seriesBytes(d, ScalarType::Float32, 4, 2, false);
    writeFile(path("ts.nii"), nifti1(d, 4, 2, DT_FLOAT32, 32, data, {2, 2, 3}));
    writeFile(path("ts.nii.gz"), gzip(nifti1(d, 4, 2, DT_FLOAT32, 32, data, {2, 2, 3})));
    for (const char* name : {"ts.nii", "ts.nii.gz"}) {
        SCOPED_TRACE(name);
        for (int64_t f = 0; f < 4; ++f)
            for (int64_t c = 0; c < 2; ++c) {
                ReadInfo info;
                expectVolume(readVolume(path(name), nullptr, pick(f, c), &info),
                             seriesVolume(d, ScalarType::Float32, f, c, {2, 2, 3}));
                EXPECT_EQ(info.frames, 4);
                EXPECT_EQ(info.components, 2);
            }
        expectInputError([&] { readVolume(path(name), nullptr, pick(20)); },
                         {name, "frame 20", "has 4 frames", "0..3"});
        expectInputError([&] { readVolume(path(name), nullptr, pick(0, 2)); },
                         {name, "component 2", "has 2 components"});
    }
    // An fMRI-like series of 20 int16 frames; a truncated gzip stream is refused even when the
    // frame asked for is complete.
    const std::string fmri = seriesBytes(d, ScalarType::Int16, 20, 1, false);
    writeFile(path("fmri.nii.gz"), gzip(nifti1(d, 20, 1, DT_INT16, 16, fmri)));
    expectVolume(readVolume(path("fmri.nii.gz"), nullptr, pick(19)),
                 seriesVolume(d, ScalarType::Int16, 19, 0));
    const std::string gz = gzip(nifti1(d, 20, 1, DT_INT16, 16, fmri));
    writeFile(path("cut.nii.gz"), gz.substr(0, gz.size() / 2));
    expectInputError([&] { readVolume(path("cut.nii.gz")); }, {"cut.nii.gz", "truncated"});
    writeFile(path("cut.nii"), nifti1(d, 20, 1, DT_INT16, 16, fmri.substr(0, fmri.size() - 2)));
    expectInputError([&] { readVolume(path("cut.nii")); }, {"cut.nii", "truncated"});
}

TEST_F(VolumeFramesTest, Nifti2ReadsAsNifti1Does) {
    const Dims d{7, 5, 3};
    for (ScalarType t : {ScalarType::UInt8, ScalarType::Int16, ScalarType::Float32,
                         ScalarType::Float64, ScalarType::Int32}) {
        SCOPED_TRACE(scalarName(t));
        const int dt = t == ScalarType::UInt8     ? DT_UINT8
                       : t == ScalarType::Int16   ? DT_INT16
                       : t == ScalarType::Float32 ? DT_FLOAT32
                       : t == ScalarType::Float64 ? DT_FLOAT64
                                                  : DT_INT32;
        const int bits = int(8 * scalarSize(t));
        const Volume want = seriesVolume(d, t, 0, 0, {0.5, 0.75, 2});
        writeFile(path("v2.nii"), nifti2(d, 1, dt, bits, bytesOf(want), {0.5, 0.75, 2}));
        expectVolume(readVolume(path("v2.nii")), want);
        writeFile(path("v2.nii.gz"), gzip(nifti2(d, 1, dt, bits, bytesOf(want), {0.5, 0.75, 2})));
        expectVolume(readVolume(path("v2.nii.gz")), want);
        // Big-endian.
        writeFile(path("be2.nii"),
                  nifti2(d, 1, dt, bits, swappedBytes(bytesOf(want), scalarSize(t)), {0.5, 0.75, 2},
                         0, 0, true));
        expectVolume(readVolume(path("be2.nii")), want);
    }
    // Frames and scaling (float32 result: slope * stored + inter).
    const std::string data = seriesBytes(d, ScalarType::Int16, 3, 1, false);
    writeFile(path("s2.nii"), nifti2(d, 3, DT_INT16, 16, data, {1, 1, 1}, 0.5, 10));
    const Volume s = readVolume(path("s2.nii"), nullptr, pick(2));
    EXPECT_EQ(s.type(), ScalarType::Float32);
    for (int64_t i = 0; i < s.voxelCount(); ++i)
        ASSERT_EQ(s.valueAt(i), 0.5 * seriesValue(i, 2, 0) + 10);
    // Bad NIfTI-2 headers: magic, vox_offset inside the header, truncated data.
    std::string bad = nifti2(d, 1, DT_UINT8, 8, std::string(105, 'x'));
    bad[5] = '1';
    writeFile(path("magic2.nii"), bad);
    expectInputError([&] { readVolume(path("magic2.nii")); }, {"magic2.nii", "NIfTI-2 magic"});
    bad = nifti2(d, 1, DT_UINT8, 8, std::string(105, 'x'));
    put<int64_t>(bad, 168, 352, !io::nativeIsLittleEndian());
    writeFile(path("off2.nii"), bad);
    expectInputError([&] { readVolume(path("off2.nii")); }, {"off2.nii", "vox_offset", "544"});
    writeFile(path("short2.nii"), nifti2(d, 1, DT_UINT8, 8, std::string(100, 'x')));
    expectInputError([&] { readVolume(path("short2.nii")); }, {"short2.nii", "truncated"});
    writeFile(path("hdr2.nii"), nifti2(d, 1, DT_UINT8, 8, "").substr(0, 400));
    expectInputError([&] { readVolume(path("hdr2.nii")); }, {"hdr2.nii", "NIfTI-2 header"});
}

TEST_F(VolumeFramesTest, NiftiNewScalarTypesAndTheirScaling) {
    const Dims d{4, 3, 2};
    // int32 scaled: float64 (float32 would round large values).
    const Volume i32 = seriesVolume(d, ScalarType::Int32, 0, 0);
    nifti_1_header h;
    std::string f = nifti1(d, 1, 1, DT_INT32, 32, bytesOf(i32));
    std::memcpy(&h, f.data(), sizeof h);
    h.scl_slope = 1000;
    h.scl_inter = 0.5f;
    std::memcpy(&f[0], &h, sizeof h);
    writeFile(path("i32s.nii"), f);
    const Volume s = readNifti(path("i32s.nii"));
    EXPECT_EQ(s.type(), ScalarType::Float64);
    for (int64_t i = 0; i < s.voxelCount(); ++i)
        ASSERT_EQ(s.valueAt(i), 1000.0 * i32.valueAt(i) + 0.5);
}

// ================================= MetaImage =================================

TEST_F(VolumeFramesTest, MetaImageFramesAndChannels) {
    const Dims d{5, 3, 2};
    auto header = [&](const std::string& extra, const std::string& type, int ndims) {
        std::ostringstream h;
        h << "ObjectType = Image\nNDims = " << ndims << "\nBinaryData = True\n"
          << "BinaryDataByteOrderMSB = False\nDimSize = 5 3 2" << (ndims == 4 ? " 3" : "")
          << "\nElementSpacing = 1 1 1" << (ndims == 4 ? " 1" : "") << "\nElementType = " << type
          << "\n"
          << extra << "ElementDataFile = LOCAL\n";
        return h.str();
    };
    // NDims = 4: three frames, plain and compressed.
    const std::string frames = seriesBytes(d, ScalarType::Float64, 3, 1, false);
    writeFile(path("f.mha"), header("", "MET_DOUBLE", 4) + frames);
    writeFile(path("fz.mha"), header("CompressedData = True\n", "MET_DOUBLE", 4) + zlib(frames));
    for (const char* name : {"f.mha", "fz.mha"}) {
        SCOPED_TRACE(name);
        for (int64_t f = 0; f < 3; ++f) {
            ReadInfo info;
            expectVolume(readVolume(path(name), nullptr, pick(f), &info),
                         seriesVolume(d, ScalarType::Float64, f, 0));
            EXPECT_EQ(info.frames, 3);
        }
        expectInputError([&] { readVolume(path(name), nullptr, pick(3)); },
                         {name, "frame 3", "3 frames"});
    }
    // Interleaved channels, frames too.
    const std::string chans = seriesBytes(d, ScalarType::Int8, 3, 4, true);
    writeFile(path("c.mha"), header("ElementNumberOfChannels = 4\n", "MET_CHAR", 4) + chans);
    for (int64_t f = 0; f < 3; ++f)
        for (int64_t c = 0; c < 4; ++c) {
            ReadInfo info;
            expectVolume(readMetaImage(path("c.mha"), pick(f, c), &info),
                         seriesVolume(d, ScalarType::Int8, f, c));
            EXPECT_EQ(info.components, 4);
        }
    expectInputError([&] { readMetaImage(path("c.mha"), pick(0, 4)); },
                     {"c.mha", "component 4", "4 components"});
    // The data must hold every frame.
    writeFile(path("short.mha"), header("", "MET_DOUBLE", 4) + frames.substr(0, frames.size() - 8));
    expectInputError([&] { readVolume(path("short.mha")); }, {"short.mha", "truncated"});
    // uint32 and int32.
    for (auto [t, name] :
         {std::pair{ScalarType::UInt32, "MET_UINT"}, std::pair{ScalarType::Int32, "MET_INT"}}) {
        const Volume v = seriesVolume(d, t, 0, 0);
        writeFile(path("i.mha"), header("", name, 3) + bytesOf(v));
        expectVolume(readVolume(path("i.mha")), v);
    }
}

// ================================= NaN as "no data" =================================

TEST_F(VolumeFramesTest, NanIsFilledWithTheMinimumAndCountedOrRefused) {
    const Dims d{4, 4, 4};
    for (ScalarType t : {ScalarType::Float32, ScalarType::Float64}) {
        SCOPED_TRACE(scalarName(t));
        Volume v(d, t);
        for (int64_t i = 0; i < v.voxelCount(); ++i) v.setValueAt(i, 10 + double(i % 17));
        for (int64_t z = 0; z < 2; ++z)
            for (int64_t y = 0; y < 2; ++y)
                for (int64_t x = 0; x < 3; ++x)
                    v.setValueAt(v.index(x, y, z), std::numeric_limits<double>::quiet_NaN());
        // The finite minimum over the rest.
        double lo = 1e300;
        for (int64_t i = 0; i < v.voxelCount(); ++i)
            if (!std::isnan(v.valueAt(i))) lo = std::min(lo, v.valueAt(i));
        Volume filled = v;
        for (int64_t i = 0; i < v.voxelCount(); ++i)
            if (std::isnan(v.valueAt(i))) filled.setValueAt(i, lo);
        filled.updateRange();
        writeNrrd(path("nan.nrrd"), v);
        ReadInfo info;
        const Volume got = readVolume(path("nan.nrrd"), nullptr, ReadOptions{}, &info);
        EXPECT_EQ(info.nanVoxels, 12);
        expectVolume(got, filled);
        EXPECT_EQ(got.rangeMin(), lo);
        ReadOptions refuse;
        refuse.nan = NanPolicy::Refuse;
        expectInputError([&] { readVolume(path("nan.nrrd"), nullptr, refuse); },
                         {"nan.nrrd", "NaN at voxel (0, 0, 0)"});
        // Inf stays refused.
        v.setValueAt(63, std::numeric_limits<double>::infinity());
        writeNrrd(path("inf.nrrd"), v);
        expectInputError([&] { readVolume(path("inf.nrrd")); }, {"inf.nrrd", "Inf"});
    }
    // Every reader: raw, NIfTI, MetaImage.
    Volume v(d, ScalarType::Float32);
    for (int64_t i = 0; i < v.voxelCount(); ++i) v.setValueAt(i, double(i));
    v.setValueAt(0, std::nan(""));
    v.setValueAt(5, std::nan(""));
    writeRaw(path("nan.raw"), v);
    RawLayout raw;
    raw.dims = d;
    raw.type = ScalarType::Float32;
    ReadInfo info;
    Volume r = readVolume(path("nan.raw"), &raw, ReadOptions{}, &info);
    EXPECT_EQ(info.nanVoxels, 2);
    EXPECT_EQ(r.valueAt(0), 1);
    EXPECT_EQ(r.valueAt(5), 1);
    EXPECT_EQ(r.rangeMin(), 1);
    writeFile(path("nan.nii.gz"), gzip(nifti1(d, 1, 1, DT_FLOAT32, 32, bytesOf(v))));
    info = ReadInfo{};
    r = readVolume(path("nan.nii.gz"), nullptr, ReadOptions{}, &info);
    EXPECT_EQ(info.nanVoxels, 2);
    EXPECT_EQ(r.valueAt(5), 1);
    writeFile(path("nan.mha"),
              "NDims = 3\nDimSize = 4 4 4\nElementType = MET_FLOAT\nElementDataFile = LOCAL\n" +
                  bytesOf(v));
    info = ReadInfo{};
    r = readVolume(path("nan.mha"), nullptr, ReadOptions{}, &info);
    EXPECT_EQ(info.nanVoxels, 2);
    // All NaN: range {0, 0}, every voxel 0.
    Volume all(d, ScalarType::Float64);
    for (int64_t i = 0; i < all.voxelCount(); ++i) all.setValueAt(i, std::nan(""));
    EXPECT_EQ(all.fillNan(), 64);
    EXPECT_EQ(all.rangeMin(), 0);
    EXPECT_EQ(all.rangeMax(), 0);
    EXPECT_EQ(all.valueAt(17), 0);
}

TEST_F(VolumeFramesTest, RawAndDenHaveOneFrame) {
    Volume v({2, 2, 2}, ScalarType::UInt8);
    writeRaw(path("one.raw"), v);
    RawLayout raw;
    raw.dims = v.dims();
    expectInputError([&] { readVolume(path("one.raw"), &raw, pick(1)); },
                     {"one.raw", "frame 1", "has 1 frame", "expected 0)"});
}

// ============================ VolumeFile's boxes ============================

namespace {

// The voxels of `box` copied out of a whole volume.
Volume cropOf(const Volume& v, const Box& box) {
    const Dims n = box.size();
    Volume out(n, v.type(), v.spacing());
    for (int64_t z = 0; z < n[2]; ++z)
        for (int64_t y = 0; y < n[1]; ++y)
            for (int64_t x = 0; x < n[0]; ++x)
                out.setValueAt((z * n[1] + y) * n[0] + x,
                               v.value(box.begin[0] + x, box.begin[1] + y, box.begin[2] + z));
    out.updateRange();
    return out;
}

// Every frame and component of `name` read a box at a time equals the same box of readVolume;
// readsInPlace() as expected.
void expectBoxesOfEveryFrame(const std::string& file, int64_t frames, int64_t components,
                             bool inPlace) {
    SCOPED_TRACE(file);
    for (int64_t f = 0; f < frames; ++f)
        for (int64_t c = 0; c < components; ++c) {
            const Volume whole = readVolume(file, nullptr, pick(f, c));
            const VolumeFile vf = VolumeFile::open(file, nullptr, pick(f, c));
            EXPECT_EQ(vf.readsInPlace(), inPlace);
            EXPECT_EQ(vf.dims(), whole.dims());
            EXPECT_EQ(vf.info().frames, frames);
            EXPECT_EQ(vf.info().components, components);
            const Dims& d = whole.dims();
            for (const Box& box :
                 {Box{{0, 0, 0}, {d[0], d[1], d[2]}}, Box{{1, 1, d[2] / 2}, {d[0], d[1] - 1, d[2]}},
                  Box{{0, 1, 0}, {d[0] - 1, 2, 1}}})
                expectVolume(vf.readBox(box), cropOf(whole, box));
        }
}

}  // namespace

TEST_F(VolumeFramesTest, VolumeFileReadsBoxesOfEachFrameAndComponentInPlace) {
    const Dims d{6, 5, 4};
    // NRRD: a time axis, a vector axis (interleaved), and gzip (read whole).
    const std::string hdr =
        "NRRD0005\ntype: short\ndimension: 5\nsizes: 2 6 5 4 3\nkinds: list "
        "space space space time\nendian: big\n";
    const std::string data =
        swappedBytes(seriesBytes(d, ScalarType::Int16, 3, 2, true), 2);  // written big endian
    writeFile(path("five.nrrd"), hdr + "encoding: raw\n\n" + data);
    writeFile(path("fivegz.nrrd"), hdr + "encoding: gzip\n\n" + gzip(data));
    writeFile(path("detached.nhdr"), hdr + "encoding: raw\nbyte skip: 3\ndata file: five.bin\n");
    writeFile(path("five.bin"), "abc" + data);
    expectBoxesOfEveryFrame(path("five.nrrd"), 3, 2, true);
    expectBoxesOfEveryFrame(path("detached.nhdr"), 3, 2, true);
    expectBoxesOfEveryFrame(path("fivegz.nrrd"), 3, 2, false);
    // NIfTI-1 frames and components (blocks), NIfTI-2 big endian, gzip and scaled (read whole).
    const std::string nd = seriesBytes(d, ScalarType::Float32, 4, 2, false);
    writeFile(path("ts.nii"), nifti1(d, 4, 2, DT_FLOAT32, 32, nd, {2, 2, 3}));
    writeFile(path("ts.nii.gz"), gzip(nifti1(d, 4, 2, DT_FLOAT32, 32, nd, {2, 2, 3})));
    const std::string n2 = swappedBytes(seriesBytes(d, ScalarType::UInt16, 2, 1, false), 2);
    writeFile(path("big.nii"), nifti2(d, 2, DT_UINT16, 16, n2, {1, 1, 1}, 0, 0, true));
    writeFile(path("scaled.nii"), nifti2(d, 2, DT_UINT16, 16, n2, {1, 1, 1}, 2, 1, true));
    expectBoxesOfEveryFrame(path("ts.nii"), 4, 2, true);
    expectBoxesOfEveryFrame(path("ts.nii.gz"), 4, 2, false);
    expectBoxesOfEveryFrame(path("big.nii"), 2, 1, true);
    expectBoxesOfEveryFrame(path("scaled.nii"), 2, 1, false);
    // MetaImage: frames with interleaved channels, big endian; compressed (read whole).
    const std::string mh =
        "ObjectType = Image\nNDims = 4\nBinaryData = True\n"
        "BinaryDataByteOrderMSB = True\nDimSize = 6 5 4 3\nElementType = "
        "MET_SHORT\nElementNumberOfChannels = 2\n";
    writeFile(path("c.mha"), mh + "ElementDataFile = LOCAL\n" + data);
    writeFile(path("cz.mha"), mh + "CompressedData = True\nElementDataFile = LOCAL\n" + zlib(data));
    expectBoxesOfEveryFrame(path("c.mha"), 3, 2, true);
    expectBoxesOfEveryFrame(path("cz.mha"), 3, 2, false);
    // A box past the volume names the file and the dims.
    expectInputError(
        [&] {
            VolumeFile::open(path("c.mha")).readBox(Box{{0, 0, 0}, {6, 5, 5}});
        },
        {"c.mha", "not within the volume's 6x5x4"});
}

// NaN in a box is kept (the renderer takes it as the whole range's low end) and left out of
// the box's range; Inf is refused naming the file and the box.
TEST_F(VolumeFramesTest, VolumeFileBoxesKeepNanAndRefuseInf) {
    const Dims d{4, 3, 5};
    Volume v = seriesVolume(d, ScalarType::Float32, 0, 0);
    reinterpret_cast<float*>(v.bytes())[v.index(1, 1, 4)] = std::nanf("");
    writeNrrd(path("nan.nrrd"), v);
    const VolumeFile f = VolumeFile::open(path("nan.nrrd"));
    const Volume b = f.readBox(Box{{0, 0, 3}, {4, 3, 5}});
    EXPECT_TRUE(std::isnan(b.value(1, 1, 1)));
    double lo = 1e9, hi = -1e9;
    for (int64_t z = 3; z < 5; ++z)
        for (int64_t y = 0; y < 3; ++y)
            for (int64_t x = 0; x < 4; ++x)
                if (!std::isnan(v.value(x, y, z))) {
                    lo = std::min(lo, v.value(x, y, z));
                    hi = std::max(hi, v.value(x, y, z));
                }
    EXPECT_EQ(b.rangeMin(), lo);
    EXPECT_EQ(b.rangeMax(), hi);
    reinterpret_cast<float*>(v.bytes())[v.index(1, 1, 4)] = std::numeric_limits<float>::infinity();
    writeNrrd(path("inf.nrrd"), v);
    expectInputError(
        [&] {
            VolumeFile::open(path("inf.nrrd")).readBox(Box{{0, 0, 3}, {4, 3, 5}});
        },
        {"inf.nrrd", "box [0, 4) x [0, 3) x [3, 5)"});
}
