// Writing DICOM files (GDCM) and TIFF stacks (OpenImageIO) from test volumes, for the
// DICOM and TIFF readers' tests and the CLI's.
#pragma once
// GDCM before OpenImageIO: OpenImageIO's headers leave glibc's bswap_32 undeclared for
// gdcmSwapper.txx.
#include <gdcmDataElement.h>
#include <gdcmImage.h>
#include <gdcmImageChangeTransferSyntax.h>
#include <gdcmImageWriter.h>
#include <gdcmReader.h>
#include <gdcmTrace.h>
#include <gdcmUIDGenerator.h>
#include <gdcmWriter.h>
// (after GDCM)
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include "fsw/error.hpp"
#include "fsw/generators.hpp"
#include "fsw/volume.hpp"

namespace fsw::test {

// The message of the InputError fn throws (a test failure, and "", when it throws none).
inline std::string inputErrorOf(const std::function<void()>& fn) {
    try {
        fn();
    } catch (const InputError& e) {
        return e.what();
    }
    ADD_FAILURE() << "no InputError";
    return "";
}

// Marschner-Lobb (n^3, values in [0, 1]) quantized: round(v * 4000) as uint16, minus 2000 as
// int16, round(v * 250) as uint8; spacing `spacing`.
inline Volume quantizedMarschnerLobb(ScalarType type, int n = 16,
                                     const Vec3d& spacing = {1, 1, 1}) {
    const Volume f = MarschnerLobbField::standard(n).sample();
    Volume v(f.dims(), type, spacing);
    for (int64_t i = 0; i < f.voxelCount(); ++i) {
        const double x = f.valueAt(i);
        v.setValueAt(i, type == ScalarType::UInt8   ? std::round(x * 250)
                        : type == ScalarType::Int16 ? std::round(x * 4000) - 2000
                                                    : std::round(x * 4000));
    }
    v.updateRange();
    return v;
}

// One DICOM file: columns x rows x frames samples.
struct DicomImage {
    unsigned columns = 1, rows = 1, frames = 1;
    gdcm::PixelFormat format = gdcm::PixelFormat::UINT16;
    gdcm::PhotometricInterpretation::PIType photometric =
        gdcm::PhotometricInterpretation::MONOCHROME2;
    std::vector<char> samples;              // frames * rows * columns samples, x fastest
    std::array<double, 3> origin{0, 0, 0};  // ImagePositionPatient (of the first frame)
    std::array<double, 6> orientation{1, 0, 0, 0, 1, 0};
    std::array<double, 3> spacing{1, 1, 1};  // x (columns), y (rows), between frames
    double slope = 1, intercept = 0;
    std::string seriesUid;  // empty: GDCM makes one
    // SOP class: CT Image Storage for single frames; empty: GDCM's choice (multi-frame: the
    // multi-frame secondary capture with per-frame positions).
    std::string sopClass = "1.2.840.10008.5.1.4.1.1.2";
    gdcm::TransferSyntax::TSType syntax = gdcm::TransferSyntax::ExplicitVRLittleEndian;
};

// A single n x n frame of 16-bit samples, every byte 1 (the files the refusal tests edit).
inline DicomImage squareUint16Image(unsigned n) {
    DicomImage d;
    d.columns = d.rows = n;
    d.samples.assign(std::size_t(n) * n * 2, 1);
    return d;
}

inline void insertText(gdcm::DataSet& ds, const gdcm::Tag& tag, const std::string& text,
                       gdcm::VR vr) {
    gdcm::DataElement de(tag);
    std::string t = text;
    if (t.size() % 2) t += vr == gdcm::VR::UI ? '\0' : ' ';
    de.SetByteValue(t.data(), uint32_t(t.size()));
    de.SetVR(vr);
    ds.Replace(de);
}

// Reads a DICOM file, lets `edit` change its data set (and file) and writes it back.
inline void editDicom(const std::string& path, const std::function<void(gdcm::File&)>& edit) {
    gdcm::Reader r;
    r.SetFileName(path.c_str());
    ASSERT_TRUE(r.Read()) << path;
    gdcm::File& f = r.GetFile();
    edit(f);
    gdcm::Writer w;
    w.SetFile(f);
    w.SetFileName(path.c_str());
    ASSERT_TRUE(w.Write()) << path;
}

inline void writeDicom(const std::string& path, const DicomImage& d) {
    gdcm::Trace::WarningOff();
    gdcm::ImageWriter w;
    gdcm::Image& im = w.GetImage();
    im.SetNumberOfDimensions(d.frames > 1 ? 3 : 2);
    const unsigned dims[3] = {d.columns, d.rows, d.frames};
    im.SetDimensions(dims);
    im.SetPixelFormat(d.format);
    im.SetPhotometricInterpretation(d.photometric);
    im.SetOrigin(d.origin.data());
    im.SetSpacing(d.spacing.data());
    im.SetDirectionCosines(d.orientation.data());
    im.SetSlope(d.slope);
    im.SetIntercept(d.intercept);
    im.SetTransferSyntax(gdcm::TransferSyntax::ExplicitVRLittleEndian);
    gdcm::DataElement pixels(gdcm::Tag(0x7fe0, 0x0010));
    pixels.SetByteValue(d.samples.data(), uint32_t(d.samples.size()));
    im.SetDataElement(pixels);
    gdcm::DataSet& ds = w.GetFile().GetDataSet();
    if (!d.sopClass.empty()) insertText(ds, gdcm::Tag(0x0008, 0x0016), d.sopClass, gdcm::VR::UI);
    if (!d.seriesUid.empty()) insertText(ds, gdcm::Tag(0x0020, 0x000e), d.seriesUid, gdcm::VR::UI);
    if (d.syntax != gdcm::TransferSyntax::ExplicitVRLittleEndian) {
        gdcm::ImageChangeTransferSyntax change;
        change.SetTransferSyntax(d.syntax);
        change.SetInput(im);
        ASSERT_TRUE(change.Change()) << "GDCM cannot encode " << path;
        w.SetImage(change.GetOutput());
    }
    w.SetFileName(path.c_str());
    ASSERT_TRUE(w.Write()) << "GDCM could not write " << path;
    if (d.frames == 1) {
        // A 2D gdcm::Image keeps two origin coordinates (ImagePositionPatient's z is written
        // as 0): write the position itself.
        std::ostringstream ipp;
        ipp << std::setprecision(10) << d.origin[0] << '\\' << d.origin[1] << '\\' << d.origin[2];
        editDicom(path, [&](gdcm::File& f) {
            insertText(f.GetDataSet(), gdcm::Tag(0x0020, 0x0032), ipp.str(), gdcm::VR::DS);
        });
    }
}

// A fresh UID (series, study).
inline std::string newUid() {
    gdcm::UIDGenerator g;
    return g.Generate();
}

// The samples of slices [z0, z0 + n) of a volume, in its own type's bytes.
inline std::vector<char> sliceBytes(const Volume& v, int64_t z0, int64_t n = 1) {
    const std::size_t bytes = std::size_t(v.dims()[0] * v.dims()[1]) * scalarSize(v.type());
    const char* p = reinterpret_cast<const char*>(v.bytes()) + std::size_t(z0) * bytes;
    return std::vector<char>(p, p + bytes * std::size_t(n));
}

inline gdcm::PixelFormat pixelFormatOf(ScalarType t) {
    if (t == ScalarType::UInt8) return gdcm::PixelFormat::UINT8;
    if (t == ScalarType::Int16) return gdcm::PixelFormat::INT16;
    return gdcm::PixelFormat::UINT16;
}

// A single-frame image of slice z of `v` (uint8, uint16 or int16) at origin + z * dz * normal,
// normal = row x column direction of `orientation`.
inline DicomImage dicomSlice(const Volume& v, int64_t z, const std::array<double, 6>& orientation,
                             const std::array<double, 3>& origin, const std::string& seriesUid) {
    DicomImage d;
    d.columns = unsigned(v.dims()[0]);
    d.rows = unsigned(v.dims()[1]);
    d.format = pixelFormatOf(v.type());
    d.samples = sliceBytes(v, z);
    d.orientation = orientation;
    const double* o = orientation.data();
    const double n[3] = {o[1] * o[5] - o[2] * o[4], o[2] * o[3] - o[0] * o[5],
                         o[0] * o[4] - o[1] * o[3]};
    for (int a = 0; a < 3; ++a) d.origin[a] = origin[a] + double(z) * v.spacing()[2] * n[a];
    d.spacing = {v.spacing()[0], v.spacing()[1], v.spacing()[2]};
    d.seriesUid = seriesUid;
    return d;
}

// A TIFF page (or pages) of one channel.
struct TiffPage {
    int width = 1, height = 1, channels = 1;
    OIIO::TypeDesc type = OIIO::TypeDesc::UINT16;
    std::vector<char> samples;
};

inline TiffPage tiffSlice(const Volume& v, int64_t z) {
    TiffPage p;
    p.width = int(v.dims()[0]);
    p.height = int(v.dims()[1]);
    p.type = v.type() == ScalarType::UInt8     ? OIIO::TypeDesc::UINT8
             : v.type() == ScalarType::Int16   ? OIIO::TypeDesc::INT16
             : v.type() == ScalarType::Float32 ? OIIO::TypeDesc::FLOAT
                                               : OIIO::TypeDesc::UINT16;
    p.samples = sliceBytes(v, z);
    return p;
}

// Writes `pages` as one TIFF file (a subimage each).
inline void writeTiff(const std::string& path, const std::vector<TiffPage>& pages) {
    auto out = OIIO::ImageOutput::create(path);
    ASSERT_TRUE(out) << OIIO::geterror();
    for (std::size_t i = 0; i < pages.size(); ++i) {
        const TiffPage& p = pages[i];
        const OIIO::ImageSpec spec(p.width, p.height, p.channels, p.type);
        ASSERT_TRUE(out->open(
            path, spec, i == 0 ? OIIO::ImageOutput::Create : OIIO::ImageOutput::AppendSubimage))
            << out->geterror();
        ASSERT_TRUE(out->write_image(p.type, p.samples.data())) << out->geterror();
    }
    ASSERT_TRUE(out->close());
}

// Every slice of `v` as a page of one multi-page TIFF.
inline void writeTiffStack(const std::string& path, const Volume& v) {
    std::vector<TiffPage> pages;
    for (int64_t z = 0; z < v.dims()[2]; ++z) pages.push_back(tiffSlice(v, z));
    writeTiff(path, pages);
}

}  // namespace fsw::test
