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
// Types: uchar, signed char, ushort, short, uint, int, float and double are read as they are
// (the ScalarType of the same size and sign); (u)llong and block are refused with the list of
// supported types.
//
// Dimensions: 3 (a scalar volume), 4 or 5 with one frame and one component read
// (ReadOptions): an axis of a range kind (vector, list, point, covariant-vector, normal,
// complex, colors, 2/3/4-vector, quaternion, matrices) is the component axis; of the others,
// the one of kind time, else the slowest, is the frame axis when four remain; the remaining
// three are x, y, z in file order.
#include <teem/nrrd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <set>
#include <sstream>
#include <vector>

#include "fsw/error.hpp"
#include "fsw/volume_io.hpp"
#include "io/in_place.hpp"
#include "io/io_util.hpp"

namespace fsw {

namespace {

using io::lower;
using io::trim;

constexpr std::size_t kMaxHeaderBytes = std::size_t(1) << 20;
// Longest ascii sample token accepted (Teem scans tokens into a fixed-size buffer).
constexpr std::size_t kMaxAsciiToken = 256;
const char* kSupportedTypes =
    "uchar/uint8, signed char/int8, ushort/uint16, short/int16, uint/uint32, int/int32, float "
    "or double";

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
                io::fail(path, "dimension '" + value + "' is not a number (expected 3, 4 or 5)");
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
    if (h.dimension < 3 || h.dimension > 5) {
        std::ostringstream s;
        s << "dimension is " << h.dimension
          << " (expected 3 for a scalar volume, or 4 or 5 with a frame (time) and/or a component "
             "(vector, list) axis)";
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
        case nrrdTypeInt:
        case nrrdTypeUInt:
            break;
        default:
            io::fail(path,
                     "unsupported type '" + h.typeText + "' (expected " + kSupportedTypes + ")");
    }
    if (!haveSizes) io::fail(path, "NRRD header has no 'sizes' field");
    if (h.sizes.size() != std::size_t(h.dimension)) {
        std::ostringstream s;
        s << "sizes has " << h.sizes.size() << " values (expected " << h.dimension
          << ", one per dimension)";
        io::fail(path, s.str());
    }
    // Memory: the samples in the file's type (Teem's buffer) plus fsw's volume. With more
    // than three axes the extra ones count into z here; the volume itself is checked below.
    const std::size_t inSize = nrrdTypeSize[h.type];
    Dims all{h.sizes[0], h.sizes[1], h.sizes[2]};
    for (std::size_t a = 3; a < h.sizes.size(); ++a) {
        if (h.sizes[a] <= 0) {
            std::ostringstream s;
            s << "sizes: axis " << a << " is " << h.sizes[a] << " (expected a positive size)";
            io::fail(path, s.str());
        }
        if (all[2] > 0 && h.sizes[a] > (int64_t(1) << 40) / all[2])
            all[2] = int64_t(1) << 40;
        else
            all[2] *= h.sizes[a];
    }
    checkVolumeSize(all, h.sizes.size() > 3 ? inSize : 2 * inSize, path);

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

// Which of a loaded nrrd's axes are x, y, z, the frame and the component (-1: none).
struct AxisRoles {
    int spatial[3] = {0, 1, 2};
    int frame = -1;
    int component = -1;
};

bool isRangeKind(int kind) {
    return kind != nrrdKindUnknown && kind != nrrdKindStub && kind != nrrdKindScalar &&
           !nrrdKindIsDomain(kind);
}

AxisRoles axisRoles(const std::string& path, const Nrrd* nrrd) {
    AxisRoles r;
    const int dim = int(nrrd->dim);
    if (dim == 3) return r;
    if (dim < 3 || dim > 5) {
        std::ostringstream s;
        s << "dimension is " << dim << " (expected 3, 4 or 5)";
        io::fail(path, s.str());
    }
    std::vector<int> rest;
    for (int a = 0; a < dim; ++a) {
        if (!isRangeKind(nrrd->axis[a].kind)) {
            rest.push_back(a);
        } else if (r.component < 0) {
            r.component = a;
        } else {
            std::ostringstream s;
            s << "axes " << r.component << " and " << a << " are both of a range kind ("
              << airEnumStr(nrrdKind, nrrd->axis[r.component].kind) << ", "
              << airEnumStr(nrrdKind, nrrd->axis[a].kind)
              << ") (expected at most one component axis)";
            io::fail(path, s.str());
        }
    }
    if (rest.size() == 4) {
        // The axis of kind time, else the slowest.
        const auto time = std::find_if(rest.begin(), rest.end(),
                                       [&](int a) { return nrrd->axis[a].kind == nrrdKindTime; });
        r.frame = time != rest.end() ? *time : rest.back();
        rest.erase(std::find(rest.begin(), rest.end(), r.frame));
    }
    if (rest.size() != 3) {
        std::ostringstream s;
        s << dim << " axes with " << (r.component >= 0 ? "one" : "no")
          << " component axis (kinds vector, list, ...) leave " << rest.size()
          << " axes for x, y, z and a frame (expected 3 spatial axes, at most one frame axis and "
             "one component axis)";
        io::fail(path, s.str());
    }
    for (int k = 0; k < 3; ++k) r.spatial[k] = rest[std::size_t(k)];
    return r;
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

// The ScalarType of the NRRD's sample type; InputError for the types fsw does not read.
ScalarType scalarTypeOf(const std::string& path, const Nrrd* nrrd) {
    ScalarType out = ScalarType::UInt8;
    switch (nrrd->type) {
        case nrrdTypeUChar:
            out = ScalarType::UInt8;
            break;
        case nrrdTypeChar:
            out = ScalarType::Int8;
            break;
        case nrrdTypeUShort:
            out = ScalarType::UInt16;
            break;
        case nrrdTypeShort:
            out = ScalarType::Int16;
            break;
        case nrrdTypeUInt:
            out = ScalarType::UInt32;
            break;
        case nrrdTypeInt:
            out = ScalarType::Int32;
            break;
        case nrrdTypeFloat:
            out = ScalarType::Float32;
            break;
        case nrrdTypeDouble:
            out = ScalarType::Float64;
            break;
        default:
            io::fail(path, std::string("unsupported type '") + airEnumStr(nrrdType, nrrd->type) +
                               "' (expected " + kSupportedTypes + ")");
    }
    return out;
}

// The spacing of the spatial axes: the norm of the space direction, else the spacing (NaN
// where neither is given, which io::sanitizeSpacing makes 1).
Vec3d spacingOf(const Nrrd* nrrd, const AxisRoles& roles) {
    Vec3d spacing{1, 1, 1};
    for (int a = 0; a < 3; ++a) {
        const NrrdAxisInfo& ax = nrrd->axis[roles.spatial[a]];
        double s = std::nan("");
        if (nrrd->spaceDim > 0 && !std::isnan(ax.spaceDirection[0]))
            s = nrrdSpaceVecNorm(nrrd->spaceDim, ax.spaceDirection);
        else if (std::isfinite(ax.spacing))
            s = ax.spacing;
        spacing[a] = s;
    }
    return io::sanitizeSpacing(spacing);
}

}  // namespace

Volume readNrrd(const std::string& path) {
    return readNrrd(path, ReadOptions{});
}

Volume readNrrd(const std::string& path, const ReadOptions& options, ReadInfo* info) {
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
            uint64_t expected = nrrdTypeSize[h.type];
            for (int64_t size : h.sizes) expected *= uint64_t(size);  // checked above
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
    const AxisRoles roles = axisRoles(path, nrrd);
    const Dims dims{int64_t(nrrd->axis[roles.spatial[0]].size),
                    int64_t(nrrd->axis[roles.spatial[1]].size),
                    int64_t(nrrd->axis[roles.spatial[2]].size)};
    const int64_t frames = roles.frame >= 0 ? int64_t(nrrd->axis[roles.frame].size) : 1;
    const int64_t components = roles.component >= 0 ? int64_t(nrrd->axis[roles.component].size) : 1;
    io::checkFrame(path, options, frames, components, info);
    const ScalarType out = scalarTypeOf(path, nrrd);
    checkVolumeSize(dims, scalarSize(out), path);

    const Vec3d spacing = spacingOf(nrrd, roles);
    Volume v(dims, out, spacing);
    const std::size_t n = std::size_t(v.voxelCount());
    const std::size_t total = std::size_t(n) * std::size_t(frames * components);
    const std::size_t elem = scalarSize(out);

    // The samples in the file's type, native byte order.
    // All frames of a 4D gzip stream; zero pages until inflated (see fsw/volume.hpp).
    std::vector<uint8_t, detail::ZeroPageAllocator<uint8_t>> buffer;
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
        if (total != n) {
            buffer.resize(total * elem);
            dst = buffer.data();
        }
        io::inflateExact(packed.data(), packed.size(), dst, total * elem, path, what);
        packed = std::vector<uint8_t>();
        if (elem > 1 && t.nio->endian != airMyEndian()) io::swapBytes(dst, total, elem);
        src = dst;
    }
    if (!src) io::fail(path, "Teem returned no data");

    if (total != n) {
        // Element strides of the file's axes (axis 0 fastest).
        std::vector<int64_t> stride(std::size_t(nrrd->dim), 1);
        for (unsigned a = 1; a < nrrd->dim; ++a)
            stride[a] = stride[a - 1] * int64_t(nrrd->axis[a - 1].size);
        const int64_t base =
            (roles.frame >= 0 ? options.frame * stride[roles.frame] : 0) +
            (roles.component >= 0 ? options.component * stride[roles.component] : 0);
        io::gatherVolume(
            static_cast<const uint8_t*>(src), elem, dims,
            {stride[roles.spatial[0]], stride[roles.spatial[1]], stride[roles.spatial[2]]}, base,
            v.bytes());
    } else if (src != v.bytes()) {
        std::memcpy(v.bytes(), src, v.byteSize());
    }
    io::finishVolume(v, path, options, info);
    return v;
}

}  // namespace fsw

namespace fsw::io {

std::optional<InPlaceLayout> nrrdInPlace(const std::string& path, const ReadOptions& options) {
    const NrrdHeader h = preParse(path);
    if (h.encoding != nrrdEncodingTypeRaw || h.singleDataPath.empty()) return std::nullopt;
    NrrdGuard t;
    t.nio->skipData = AIR_TRUE;
    if (nrrdLoad(t.nrrd, path.c_str(), t.nio)) failTeem(path);
    if (t.nio->lineSkip != 0 || t.nio->byteSkip < 0 ||
        (t.nio->dataFNArr && t.nio->dataFNArr->len > 1))
        return std::nullopt;
    const Nrrd* nrrd = t.nrrd;
    const AxisRoles roles = axisRoles(path, nrrd);
    InPlaceLayout L;
    L.dataPath = h.singleDataPath;
    L.offset = (h.singleDataPath == path ? h.headerEnd : 0) + uint64_t(t.nio->byteSkip);
    L.type = scalarTypeOf(path, nrrd);
    L.endian = t.nio->endian == airEndianBig ? Endian::Big : Endian::Little;
    for (int a = 0; a < 3; ++a) L.dims[std::size_t(a)] = int64_t(nrrd->axis[roles.spatial[a]].size);
    checkVolumeSize(L.dims, scalarSize(L.type), path);
    L.spacing = spacingOf(nrrd, roles);
    const int64_t frames = roles.frame >= 0 ? int64_t(nrrd->axis[roles.frame].size) : 1;
    const int64_t components = roles.component >= 0 ? int64_t(nrrd->axis[roles.component].size) : 1;
    checkFrame(path, options, frames, components, &L.info);
    std::vector<int64_t> stride(std::size_t(nrrd->dim), 1);
    uint64_t total = 1;
    for (unsigned a = 0; a < nrrd->dim; ++a) {
        if (a > 0) stride[a] = stride[a - 1] * int64_t(nrrd->axis[a - 1].size);
        total *= uint64_t(nrrd->axis[a].size);
    }
    for (int a = 0; a < 3; ++a) L.strides[std::size_t(a)] = stride[std::size_t(roles.spatial[a])];
    L.base = (roles.frame >= 0 ? options.frame * stride[std::size_t(roles.frame)] : 0) +
             (roles.component >= 0 ? options.component * stride[std::size_t(roles.component)] : 0);
    const uint64_t need = L.offset + total * scalarSize(L.type);
    const uint64_t have = fileSize(L.dataPath);
    if (have < need) {
        std::ostringstream s;
        s << "truncated data: " << L.dataPath << " has " << have << " bytes (expected " << need
          << ": " << L.offset << " before the samples and " << total << " samples of "
          << scalarSize(L.type) << " bytes)";
        fail(path, s.str());
    }
    return L;
}

}  // namespace fsw::io
