// NRRD reader (.nrrd attached, .nhdr detached) on top of Teem.
//
// Before Teem sees the file, a small own pre-parse of the header checks the magic, the
// dimension, type, sizes (overflow and fsw::checkVolumeSize: Teem would otherwise try to
// allocate absurd sizes), the encoding and, for a detached header, that the data file exists.
// Teem then parses the header and reads the data (raw, ascii, hex, gzip and bzip2 encodings;
// endianness, byte and line skips, detached and multi-file data); its error text (biff) is
// condensed into the InputError. Exception: gzip data in a single file without skips is
// inflated by fsw itself after Teem has parsed the header (see readNrrd).
//
// Types: uchar, ushort, short and float are read as they are; signed char is widened to
// int16 and double narrowed to float32 (both common in the wild and converted without
// surprises); int, uint, (u)llong and block are refused with the list of supported types.
#include <teem/nrrd.h>

#include <cctype>
#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <set>
#include <sstream>
#include <vector>

#include "fsw/error.hpp"
#include "fsw/volume_io.hpp"
#include "io/io_util.hpp"

namespace fsw {

namespace {

using io::lower;
using io::trim;

constexpr std::size_t kMaxHeaderBytes = std::size_t(1) << 20;
// Longest ascii sample token accepted (Teem scans tokens into a fixed-size buffer).
constexpr std::size_t kMaxAsciiToken = 256;
const char* kSupportedTypes =
    "uchar/uint8, ushort/uint16, short/int16 or float (signed char and double are converted)";

// Fields with one value per axis (NRRD format spec), which must follow the dimension.
const std::set<std::string> kPerAxisFields = {
    "sizes",   "spacings",   "thicknesses", "axis mins", "axismins", "axis maxs",       "axismaxs",
    "centers", "centerings", "labels",      "units",     "kinds",    "space directions"};

struct NrrdHeader {
    int dimension = -1;
    int type = nrrdTypeUnknown;
    std::string typeText;
    std::vector<int64_t> sizes;
    int encoding = nrrdEncodingTypeRaw;
    std::string dataFile;        // as written; empty when attached
    std::string singleDataPath;  // the one data file (resolved), or the header when attached
    uint64_t headerEnd = 0;      // byte after the blank line that ends an attached header
};

// The condensed biff error of Teem's nrrd library: the innermost (last) messages, with the
// "[nrrd] function:" prefixes removed.
std::string teemError() {
    char* err = biffGetDone(NRRD);
    std::string all = err ? err : "";
    std::free(err);
    std::vector<std::string> lines;
    std::istringstream in(all);
    for (std::string line; std::getline(in, line);) {
        line = trim(line);
        if (line.empty()) continue;
        if (line.rfind("[", 0) == 0) {
            const auto close = line.find("] ");
            if (close != std::string::npos) line = line.substr(close + 2);
        }
        // Drop the "function:" that starts each message (it may stand alone).
        const auto colon = line.find(':');
        if (colon != std::string::npos && line.find(' ') > colon &&
            (colon + 1 == line.size() || line[colon + 1] == ' '))
            line = line.substr(colon + 1);
        line = trim(line);
        if (!line.empty()) lines.push_back(line);
    }
    if (lines.empty()) return "Teem reported an unknown error";
    // The last line is the root cause; the one before gives context unless it is generic.
    std::string msg = lines.back();
    if (lines.size() >= 2) {
        const std::string& prev = lines[lines.size() - 2];
        if (prev != msg && prev != "trouble" && prev.rfind("trouble reading", 0) != 0)
            msg = prev + ": " + msg;
    }
    return msg;
}

NrrdHeader preParse(const std::string& path) {
    const uint64_t fsize = io::fileSize(path);
    const std::vector<uint8_t> buf = io::readUpTo(path, 0, kMaxHeaderBytes);
    const std::string text(buf.begin(), buf.end());
    // The magic must be the whole first line: Teem reads the file as NRRD only then, and
    // otherwise tries its other formats (plain text, PNM, VTK), whose readers fsw does not
    // use (Teem's text reader leaks on a malformed line).
    std::string first = text.substr(0, text.find('\n'));
    if (!first.empty() && first.back() == '\r') first.pop_back();
    const bool magicOk = first.size() == 8 && first.compare(0, 7, "NRRD000") == 0 &&
                         first[7] >= '1' && first[7] <= '6';
    if (!magicOk) {
        std::string got = first.substr(0, 16);
        for (char& c : got)
            if (!std::isprint(static_cast<unsigned char>(c))) c = '?';
        io::fail(path, "not a NRRD file: bad magic '" + got +
                           "' (expected \"NRRD0001\".."
                           "\"NRRD0006\" alone on the first line)");
    }
    NrrdHeader h;
    std::size_t pos = text.find('\n');
    bool ended = false;
    bool haveType = false, haveSizes = false;
    int lineNo = 1;
    while (pos != std::string::npos && pos + 1 <= text.size()) {
        const std::size_t start = pos + 1;
        std::size_t eol = text.find('\n', start);
        if (eol == std::string::npos) {
            // Last line without newline: complete only if the whole file was read.
            if (fsize > text.size()) break;
            eol = text.size();
        }
        ++lineNo;
        std::string line = text.substr(start, eol - start);
        if (!line.empty() && line.back() == '\r') line.pop_back();
        pos = eol < text.size() ? eol : std::string::npos;
        if (line.empty()) {
            ended = true;
            h.headerEnd = eol + 1;
            break;
        }
        if (line[0] == '#') continue;
        if (line.find(":=") != std::string::npos) continue;  // key/value pair
        const auto colon = line.find(": ");
        if (colon == std::string::npos) {
            if (!h.dataFile.empty() && lower(h.dataFile).rfind("list", 0) == 0)
                continue;  // data file names after "data file: LIST"
            std::ostringstream s;
            s << "malformed NRRD header line " << lineNo << " '" << line.substr(0, 60)
              << "' (expected 'field: value')";
            io::fail(path, s.str());
        }
        const std::string field = lower(trim(line.substr(0, colon)));
        const std::string value = trim(line.substr(colon + 2));
        // Per-axis fields and a file list need the dimension: Teem refuses them before it,
        // leaking what it had begun to parse.
        if (h.dimension < 0 &&
            (kPerAxisFields.count(field) || ((field == "data file" || field == "datafile") &&
                                             lower(value).rfind("list", 0) == 0))) {
            std::ostringstream s;
            s << "'" << line.substr(0, 60) << "' on line " << lineNo
              << " comes before the 'dimension' field (expected dimension first)";
            io::fail(path, s.str());
        }
        if (field == "dimension") {
            char* end = nullptr;
            const long d = std::strtol(value.c_str(), &end, 10);
            if (end == value.c_str() || *end != '\0')
                io::fail(path, "dimension '" + value + "' is not a number (expected 3)");
            h.dimension = int(d);
        } else if (field == "type") {
            h.typeText = value;
            h.type = airEnumVal(nrrdType, value.c_str());
            haveType = true;
        } else if (field == "sizes") {
            std::istringstream in(value);
            for (std::string tok; in >> tok;) {
                char* end = nullptr;
                errno = 0;
                const long long n = std::strtoll(tok.c_str(), &end, 10);
                if (end == tok.c_str() || *end != '\0' || errno == ERANGE)
                    io::fail(path, "sizes: '" + tok +
                                       "' is not a valid size (expected positive integers)");
                h.sizes.push_back(int64_t(n));
            }
            haveSizes = true;
        } else if (field == "encoding") {
            h.encoding = airEnumVal(nrrdEncodingType, value.c_str());
            if (h.encoding == nrrdEncodingTypeUnknown || h.encoding == nrrdEncodingTypeZRL)
                io::fail(path, "unsupported encoding '" + value +
                                   "' (expected raw, gzip, bzip2, ascii or hex)");
            if (!nrrdEncodingArray[h.encoding]->available())
                io::fail(path, "encoding '" + value +
                                   "' is not available in this build of Teem (expected raw "
                                   "or gzip)");
        } else if (field == "data file" || field == "datafile") {
            h.dataFile = value;
        }
    }
    if (!ended && h.dataFile.empty() && fsize > text.size())
        io::fail(path, "NRRD header is longer than 1 MiB or lacks the blank line that ends it");
    // Teem reads past the end of its line buffer when the last name of a file list ends the
    // file without a newline.
    if (!ended && lower(h.dataFile).rfind("list", 0) == 0 && fsize == text.size() &&
        !text.empty() && text.back() != '\n')
        io::fail(path,
                 "the data file names after 'data file: LIST' do not end with a newline "
                 "(expected each name on a line of its own, the last one ended by a newline)");
    if (h.dimension < 0) io::fail(path, "NRRD header has no 'dimension' field (expected 3)");
    if (h.dimension != 3) {
        std::ostringstream s;
        s << "dimension is " << h.dimension << " (expected 3: only 3D scalar volumes are supported"
          << (h.dimension > 3 ? "; 4D, vector or multi-component data is not)" : ")");
        io::fail(path, s.str());
    }
    if (!haveType) io::fail(path, "NRRD header has no 'type' field");
    if (h.type == nrrdTypeUnknown)
        io::fail(path, "unknown type '" + h.typeText + "' (expected " + kSupportedTypes + ")");
    switch (h.type) {
        case nrrdTypeUChar:
        case nrrdTypeUShort:
        case nrrdTypeShort:
        case nrrdTypeFloat:
        case nrrdTypeChar:
        case nrrdTypeDouble:
            break;
        default:
            io::fail(path,
                     "unsupported type '" + h.typeText + "' (expected " + kSupportedTypes + ")");
    }
    if (!haveSizes) io::fail(path, "NRRD header has no 'sizes' field");
    if (h.sizes.size() != 3) {
        std::ostringstream s;
        s << "sizes has " << h.sizes.size() << " values (expected 3, one per dimension)";
        io::fail(path, s.str());
    }
    // Memory: the samples in the file's type (Teem's buffer) plus fsw's volume.
    const std::size_t inSize = nrrdTypeSize[h.type];
    const std::size_t outSize = h.type == nrrdTypeChar ? 2 : h.type == nrrdTypeDouble ? 4 : inSize;
    checkVolumeSize({h.sizes[0], h.sizes[1], h.sizes[2]}, inSize + outSize, path);

    if (!h.dataFile.empty()) {
        // A single file name (not LIST and not a "format min max step" pattern): check it.
        std::istringstream in(h.dataFile);
        std::vector<std::string> toks;
        for (std::string t; in >> t;) toks.push_back(t);
        if (toks.size() == 1 && lower(toks[0]) != "list") {
            const std::string data = io::resolveRelative(path, toks[0]);
            if (toks[0] != "-") {  // "-": standard input, left to Teem
                h.singleDataPath = data;
                try {
                    io::fileSize(data);
                } catch (const InputError& e) {
                    const std::string why = io::reasonOf(e, data);
                    if (why == "file not found")
                        io::fail(path, "detached data file '" + toks[0] +
                                           "' (field 'data file') "
                                           "not found at " +
                                           data);
                    io::fail(path, "detached data file '" + toks[0] + "' (field 'data file') at " +
                                       data + " " + why);
                }
            }
        }
    } else if (io::hasSuffix(path, ".nhdr")) {
        io::fail(path,
                 "detached NRRD header has no 'data file' field (expected the name of "
                 "the data file)");
    } else {
        h.singleDataPath = path;
    }
    return h;
}

template <typename T>
T readAs(const void* p, std::size_t i) {
    T v;
    std::memcpy(&v, static_cast<const uint8_t*>(p) + i * sizeof(T), sizeof(T));
    return v;
}

[[noreturn]] void failTeem(const std::string& path) {
    const std::string why = teemError();
    const char* hint = "";
    const std::string lw = lower(why);
    for (const char* sign : {"fread", "got only", "received", "eof", "premature", "parse element"})
        if (lw.find(sign) != std::string::npos) hint = " (truncated or corrupt data?)";
    io::fail(path, "Teem could not read the NRRD file: " + why + hint);
}

struct NrrdGuard {
    Nrrd* nrrd = nrrdNew();
    NrrdIoState* nio = nrrdIoStateNew();
    ~NrrdGuard() {
        nrrdIoStateNix(nio);
        nrrdNuke(nrrd);
    }
};

}  // namespace

Volume readNrrd(const std::string& path) {
    const NrrdHeader h = preParse(path);
    const bool ascii = h.encoding == nrrdEncodingTypeAscii;
    if ((ascii || h.encoding == nrrdEncodingTypeGzip) && !h.singleDataPath.empty()) {
        const std::string& dataPath = h.singleDataPath;
        const uint64_t offset = dataPath == path ? h.headerEnd : 0;
        const uint64_t fsize = io::fileSize(dataPath);
        const uint64_t avail = fsize > offset ? fsize - offset : 0;
        const std::string what =
            dataPath == path ? std::string("data") : "data file " + dataPath + ": data";
        if (!ascii) {
            const uint64_t expected = uint64_t(h.sizes[0]) * uint64_t(h.sizes[1]) *
                                      uint64_t(h.sizes[2]) * nrrdTypeSize[h.type];
            io::checkInflatable(path, avail, expected, "gzip " + what);
        } else {
            // Teem scans each ascii token into a fixed buffer: refuse long tokens first.
            const std::vector<uint8_t> text = io::readUpTo(dataPath, offset, std::size_t(avail));
            std::size_t run = 0, at = 0;
            for (std::size_t i = 0; i < text.size(); ++i) {
                const unsigned char c = text[i];
                if (std::isspace(c)) {  // what ends a scanf %s token
                    run = 0;
                } else if (++run > kMaxAsciiToken) {
                    at = i + 1 - run;
                    std::ostringstream s;
                    s << "ascii " << what << ": a token at byte " << offset + at
                      << " is longer than " << kMaxAsciiToken
                      << " characters (expected numbers separated by white space)";
                    io::fail(path, s.str());
                }
            }
        }
    } else if (ascii) {
        io::fail(path,
                 "encoding 'ascii' with several data files or standard input is not "
                 "supported (expected a single data file)");
    }

    // gzip data in one file without line/byte skips (the common case) is inflated here:
    // Teem parses the header only (skipData). Teem's own gzip reader leaks its zlib state
    // when a stream ends early, and ours gives the exact expected/actual byte counts.
    bool ownGzip = h.encoding == nrrdEncodingTypeGzip && !h.singleDataPath.empty();
    NrrdGuard t;
    t.nio->skipData = ownGzip ? AIR_TRUE : AIR_FALSE;
    if (nrrdLoad(t.nrrd, path.c_str(), t.nio)) failTeem(path);
    if (ownGzip && (t.nio->lineSkip != 0 || t.nio->byteSkip != 0 ||
                    (t.nio->dataFNArr && t.nio->dataFNArr->len > 1))) {
        ownGzip = false;  // unusual layout: let Teem read the data after all
        nrrdNuke(t.nrrd);
        nrrdIoStateNix(t.nio);
        t.nrrd = nrrdNew();
        t.nio = nrrdIoStateNew();
        if (nrrdLoad(t.nrrd, path.c_str(), t.nio)) failTeem(path);
    }
    const Nrrd* nrrd = t.nrrd;
    if (nrrd->dim != 3) {
        std::ostringstream s;
        s << "dimension is " << nrrd->dim << " (expected 3)";
        io::fail(path, s.str());
    }
    const Dims dims{int64_t(nrrd->axis[0].size), int64_t(nrrd->axis[1].size),
                    int64_t(nrrd->axis[2].size)};
    ScalarType out = ScalarType::UInt8;
    switch (nrrd->type) {
        case nrrdTypeUChar:
            out = ScalarType::UInt8;
            break;
        case nrrdTypeUShort:
            out = ScalarType::UInt16;
            break;
        case nrrdTypeShort:
        case nrrdTypeChar:
            out = ScalarType::Int16;
            break;
        case nrrdTypeFloat:
        case nrrdTypeDouble:
            out = ScalarType::Float32;
            break;
        default:
            io::fail(path, std::string("unsupported type '") + airEnumStr(nrrdType, nrrd->type) +
                               "' (expected " + kSupportedTypes + ")");
    }
    checkVolumeSize(dims, scalarSize(out), path);

    Vec3d spacing{1, 1, 1};
    for (int a = 0; a < 3; ++a) {
        const NrrdAxisInfo& ax = nrrd->axis[a];
        double s = std::nan("");
        if (nrrd->spaceDim > 0 && !std::isnan(ax.spaceDirection[0]))
            s = nrrdSpaceVecNorm(nrrd->spaceDim, ax.spaceDirection);
        else if (std::isfinite(ax.spacing))
            s = ax.spacing;
        spacing[a] = s;
    }
    Volume v(dims, out, io::sanitizeSpacing(spacing));
    const std::size_t n = std::size_t(v.voxelCount());
    const std::size_t inSize = nrrdTypeSize[nrrd->type];
    const bool sameLayout = inSize == scalarSize(out);

    // The samples in the file's type, native byte order.
    std::vector<uint8_t> buffer;
    const void* src = nrrd->data;
    if (ownGzip) {
        const std::string& dataPath = h.singleDataPath;
        const uint64_t offset = dataPath == path ? h.headerEnd : 0;
        const uint64_t fsize = io::fileSize(dataPath);
        if (offset > fsize) io::fail(path, "truncated file: no data after the header");
        std::vector<uint8_t> packed = io::readUpTo(dataPath, offset, std::size_t(fsize - offset));
        const std::string what =
            dataPath == path ? std::string("gzip data") : "data file " + dataPath + ": gzip data";
        uint8_t* dst = v.bytes();
        if (!sameLayout) {
            buffer.resize(n * inSize);
            dst = buffer.data();
        }
        io::inflateExact(packed.data(), packed.size(), dst, n * inSize, path, what);
        packed = std::vector<uint8_t>();
        if (inSize > 1 && t.nio->endian != airMyEndian()) io::swapBytes(dst, n, inSize);
        src = dst;
    }
    if (!src) io::fail(path, "Teem returned no data");

    if (nrrd->type == nrrdTypeChar) {
        for (std::size_t i = 0; i < n; ++i)
            v.setValueAt(int64_t(i), static_cast<const signed char*>(src)[i]);
    } else if (nrrd->type == nrrdTypeDouble) {
        for (std::size_t i = 0; i < n; ++i) {
            const double d = readAs<double>(src, i);
            if (std::isfinite(d) && std::fabs(d) > double(FLT_MAX)) {
                const int64_t x = int64_t(i) % dims[0], y = (int64_t(i) / dims[0]) % dims[1],
                              z = int64_t(i) / (dims[0] * dims[1]);
                std::ostringstream s;
                s << "double value " << d << " at voxel (" << x << ", " << y << ", " << z
                  << ") does not fit float32 (expected |value| <= " << FLT_MAX << ")";
                io::fail(path, s.str());
            }
            const float f = float(d);
            std::memcpy(v.bytes() + 4 * i, &f, 4);
        }
    } else if (src != v.bytes()) {
        std::memcpy(v.bytes(), src, v.byteSize());
    }
    io::finishVolume(v, path);
    return v;
}

}  // namespace fsw
