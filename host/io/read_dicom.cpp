// DICOM series reader (GDCM).
//
// A folder (or one file of it: then the files of its folder with the same SeriesInstanceUID)
// becomes one volume. Two passes: the headers of every file are read first (GDCM up to the
// pixel data), checked and sorted, and only then is the volume allocated and each file's
// pixel data decoded (gdcm::ImageReader, any transfer syntax GDCM has a codec for).
//
// Files of a folder: the regular files with the DICM magic at byte 128 or the extension .dcm;
// those without Rows (DICOMDIR, structured reports) are skipped. A multi-frame file gives one
// slice per frame (NumberOfFrames), its positions from the per-frame functional groups
// (PlanePositionSequence) where present. Slices are sorted along the slice normal (the cross
// product of ImageOrientationPatient's row and column directions) by the projection of
// ImagePositionPatient; spacing x, y from PixelSpacing (column, row spacing), z from the
// positions (evenly spaced within a relative 1e-3). RescaleSlope/Intercept applied: float32
// where any slice's is not 1/0, else the stored type (uint8, uint16, int16). Refused, naming
// the files: mixed sizes or pixel formats, missing or duplicated positions, uneven spacing,
// differing orientations or pixel spacings, photometric interpretations other than
// MONOCHROME1/2, bits allocated other than 8 (unsigned) or 16, pixel data GDCM cannot decode,
// and files whose element structure is malformed (checked before GDCM parses a file: GDCM's
// assertions abort on some; see StructureCheck).
#include <gdcmAttribute.h>
#include <gdcmDataSet.h>
#include <gdcmFile.h>
#include <gdcmImage.h>
#include <gdcmImageHelper.h>
#include <gdcmImageReader.h>
#include <gdcmReader.h>
#include <gdcmSequenceOfItems.h>
#include <gdcmTrace.h>
#include <gdcmTransferSyntax.h>
#include <gdcmUIDs.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "fsw/error.hpp"
#include "fsw/volume_io.hpp"
#include "io/io_util.hpp"

namespace fsw {

namespace {

namespace fs = std::filesystem;

const gdcm::Tag kPixelData(0x7fe0, 0x0010);
const gdcm::Tag kRows(0x0028, 0x0010);
const gdcm::Tag kPhotometric(0x0028, 0x0004);
const gdcm::Tag kSeriesUid(0x0020, 0x000e);
const gdcm::Tag kPosition(0x0020, 0x0032);
const gdcm::Tag kOrientation(0x0020, 0x0037);
const gdcm::Tag kPixelSpacing(0x0028, 0x0030);
const gdcm::Tag kSliceThickness(0x0018, 0x0050);
const gdcm::Tag kSpacingBetweenSlices(0x0018, 0x0088);
const gdcm::Tag kRescaleIntercept(0x0028, 0x1052);
const gdcm::Tag kRescaleSlope(0x0028, 0x1053);
const gdcm::Tag kSharedGroups(0x5200, 0x9229);
const gdcm::Tag kPerFrameGroups(0x5200, 0x9230);

constexpr double kSpacingTolerance = 1e-3;   // relative, between slice distances
constexpr double kDuplicateDistance = 1e-4;  // mm along the normal: the same position
constexpr double kOrientationTolerance = 1e-4;

// GDCM reports its own warnings and errors on stderr; fsw reports its own.
void quietGdcm() {
    gdcm::Trace::WarningOff();
    gdcm::Trace::ErrorOff();
    gdcm::Trace::DebugOff();
}

// Runs `f`, which calls GDCM on `path`: GDCM throws std::exception and C strings on some
// malformed files; they become an InputError naming the file.
template <typename F>
auto withGdcm(const std::string& path, F&& f) -> decltype(f()) {
    try {
        return f();
    } catch (const InputError&) {
        throw;
    } catch (const std::exception& e) {
        io::fail(path, std::string("GDCM could not read the file (") + e.what() + ")");
    } catch (const char* m) {
        io::fail(path, std::string("GDCM could not read the file (") + (m ? m : "") + ")");
    }
}

// The text of an element (DS, IS, UI: trailing spaces and NULs removed); "" when absent.
std::string textOf(const gdcm::DataSet& ds, const gdcm::Tag& tag) {
    if (!ds.FindDataElement(tag)) return "";
    const gdcm::ByteValue* bv = ds.GetDataElement(tag).GetByteValue();
    if (!bv) return "";
    std::string s(bv->GetPointer(), bv->GetLength());
    while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
    return s;
}

// The element's dataset: `ds` itself, else the functional group macros of frame `frame`
// (per-frame first, then shared: each macro is a one-item sequence); nullptr when absent.
const gdcm::DataSet* holderOf(const gdcm::DataSet& ds, const gdcm::Tag& tag, unsigned frame) {
    if (ds.FindDataElement(tag)) return &ds;
    for (const gdcm::Tag& groups : {kPerFrameGroups, kSharedGroups}) {
        if (!ds.FindDataElement(groups)) continue;
        const auto sq = ds.GetDataElement(groups).GetValueAsSQ();
        if (!sq) continue;
        const unsigned item = groups == kPerFrameGroups ? frame + 1 : 1;
        if (item > sq->GetNumberOfItems()) continue;
        const gdcm::DataSet& group = sq->GetItem(item).GetNestedDataSet();
        for (auto it = group.Begin(); it != group.End(); ++it) {
            const gdcm::DataElement& macro = *it;
            const auto msq = macro.GetValueAsSQ();
            if (!msq || msq->GetNumberOfItems() < 1) continue;
            const gdcm::DataSet& inner = msq->GetItem(1).GetNestedDataSet();
            if (inner.FindDataElement(tag)) return &inner;
        }
    }
    return nullptr;
}

std::string tagName(const gdcm::Tag& tag) {
    static const std::map<gdcm::Tag, const char*> names = {
        {kPosition, "ImagePositionPatient (0020,0032)"},
        {kOrientation, "ImageOrientationPatient (0020,0037)"},
        {kPixelSpacing, "PixelSpacing (0028,0030)"},
        {kRescaleIntercept, "RescaleIntercept (0028,1052)"},
        {kRescaleSlope, "RescaleSlope (0028,1053)"},
        {kSliceThickness, "SliceThickness (0018,0050)"},
        {kSpacingBetweenSlices, "SpacingBetweenSlices (0018,0088)"}};
    const auto it = names.find(tag);
    std::ostringstream s;
    if (it != names.end())
        s << it->second;
    else
        s << tag;
    return s.str();
}

// A decimal string's `count` numbers (backslash-separated); empty when the element is absent.
std::vector<double> numbersOf(const std::string& what, const gdcm::DataSet& ds,
                              const gdcm::Tag& tag, unsigned frame, std::size_t count) {
    const gdcm::DataSet* holder = holderOf(ds, tag, frame);
    if (!holder) return {};
    const std::string text = textOf(*holder, tag);
    if (text.empty()) return {};
    std::vector<double> out;
    std::istringstream in(text);
    for (std::string tok; std::getline(in, tok, '\\');) {
        const std::string t = io::trim(tok);
        char* end = nullptr;
        const double d = std::strtod(t.c_str(), &end);
        if (t.empty() || *end != '\0' || !std::isfinite(d))
            io::fail(what, tagName(tag) + " is '" + text + "' (expected " + std::to_string(count) +
                               " finite numbers)");
        out.push_back(d);
    }
    if (out.size() != count)
        io::fail(what, tagName(tag) + " is '" + text + "' (expected " + std::to_string(count) +
                           " numbers separated by '\\')");
    return out;
}

// ---- The file's element structure, checked before GDCM parses it ----
//
// GDCM (Debian's build keeps its assertions) aborts the process on some malformed files: a
// meta header or an element cut short, an element that starts the file without being one.
// So every file is walked here first, headers only: the preamble and DICM magic (or a file
// that starts with a group 0x0002, 0x0008 or 0x0800 element, as GDCM accepts), the file meta
// group, then every element of the data set in its transfer syntax: a known VR (explicit
// syntaxes), its value inside the file (or its sequence's item), sequences and encapsulated
// pixel data as items up to their delimiters, nesting at most kMaxDepth deep. Refused as an
// InputError naming the offset. A deflated data set (1.2.840.10008.1.2.1.99) is not walked.
enum class Syntax { ExplicitLE, ExplicitBE, ImplicitLE, Deflated };

constexpr int kMaxDepth = 12;

class StructureCheck {
  public:
    explicit StructureCheck(const std::string& path)
        : path_(path), size_(io::fileSize(path)), in_(path, std::ios::binary) {
        if (!in_) io::fail(path, "cannot open the file");
    }

    void run() {
        uint64_t at = 0;
        uint8_t magic[4] = {};
        std::string ts;
        bool meta = false;
        if (size_ >= 132 && read(128, magic, 4) && std::memcmp(magic, "DICM", 4) == 0) {
            at = 132;
            meta = true;
        } else {
            uint8_t t[2] = {};
            const bool readable = read(0, t, 2);
            const bool littleStart = (t[0] == 2 || t[0] == 8) && t[1] == 0;
            const bool bigStart = t[0] == 0 && t[1] == 8;
            if (!readable || (!littleStart && !bigStart))
                io::fail(path_,
                         "not a DICOM file (no DICM magic at byte 128 and no group 0x0002 "
                         "or 0x0008 element at its start)");
            meta = t[0] == 2;
        }
        if (meta) at = metaGroup(at, ts);
        Syntax syntax = Syntax::ExplicitLE;
        if (ts == "1.2.840.10008.1.2")
            syntax = Syntax::ImplicitLE;
        else if (ts == "1.2.840.10008.1.2.2")
            syntax = Syntax::ExplicitBE;
        else if (ts == "1.2.840.10008.1.2.1.99")
            return;  // deflated: GDCM inflates it
        else if (ts.empty())
            syntax = guess(at);
        rle_ = ts == "1.2.840.10008.1.2.5";
        elements(at, size_, syntax, 0, false);
    }

  private:
    struct Header {
        uint16_t group = 0, element = 0;
        char vr[3] = {};
        uint32_t length = 0;
        uint64_t value = 0;  // offset of the value
    };

    bool read(uint64_t at, void* dst, std::size_t n) {
        if (at > size_ || size_ - at < n) return false;
        in_.clear();
        in_.seekg(std::streamoff(at));
        return bool(in_.read(static_cast<char*>(dst), std::streamsize(n)));
    }

    [[noreturn]] void bad(uint64_t at, const std::string& what) {
        io::fail(path_, "malformed DICOM file: " + what + " at byte " + std::to_string(at));
    }

    static bool knownVr(const char* v) {
        static const char* const vrs[] = {"AE", "AS", "AT", "CS", "DA", "DS", "DT", "FD", "FL",
                                          "IS", "LO", "LT", "OB", "OD", "OF", "OL", "OV", "OW",
                                          "PN", "SH", "SL", "SQ", "SS", "ST", "SV", "TM", "UC",
                                          "UI", "UL", "UN", "UR", "US", "UT", "UV"};
        for (const char* k : vrs)
            if (v[0] == k[0] && v[1] == k[1]) return true;
        return false;
    }
    static bool longVr(const char* v) {
        static const char* const vrs[] = {"OB", "OD", "OF", "OL", "OV", "OW", "SQ",
                                          "SV", "UC", "UN", "UR", "UT", "UV"};
        for (const char* k : vrs)
            if (v[0] == k[0] && v[1] == k[1]) return true;
        return false;
    }

    // The elements GDCM reads for an image (gdcm::ImageHelper, gdcm::ImageReader) and those
    // fsw reads: GDCM asserts their VR is the dictionary's (gdcm::Attribute) and reads binary
    // values by their size. Their VR in explicit syntaxes ("" for any) and the size of one
    // binary value (0: text).
    struct Expected {
        uint16_t group, element;
        const char* vrs;  // allowed VRs, concatenated
        unsigned size;
    };
    static const Expected* expectedOf(uint16_t group, uint16_t element) {
        static const Expected table[] = {
            {0x0002, 0x0002, "UI", 0},   {0x0002, 0x0010, "UI", 0},   {0x0008, 0x0008, "CS", 0},
            {0x0008, 0x0016, "UI", 0},   {0x0008, 0x0018, "UI", 0},   {0x0008, 0x0060, "CS", 0},
            {0x0018, 0x0050, "DS", 0},   {0x0018, 0x0088, "DS", 0},   {0x0018, 0x1164, "DS", 0},
            {0x0018, 0x2010, "DS", 0},   {0x0020, 0x000D, "UI", 0},   {0x0020, 0x000E, "UI", 0},
            {0x0020, 0x0013, "IS", 0},   {0x0020, 0x0032, "DS", 0},   {0x0020, 0x0037, "DS", 0},
            {0x0020, 0x9113, "SQ", 0},   {0x0020, 0x9116, "SQ", 0},   {0x0028, 0x0002, "US", 2},
            {0x0028, 0x0004, "CS", 0},   {0x0028, 0x0006, "US", 2},   {0x0028, 0x0008, "IS", 0},
            {0x0028, 0x0009, "AT", 4},   {0x0028, 0x0010, "US", 2},   {0x0028, 0x0011, "US", 2},
            {0x0028, 0x0030, "DS", 0},   {0x0028, 0x0034, "IS", 0},   {0x0028, 0x0100, "US", 2},
            {0x0028, 0x0101, "US", 2},   {0x0028, 0x0102, "US", 2},   {0x0028, 0x0103, "US", 2},
            {0x0028, 0x0106, "USSS", 2}, {0x0028, 0x0107, "USSS", 2}, {0x0028, 0x0120, "USSS", 2},
            {0x0028, 0x1050, "DS", 0},   {0x0028, 0x1051, "DS", 0},   {0x0028, 0x1052, "DS", 0},
            {0x0028, 0x1053, "DS", 0},   {0x0028, 0x1054, "LO", 0},   {0x0028, 0x1101, "USSS", 2},
            {0x0028, 0x1102, "USSS", 2}, {0x0028, 0x1103, "USSS", 2}, {0x0028, 0x3000, "SQ", 0},
            {0x0028, 0x3002, "USSS", 2}, {0x0028, 0x9110, "SQ", 0},   {0x0028, 0x9145, "SQ", 0},
            {0x0054, 0x0081, "US", 2},   {0x3004, 0x000C, "DS", 0},   {0x5200, 0x9229, "SQ", 0},
            {0x5200, 0x9230, "SQ", 0}};
        for (const Expected& e : table)
            if (e.group == group && e.element == element) return &e;
        return nullptr;
    }

    void checkExpected(uint64_t at, const Header& h, Syntax s) {
        if (h.group == 0x0008 && h.element == 0x0010) {
            // RecognitionCode (ACR-NEMA, retired): gdcm::PixmapReader asserts it names ACR-NEMA.
            char v[9] = {};
            const bool ok =
                h.length != 0xFFFFFFFF && h.length >= 7 &&
                read(h.value, v, std::min<uint32_t>(h.length, 8)) &&
                (std::strncmp(v, "ACR-NEMA", 8) == 0 || std::strncmp(v, "ACRNEMA", 7) == 0 ||
                 std::strncmp(v, "MIPS 2.0", 8) == 0);
            if (!ok) bad(at, "RecognitionCode (0008,0010) not naming ACR-NEMA");
        }
        const Expected* e = expectedOf(h.group, h.element);
        if (!e) return;
        std::ostringstream tag;
        tag << "(" << std::hex << std::uppercase << std::setfill('0') << std::setw(4) << h.group
            << "," << std::setw(4) << h.element << ")";
        if (s != Syntax::ImplicitLE) {
            bool ok = false;
            for (const char* v = e->vrs; *v; v += 2)
                ok = ok || (v[0] == h.vr[0] && v[1] == h.vr[1]);
            if (!ok)
                bad(at, "element " + tag.str() + " of VR " + h.vr + " (expected " +
                            std::string(e->vrs, 2) + ")");
        }
        if (e->size && h.length != 0xFFFFFFFF && h.length % e->size != 0)
            bad(at, "element " + tag.str() + " of " + std::to_string(h.length) +
                        " bytes (expected a multiple of " + std::to_string(e->size) + ")");
        if (!e->size && e->vrs[0] != 'S' && h.length == 0xFFFFFFFF)
            bad(at, "element " + tag.str() + " of undefined length");
    }

    // The data set's syntax when no meta group names it (as GDCM guesses it).
    Syntax guess(uint64_t at) {
        uint8_t b[6] = {};
        if (!read(at, b, 6)) bad(at, "an element cut short");
        const char vr[3] = {char(b[4]), char(b[5]), 0};
        if (b[0] == 0 && b[1] == 8) {
            if (!knownVr(vr))
                io::fail(path_, "implicit VR big endian data set (not defined by DICOM)");
            return Syntax::ExplicitBE;
        }
        return knownVr(vr) ? Syntax::ExplicitLE : Syntax::ImplicitLE;
    }

    Header header(uint64_t at, uint64_t end, Syntax s) {
        Header h;
        uint8_t b[8];
        if (end < at || end - at < 8 || !read(at, b, 8)) bad(at, "an element cut short");
        const bool big = s == Syntax::ExplicitBE;
        h.group = big ? uint16_t(b[0] << 8 | b[1]) : uint16_t(b[1] << 8 | b[0]);
        h.element = big ? uint16_t(b[2] << 8 | b[3]) : uint16_t(b[3] << 8 | b[2]);
        const auto u32 = [&](const uint8_t* p) {
            return big ? uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | p[3]
                       : uint32_t(p[3]) << 24 | uint32_t(p[2]) << 16 | uint32_t(p[1]) << 8 | p[0];
        };
        if (s == Syntax::ImplicitLE || h.group == 0xFFFE) {
            h.length = u32(b + 4);
            h.value = at + 8;
            return h;
        }
        h.vr[0] = char(b[4]);
        h.vr[1] = char(b[5]);
        if (!knownVr(h.vr)) {
            std::ostringstream m;
            m << "unknown VR (bytes 0x" << std::hex << int(b[4]) << " 0x" << int(b[5]) << ")";
            bad(at + 4, m.str());
        }
        if (longVr(h.vr)) {
            uint8_t l[4];
            if (end - at < 12 || !read(at + 8, l, 4)) bad(at, "an element cut short");
            h.length = u32(l);
            h.value = at + 12;
        } else {
            h.length = big ? uint32_t(b[6] << 8 | b[7]) : uint32_t(b[7] << 8 | b[6]);
            h.value = at + 8;
        }
        return h;
    }

    // The file meta group (group 0x0002, explicit VR little endian, or implicit as GDCM also
    // reads it); `ts` its transfer syntax. Returns the offset after it.
    uint64_t metaGroup(uint64_t at, std::string& ts) {
        uint8_t b[6] = {};
        if (!read(at, b, 6)) bad(at, "a file meta group cut short");
        const char vr[3] = {char(b[4]), char(b[5]), 0};
        const Syntax s = knownVr(vr) ? Syntax::ExplicitLE : Syntax::ImplicitLE;
        while (at < size_) {
            uint8_t g[2];
            if (!read(at, g, 2) || !(g[0] == 2 && g[1] == 0)) break;
            const Header h = header(at, size_, s);
            checkExpected(at, h, s);
            if (h.length == 0xFFFFFFFF || h.length > size_ - h.value)
                bad(at, "a file meta element whose value does not fit in the file");
            if (h.element == 0x0010 && h.length <= 64) {
                ts.resize(h.length);
                if (h.length && !read(h.value, &ts[0], h.length)) bad(at, "an element cut short");
                while (!ts.empty() && (ts.back() == '\0' || ts.back() == ' ')) ts.pop_back();
            }
            at = h.value + h.length;
        }
        if (at >= size_) bad(at, "no data set after the file meta group");
        return at;
    }

    // The elements from `at` up to `end`, or up to the item delimiter (FFFE,E00D) when
    // `delimited`. Returns the offset after them (after the delimiter).
    uint64_t elements(uint64_t at, uint64_t end, Syntax s, int depth, bool delimited) {
        if (depth > kMaxDepth)
            bad(at, "sequences nested more than " + std::to_string(kMaxDepth) + " deep");
        while (at < end) {
            const Header h = header(at, end, s);
            if (h.group == 0xFFFE) {
                if (delimited && h.element == 0xE00D) {
                    if (h.length != 0) bad(at, "an item delimiter of non-zero length");
                    return h.value;
                }
                bad(at, "an item or delimiter outside a sequence");
            }
            checkExpected(at, h, s);
            const bool undefined = h.length == 0xFFFFFFFF;
            const bool pixelData = h.group == 0x7FE0 && h.element == 0x0010;
            const bool sq = s == Syntax::ImplicitLE || (h.vr[0] == 'S' && h.vr[1] == 'Q') ||
                            (h.vr[0] == 'U' && h.vr[1] == 'N');
            if (undefined) {
                if (pixelData && (s == Syntax::ImplicitLE || h.vr[0] == 'O')) {
                    at = fragments(h.value, end, s);
                } else if (sq) {
                    const Syntax inner = h.vr[0] == 'U' ? Syntax::ImplicitLE : s;
                    at = items(h.value, end, inner, depth + 1, true);
                } else {
                    bad(at, "an undefined length on a non-sequence element");
                }
                continue;
            }
            if (pixelData && depth == 0 && h.length > end - h.value) {
                // Pixel data cut short: refused by readHeader, naming the sizes.
                pixelDataCut_ = true;
                pixelDataLength_ = h.length;
                at = end;
                continue;
            }
            if (h.length > end - h.value)
                bad(at, "an element whose value does not fit in the file");
            const uint64_t next = h.value + h.length;
            if (!pixelData && h.length >= 8 && (sq || s == Syntax::ImplicitLE)) {
                // A sequence of defined length (or a value GDCM may read as one: implicit VR,
                // UN): its items.
                uint8_t t[4];
                const bool item = read(h.value, t, 4) && t[0] == 0xFE && t[1] == 0xFF &&
                                  t[2] == 0x00 && t[3] == 0xE0;
                const bool isSq = h.vr[0] == 'S' && h.vr[1] == 'Q';
                if (isSq || item) {
                    const Syntax inner = h.vr[0] == 'U' ? Syntax::ImplicitLE : s;
                    items(h.value, next, inner, depth + 1, false);
                }
            }
            at = next;
        }
        if (delimited) bad(at, "an item without its delimiter");
        return at;
    }

    // The items of a sequence from `at`: up to `end`, or up to the sequence delimiter
    // (FFFE,E0DD) when `delimited`.
    uint64_t items(uint64_t at, uint64_t end, Syntax s, int depth, bool delimited) {
        if (depth > kMaxDepth)
            bad(at, "sequences nested more than " + std::to_string(kMaxDepth) + " deep");
        const Syntax tags = s == Syntax::ExplicitBE ? Syntax::ExplicitBE : Syntax::ImplicitLE;
        while (at < end) {
            Header h = header(at, end, tags);
            if (h.group != 0xFFFE) bad(at, "a sequence holding something other than items");
            if (h.element == 0xE0DD && delimited) {
                if (h.length != 0) bad(at, "a sequence delimiter of non-zero length");
                return h.value;
            }
            if (h.element != 0xE000) bad(at, "a sequence holding something other than items");
            if (h.length == 0xFFFFFFFF) {
                at = elements(h.value, end, s, depth, true);
            } else {
                if (h.length > end - h.value) bad(at, "an item whose value does not fit");
                elements(h.value, h.value + h.length, s, depth, false);
                at = h.value + h.length;
            }
        }
        if (delimited) bad(at, "a sequence without its delimiter");
        return at;
    }

    // An RLE Lossless frame's header (PS3.5 G.3.1): 1 to 15 segments, the first at byte 64,
    // each after the one before and inside the fragment. gdcm::RLECodec divides by zero (SIGFPE)
    // on some that are not.
    void rleHeader(uint64_t at, uint32_t length) {
        uint8_t b[64];
        if (length < 64 || !read(at, b, 64)) bad(at, "an RLE frame without its 64-byte header");
        const auto u32 = [&](int k) {
            return uint32_t(b[4 * k]) | uint32_t(b[4 * k + 1]) << 8 | uint32_t(b[4 * k + 2]) << 16 |
                   uint32_t(b[4 * k + 3]) << 24;
        };
        const uint32_t n = u32(0);
        bool ok = n >= 1 && n <= 15 && u32(1) == 64;
        for (uint32_t k = 1; ok && k <= n; ++k)
            ok = u32(int(k)) < length && (k == 1 || u32(int(k)) > u32(int(k) - 1));
        if (!ok) bad(at, "an RLE frame header whose segment count or offsets are not valid");
        rleSegments_.push_back(n);
    }

    // Encapsulated pixel data: fragments of defined length up to the sequence delimiter.
    uint64_t fragments(uint64_t at, uint64_t end, Syntax s) {
        const Syntax tags = s == Syntax::ExplicitBE ? Syntax::ExplicitBE : Syntax::ImplicitLE;
        bool offsetTable = true;  // the first item: the basic offset table
        while (at < end) {
            const Header h = header(at, end, tags);
            if (h.group == 0xFFFE && h.element == 0xE0DD) {
                if (h.length != 0) bad(at, "a sequence delimiter of non-zero length");
                return h.value;
            }
            if (h.group != 0xFFFE || h.element != 0xE000 || h.length == 0xFFFFFFFF ||
                h.length > end - h.value)
                bad(at, "an encapsulated pixel data fragment that is not an item inside the file");
            if (rle_ && !offsetTable) rleHeader(h.value, h.length);
            offsetTable = false;
            at = h.value + h.length;
        }
        bad(at, "encapsulated pixel data without its sequence delimiter");
    }

  public:
    // The data set's PixelData (7FE0,0010) declares more bytes than the file holds: its length.
    bool pixelDataCut() const { return pixelDataCut_; }
    // RLE Lossless: the segment count of each frame (fragment) in the file's order.
    const std::vector<uint32_t>& rleSegments() const { return rleSegments_; }
    uint32_t pixelDataLength() const { return pixelDataLength_; }

  private:
    std::string path_;
    uint64_t size_;
    std::ifstream in_;
    bool pixelDataCut_ = false;
    bool rle_ = false;
    std::vector<uint32_t> rleSegments_;
    uint32_t pixelDataLength_ = 0;
};

// An unsigned short element (US) of the data set; `absent` when missing or empty. The
// structure check has made sure it is a US (explicit VR) of whole values.
template <uint16_t Group, uint16_t Element>
unsigned usValue(const gdcm::DataSet& ds, unsigned absent) {
    const gdcm::Tag tag(Group, Element);
    if (!ds.FindDataElement(tag) || ds.GetDataElement(tag).IsEmpty()) return absent;
    gdcm::Attribute<Group, Element> a;
    a.SetFromDataElement(ds.GetDataElement(tag));
    return a.GetValue();
}

// One file's header: what the series needs to sort, check and decode it.
struct FileHeader {
    std::string path;
    std::string seriesUid;
    unsigned columns = 0, rows = 0, frames = 1;
    unsigned bitsAllocated = 0, bitsStored = 0, pixelRepresentation = 0;
    std::string transferSyntax;  // name (UID)
    double frameSpacing = 0;     // SpacingBetweenSlices, else SliceThickness; 0 when absent
};

// One slice: a frame of a file, its position and rescale.
struct Slice {
    std::size_t file = 0;
    unsigned frame = 0;
    std::vector<double> position, orientation, pixelSpacing;
    double slope = 1, intercept = 0;
    double distance = 0;  // along the slice normal
};

std::string sliceName(const FileHeader& f, const Slice& s) {
    return f.frames > 1 ? f.path + " (frame " + std::to_string(s.frame + 1) + ")" : f.path;
}

std::string transferSyntaxName(const gdcm::TransferSyntax& ts) {
    const char* uid = ts.GetString();
    if (!uid) return "unknown";
    gdcm::UIDs u;
    const std::string name = u.SetFromUID(uid) && u.GetName() ? u.GetName() : "";
    return name.empty() ? std::string(uid) : name + " (" + uid + ")";
}

// The header of an image file; false for DICOM files that hold no image (no Rows).
bool readHeader(const std::string& path, FileHeader& h, gdcm::Reader& r) {
    StructureCheck structure(path);
    structure.run();
    r.SetFileName(path.c_str());
    // Up to the pixel data's value, which is left unread: the stream stops where it starts.
    if (!r.ReadUpToTag(kPixelData, {kPixelData}))
        io::fail(path, "not a readable DICOM file (GDCM could not parse its header)");
    const uint64_t fileBytes = io::fileSize(path);
    const std::size_t valueAt = r.GetStreamCurrentPosition();  // size_t(-1): past the end
    const uint64_t pixelBytes = valueAt <= fileBytes ? fileBytes - valueAt : 0;
    const gdcm::File& f = r.GetFile();
    const gdcm::DataSet& ds = f.GetDataSet();
    if (!ds.FindDataElement(kRows)) return false;
    h.path = path;
    h.seriesUid = textOf(ds, kSeriesUid);
    const gdcm::TransferSyntax ts = f.GetHeader().GetDataSetTransferSyntax();
    if (!ts.IsValid()) io::fail(path, "unknown transfer syntax (expected one GDCM can decode)");
    h.transferSyntax = transferSyntaxName(ts);
    std::vector<double> dz = numbersOf(path, ds, kSpacingBetweenSlices, 0, 1);
    if (dz.empty()) dz = numbersOf(path, ds, kSliceThickness, 0, 1);
    if (!dz.empty() && dz[0] > 0) h.frameSpacing = dz[0];
    const std::vector<unsigned> dims = gdcm::ImageHelper::GetDimensionsValue(f);
    h.columns = dims.size() > 0 ? dims[0] : 0;
    h.rows = dims.size() > 1 ? dims[1] : 0;
    h.frames = dims.size() > 2 ? dims[2] : 1;
    if (h.columns == 0 || h.rows == 0 || h.frames == 0) {
        std::ostringstream s;
        s << "Columns " << h.columns << ", Rows " << h.rows << ", NumberOfFrames " << h.frames
          << " (expected positive sizes)";
        io::fail(path, s.str());
    }
    // SamplesPerPixel and the PhotometricInterpretation's text read here, not by GDCM:
    // gdcm::ImageHelper asserts (aborts) on a SamplesPerPixel other than 1, 3 or 4 and on a
    // photometric interpretation it does not know.
    const unsigned spp = usValue<0x0028, 0x0002>(ds, 1);
    const std::string pi = io::trim(textOf(ds, kPhotometric));
    if (spp != 1 || (pi != "MONOCHROME1" && pi != "MONOCHROME2")) {
        std::ostringstream s;
        s << "unsupported PhotometricInterpretation "
          << (pi.empty() ? std::string("(none)") : pi.substr(0, 40)) << " with SamplesPerPixel "
          << spp
          << " (expected MONOCHROME1 or MONOCHROME2, 1 sample per pixel: colour images are "
             "not volumes)";
        io::fail(path, s.str());
    }
    // A BitsAllocated of 0 (or none) makes GDCM's pixel format assert on its BitsStored.
    const unsigned bitsAllocated = usValue<0x0028, 0x0100>(ds, 0);
    if (bitsAllocated == 0)
        io::fail(path,
                 "unsupported pixel format: BitsAllocated 0 or missing (expected 8-bit "
                 "unsigned or 16-bit signed or unsigned samples)");
    const gdcm::PixelFormat pf = gdcm::ImageHelper::GetPixelFormatValue(f);
    h.bitsAllocated = pf.GetBitsAllocated();
    h.bitsStored = pf.GetBitsStored();
    h.pixelRepresentation = pf.GetPixelRepresentation();
    const bool ok8 = h.bitsAllocated == 8 && h.pixelRepresentation == 0;
    const bool ok16 = h.bitsAllocated == 16;
    if (!(ok8 || ok16) || h.bitsStored == 0 || h.bitsStored > h.bitsAllocated) {
        std::ostringstream s;
        s << "unsupported pixel format: BitsAllocated " << h.bitsAllocated << ", BitsStored "
          << h.bitsStored << ", PixelRepresentation " << h.pixelRepresentation
          << " (expected 8-bit unsigned or 16-bit signed or unsigned samples)";
        io::fail(path, s.str());
    }
    // Uncompressed samples must be in the file, after the PixelData element's header, before
    // anything is allocated for them (GDCM reads a short value as zeros).
    const uint64_t need = uint64_t(h.columns) * h.rows * h.frames * (h.bitsAllocated / 8);
    if (!ts.IsEncapsulated() && pixelBytes < need) {
        std::ostringstream s;
        s << "truncated pixel data: " << h.columns << "x" << h.rows << "x" << h.frames
          << " samples of " << h.bitsAllocated << " bits need " << need
          << " bytes, the file has only " << pixelBytes << " after its PixelData (7FE0,0010) "
          << "header (of " << fileBytes << " bytes in all)";
        io::fail(path, s.str());
    }
    // RLE Lossless: a fragment per frame, a segment per byte of a sample.
    if (ts == gdcm::TransferSyntax::RLELossless) {
        const std::vector<uint32_t>& segments = structure.rleSegments();
        const bool ok = segments.size() == h.frames &&
                        std::all_of(segments.begin(), segments.end(),
                                    [&](uint32_t n) { return n == h.bitsAllocated / 8; });
        if (!ok) {
            std::ostringstream s;
            s << "RLE pixel data of " << segments.size() << " fragments (segments "
              << (segments.empty() ? 0 : segments.front()) << " in the first) for " << h.frames
              << " frames of " << h.bitsAllocated
              << "-bit samples (expected a fragment per frame, a segment per byte of a sample)";
            io::fail(path, s.str());
        }
    }
    // GDCM allocates the length the element declares, however short the file.
    if (structure.pixelDataCut()) {
        std::ostringstream s;
        s << "truncated pixel data: PixelData (7FE0,0010) declares " << structure.pixelDataLength()
          << " bytes, the file has only " << pixelBytes << " after its header";
        io::fail(path, s.str());
    }
    return true;
}

// The slices of a file: positions, orientation, spacing and rescale per frame.
std::vector<Slice> slicesOf(const FileHeader& h, std::size_t fileIndex, const gdcm::DataSet& ds) {
    // RescaleIntercept without RescaleSlope (DICOM has them together): gdcm::ImageHelper asserts
    // on the slope of 0 it then reads (found by fuzz_dicom).
    if (ds.FindDataElement(kRescaleIntercept) && !ds.FindDataElement(kRescaleSlope))
        io::fail(h.path,
                 "RescaleIntercept (0028,1052) without RescaleSlope (0028,1053) (expected both)");
    std::vector<Slice> out;
    for (unsigned k = 0; k < h.frames; ++k) {
        Slice s;
        s.file = fileIndex;
        s.frame = k;
        const std::string what =
            h.frames > 1 ? h.path + " (frame " + std::to_string(k + 1) + ")" : h.path;
        s.position = numbersOf(what, ds, kPosition, k, 3);
        s.orientation = numbersOf(what, ds, kOrientation, k, 6);
        s.pixelSpacing = numbersOf(what, ds, kPixelSpacing, k, 2);
        if (const auto v = numbersOf(what, ds, kRescaleSlope, k, 1); !v.empty()) s.slope = v[0];
        if (const auto v = numbersOf(what, ds, kRescaleIntercept, k, 1); !v.empty())
            s.intercept = v[0];
        if (s.slope == 0)
            io::fail(what, "RescaleSlope (0028,1053) is 0 (expected a non-zero factor)");
        out.push_back(std::move(s));
    }
    return out;
}

// A classic multi-frame file with one position: frames stacked along the normal by
// SpacingBetweenSlices (or SliceThickness).
void stackFrames(const FileHeader& h, std::vector<Slice>& slices) {
    if (slices.size() < 2 || slices[0].position.empty()) return;
    for (std::size_t k = 1; k < slices.size(); ++k)
        if (slices[k].position != slices[0].position) return;  // own positions per frame
    if (h.frameSpacing == 0)
        io::fail(h.path,
                 "a multi-frame file whose frames share one ImagePositionPatient and no "
                 "SpacingBetweenSlices (0018,0088) (expected a position per frame or "
                 "the distance between frames)");
    const std::vector<double>& o = slices[0].orientation;
    if (o.size() != 6) return;  // refused later, naming the missing orientation
    const double n[3] = {o[1] * o[5] - o[2] * o[4], o[2] * o[3] - o[0] * o[5],
                         o[0] * o[4] - o[1] * o[3]};
    for (std::size_t k = 1; k < slices.size(); ++k)
        for (int a = 0; a < 3; ++a) slices[k].position[a] += double(k) * h.frameSpacing * n[a];
}

// The image files of a folder (DICM magic or .dcm), sorted by name.
std::vector<std::string> candidateFiles(const std::string& dir) {
    std::vector<std::string> out;
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        std::error_code e2;
        if (!it->is_regular_file(e2)) continue;
        const std::string p = it->path().string();
        if (io::isDicomFile(p)) out.push_back(p);
    }
    if (ec) io::fail(dir, "cannot list the folder (" + ec.message() + ")");
    std::sort(out.begin(), out.end());
    return out;
}

struct Series {
    std::vector<FileHeader> files;
    std::vector<Slice> slices;
};

// Reads the headers of `files`, keeping the images of the series `uid` (of every series when
// null: then more than one is refused, naming them).
Series readSeries(const std::string& where, const std::vector<std::string>& files,
                  const std::string* uid) {
    Series series;
    std::map<std::string, std::vector<std::string>> bySeries;  // uid -> files (one series only)
    for (const std::string& p : files) {
        gdcm::Reader r;
        FileHeader h;
        if (!withGdcm(p, [&] { return readHeader(p, h, r); })) continue;
        if (uid && h.seriesUid != *uid) continue;
        bySeries[h.seriesUid].push_back(p);
        std::vector<Slice> s =
            withGdcm(p, [&] { return slicesOf(h, series.files.size(), r.GetFile().GetDataSet()); });
        stackFrames(h, s);
        series.files.push_back(h);
        series.slices.insert(series.slices.end(), s.begin(), s.end());
    }
    if (series.files.empty())
        io::fail(where,
                 "no DICOM image files (expected files with the DICM magic or the "
                 "extension .dcm holding pixel data)");
    if (bySeries.size() > 1) {
        std::ostringstream s;
        s << "holds " << bySeries.size() << " DICOM series (";
        bool first = true;
        for (const auto& [u, fl] : bySeries) {
            s << (first ? "" : "; ") << "SeriesInstanceUID '" << u << "': " << fl.size()
              << " files, e.g. " << fl.front();
            first = false;
        }
        s << "); expected one: give a file of the series to read";
        io::fail(where, s.str());
    }
    return series;
}

// Same size and pixel format in every file.
void checkSameFormat(const std::string& where, const Series& series) {
    const FileHeader& a = series.files.front();
    for (const FileHeader& b : series.files) {
        if (b.columns != a.columns || b.rows != a.rows) {
            std::ostringstream s;
            s << "mixed image sizes in the series: " << a.path << " is " << a.columns << "x"
              << a.rows << " (Columns x Rows), " << b.path << " is " << b.columns << "x" << b.rows
              << " (expected every slice the same size)";
            io::fail(where, s.str());
        }
        if (b.bitsAllocated != a.bitsAllocated || b.pixelRepresentation != a.pixelRepresentation) {
            std::ostringstream s;
            s << "mixed pixel formats in the series: " << a.path << " has BitsAllocated "
              << a.bitsAllocated << ", PixelRepresentation " << a.pixelRepresentation << "; "
              << b.path << " has " << b.bitsAllocated << ", " << b.pixelRepresentation
              << " (expected one pixel format)";
            io::fail(where, s.str());
        }
    }
}

bool near(const std::vector<double>& a, const std::vector<double>& b, double tol, bool relative) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const double scale = relative ? std::max(std::abs(a[i]), std::abs(b[i])) : 1.0;
        if (std::abs(a[i] - b[i]) > tol * scale) return false;
    }
    return true;
}

std::string listOf(const std::vector<double>& v) {
    std::ostringstream s;
    for (std::size_t i = 0; i < v.size(); ++i) s << (i ? "\\" : "") << v[i];
    return s.str();
}

// Sorts the slices along the normal and returns the z spacing; refuses missing or duplicated
// positions, differing orientations or pixel spacings, uneven spacing.
double sortSlices(const std::string& where, Series& series) {
    std::vector<Slice>& sl = series.slices;
    const auto name = [&](const Slice& s) { return sliceName(series.files[s.file], s); };
    const Slice& first = sl.front();
    for (const Slice& s : sl) {
        if (!near(s.pixelSpacing, first.pixelSpacing, kSpacingTolerance, true))
            io::fail(where, "PixelSpacing (0028,0030) differs: " + listOf(first.pixelSpacing) +
                                " in " + name(first) + ", " + listOf(s.pixelSpacing) + " in " +
                                name(s) + " (expected one pixel spacing in the series)");
    }
    if (sl.size() == 1) {
        const double dz = series.files.front().frameSpacing;
        return dz > 0 ? dz : 1.0;
    }
    for (const Slice& s : sl) {
        if (s.position.empty())
            io::fail(where, name(s) +
                                " has no ImagePositionPatient (0020,0032) (expected a "
                                "position for every slice of a series of " +
                                std::to_string(sl.size()) + ")");
        if (s.orientation.empty())
            io::fail(where, name(s) +
                                " has no ImageOrientationPatient (0020,0037) (expected "
                                "the row and column directions to sort the slices)");
        if (!near(s.orientation, first.orientation, kOrientationTolerance, false))
            io::fail(where,
                     "ImageOrientationPatient (0020,0037) differs: " + listOf(first.orientation) +
                         " in " + name(first) + ", " + listOf(s.orientation) + " in " + name(s) +
                         " (expected parallel slices)");
    }
    const std::vector<double>& o = first.orientation;
    const double n[3] = {o[1] * o[5] - o[2] * o[4], o[2] * o[3] - o[0] * o[5],
                         o[0] * o[4] - o[1] * o[3]};
    if (!(std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) > 0.5))
        io::fail(where, "ImageOrientationPatient (0020,0037) " + listOf(o) + " in " + name(first) +
                            " (expected two orthogonal unit vectors)");
    for (Slice& s : sl)
        s.distance = s.position[0] * n[0] + s.position[1] * n[1] + s.position[2] * n[2];
    std::stable_sort(sl.begin(), sl.end(),
                     [](const Slice& a, const Slice& b) { return a.distance < b.distance; });
    const double step0 = sl[1].distance - sl[0].distance;
    for (std::size_t i = 0; i + 1 < sl.size(); ++i) {
        const double step = sl[i + 1].distance - sl[i].distance;
        if (step < kDuplicateDistance) {
            std::ostringstream s;
            s << "duplicated slice position: " << name(sl[i]) << " and " << name(sl[i + 1])
              << " both at ImagePositionPatient " << listOf(sl[i].position)
              << " (expected one slice per position)";
            io::fail(where, s.str());
        }
    }
    for (std::size_t i = 1; i + 1 < sl.size(); ++i) {
        const double step = sl[i + 1].distance - sl[i].distance;
        if (std::abs(step - step0) > kSpacingTolerance * step0) {
            std::ostringstream s;
            s << "uneven slice spacing: " << step0 << " between " << name(sl[0]) << " and "
              << name(sl[1]) << ", " << step << " between " << name(sl[i]) << " and "
              << name(sl[i + 1]) << " (expected evenly spaced slices within a relative "
              << kSpacingTolerance << "; a missing slice?)";
            io::fail(where, s.str());
        }
    }
    return (sl.back().distance - sl.front().distance) / double(sl.size() - 1);
}

// Stored sample k of a frame (masked to BitsStored, sign-extended for signed samples).
double storedValue(const FileHeader& h, const uint8_t* frame, std::size_t k) {
    if (h.bitsAllocated == 8) return frame[k];
    uint16_t u;
    std::memcpy(&u, frame + 2 * k, 2);
    const unsigned extra = h.bitsAllocated - h.bitsStored;
    if (h.pixelRepresentation == 0) return double(uint16_t(u << extra) >> extra);
    return double(int16_t(uint16_t(u << extra)) >> extra);
}

// Decodes a file's pixel data and copies each of its frames to its slice of the volume.
void readPixels(const FileHeader& h, const std::vector<std::size_t>& zOfFrame,
                const std::vector<Slice>& slices, Volume& v) {
    gdcm::ImageReader r;
    r.SetFileName(h.path.c_str());
    if (!r.Read())
        io::fail(h.path,
                 "GDCM could not read the pixel data (transfer syntax " + h.transferSyntax + ")");
    const gdcm::Image& image = r.GetImage();
    const std::size_t frameSamples = std::size_t(h.columns) * h.rows;
    const std::size_t frameBytes = frameSamples * (h.bitsAllocated / 8);
    if (image.GetBufferLength() != frameBytes * h.frames) {
        std::ostringstream s;
        s << "pixel data decodes to " << image.GetBufferLength() << " bytes (expected "
          << frameBytes * h.frames << ": " << h.columns << "x" << h.rows << "x" << h.frames
          << " samples of " << h.bitsAllocated << " bits)";
        io::fail(h.path, s.str());
    }
    std::vector<char> buf(image.GetBufferLength());
    if (!image.GetBuffer(buf.data()))
        io::fail(h.path, "GDCM cannot decode the pixel data (transfer syntax " + h.transferSyntax +
                             "; expected an uncompressed or a JPEG, "
                             "JPEG-LS, JPEG 2000 or RLE syntax)");
    const std::size_t outElem = scalarSize(v.type());
    uint8_t* out = v.bytes();
    for (unsigned k = 0; k < h.frames; ++k) {
        const std::size_t z = zOfFrame[k];
        const Slice& s = slices[z];
        const auto* frame = reinterpret_cast<const uint8_t*>(buf.data()) + k * frameBytes;
        uint8_t* dst = out + z * frameSamples * outElem;
        if (v.type() == ScalarType::Float32) {
            for (std::size_t i = 0; i < frameSamples; ++i) {
                const float f = float(storedValue(h, frame, i) * s.slope + s.intercept);
                std::memcpy(dst + 4 * i, &f, 4);
            }
        } else if (v.type() == ScalarType::UInt8) {
            std::memcpy(dst, frame, frameSamples);
        } else {
            for (std::size_t i = 0; i < frameSamples; ++i) {
                const auto u = uint16_t(int(storedValue(h, frame, i)));
                std::memcpy(dst + 2 * i, &u, 2);
            }
        }
    }
}

ScalarType outputType(const Series& series) {
    for (const Slice& s : series.slices)
        if (s.slope != 1 || s.intercept != 0) return ScalarType::Float32;
    const FileHeader& h = series.files.front();
    if (h.bitsAllocated == 8) return ScalarType::UInt8;
    return h.pixelRepresentation ? ScalarType::Int16 : ScalarType::UInt16;
}

}  // namespace

Volume readDicom(const std::string& path) {
    return readDicom(path, ReadOptions{});
}

Volume readDicom(const std::string& path, const ReadOptions& options, ReadInfo* info) {
    io::checkFrame(path, options, 1, 1, info);
    quietGdcm();
    std::error_code ec;
    const bool isDir = fs::is_directory(path, ec);
    Series series;
    if (isDir) {
        series = readSeries(path, candidateFiles(path), nullptr);
    } else {
        io::fileSize(path);
        gdcm::Reader r;
        FileHeader h;
        if (!withGdcm(path, [&] { return readHeader(path, h, r); }))
            io::fail(path,
                     "a DICOM file without pixel data (no Rows (0028,0010); expected an "
                     "image of a series)");
        std::string dir = fs::path(path).parent_path().string();
        if (dir.empty()) dir = ".";
        std::vector<std::string> files = candidateFiles(dir);
        if (std::find(files.begin(), files.end(), path) == files.end())
            files.push_back(path);  // neither .dcm nor the DICM magic, but read as DICOM
        series = readSeries(path, files, &h.seriesUid);
    }
    checkSameFormat(path, series);
    const double dz = sortSlices(path, series);

    const FileHeader& f0 = series.files.front();
    const Dims dims{int64_t(f0.columns), int64_t(f0.rows), int64_t(series.slices.size())};
    const ScalarType type = outputType(series);
    checkVolumeSize(dims, scalarSize(type), path);
    const std::vector<double>& ps = series.slices.front().pixelSpacing;
    const Vec3d spacing =
        io::sanitizeSpacing({ps.empty() ? 1.0 : ps[1], ps.empty() ? 1.0 : ps[0], dz});

    // z index of every frame of every file.
    std::vector<std::vector<std::size_t>> zOf(series.files.size());
    for (std::size_t i = 0; i < series.files.size(); ++i) zOf[i].resize(series.files[i].frames);
    for (std::size_t z = 0; z < series.slices.size(); ++z)
        zOf[series.slices[z].file][series.slices[z].frame] = z;

    Volume v(dims, type, spacing);
    for (std::size_t i = 0; i < series.files.size(); ++i)
        withGdcm(series.files[i].path,
                 [&] { readPixels(series.files[i], zOf[i], series.slices, v); });
    io::finishVolume(v, path, options, info);
    return v;
}

}  // namespace fsw
