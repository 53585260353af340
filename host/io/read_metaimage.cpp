// MetaImage reader (.mhd with a detached data file, .mha with ElementDataFile = LOCAL).
//
// An own small parser of the "Key = Value" header (keys matched case-insensitively; the
// header ends with the ElementDataFile line). Supported: NDims = 3 or 4 (the fourth axis, the
// slowest, holds frames: ReadOptions::frame picks one), DimSize, ElementType MET_UCHAR /
// MET_CHAR / MET_USHORT / MET_SHORT / MET_UINT / MET_INT / MET_FLOAT / MET_DOUBLE (each read
// as the ScalarType of its size and sign), ElementSpacing (or ElementSize),
// BinaryDataByteOrderMSB / ElementByteOrderMSB, ElementNumberOfChannels
// (> 1: interleaved components, ReadOptions::component picks one), HeaderSize,
// CompressedData (zlib or gzip stream; CompressedDataSize optional). HeaderSize = n > 0 skips
// n bytes at the start of the data (the data file, or for LOCAL the bytes after the header);
// HeaderSize = -1 means the samples are the last bytes of the file (uncompressed only).
// Uncompressed data must fill the rest of the file exactly. Other keys (Offset,
// TransformMatrix, AnatomicalOrientation, ...) are ignored. ElementDataFile = LIST or a
// file-name pattern (several files) is refused.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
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

struct Header {
    std::map<std::string, std::string> fields;  // lowercase key -> value
    std::map<std::string, std::string> names;   // lowercase key -> key as written
    uint64_t headerEnd = 0;                     // byte after the ElementDataFile line

    const std::string* find(const std::string& key) const {
        const auto it = fields.find(lower(key));
        return it == fields.end() ? nullptr : &it->second;
    }
};

Header parseHeader(const std::string& path, uint64_t fsize) {
    const std::vector<uint8_t> buf = io::readUpTo(path, 0, kMaxHeaderBytes);
    const std::string text(buf.begin(), buf.end());
    Header h;
    std::size_t pos = 0;
    int lineNo = 0;
    bool done = false;
    while (pos < text.size()) {
        std::size_t eol = text.find('\n', pos);
        const bool lastLine = eol == std::string::npos;
        if (lastLine) {
            if (fsize > text.size()) break;  // header longer than the buffer
            eol = text.size();
        }
        ++lineNo;
        const std::string line = trim(text.substr(pos, eol - pos));
        pos = lastLine ? text.size() : eol + 1;
        if (line.empty()) continue;
        for (unsigned char c : line) {
            if (c < 0x20 && c != '\t') {
                std::ostringstream s;
                s << "not a MetaImage header: binary data on line " << lineNo
                  << " before the ElementDataFile field (expected 'Key = Value' text lines)";
                io::fail(path, s.str());
            }
        }
        const auto eq = line.find('=');
        if (eq == std::string::npos) {
            std::ostringstream s;
            s << "malformed MetaImage header line " << lineNo << " '" << line.substr(0, 60)
              << "' (expected 'Key = Value')";
            io::fail(path, s.str());
        }
        const std::string key = trim(line.substr(0, eq));
        const std::string value = trim(line.substr(eq + 1));
        if (h.fields.count(lower(key))) {
            std::ostringstream s;
            s << "duplicate key '" << key << "' on line " << lineNo << " (first written as '"
              << h.names[lower(key)] << "'; expected each key once)";
            io::fail(path, s.str());
        }
        h.fields[lower(key)] = value;
        h.names[lower(key)] = key;
        if (lower(key) == "elementdatafile") {
            h.headerEnd = pos;
            done = true;
            break;
        }
    }
    if (!done) {
        if (fsize > text.size())
            io::fail(path,
                     "no ElementDataFile field in the first 1 MiB (expected a MetaImage "
                     "header ending with 'ElementDataFile = LOCAL' or a file name)");
        io::fail(path,
                 "MetaImage header has no ElementDataFile field (expected LOCAL or the "
                 "name of the data file)");
    }
    return h;
}

bool parseBool(const std::string& path, const std::string& key, const std::string& v) {
    const std::string l = lower(v);
    if (l == "true" || l == "1" || l == "yes") return true;
    if (l == "false" || l == "0" || l == "no") return false;
    io::fail(path, key + " = '" + v + "' (expected True or False)");
}

std::vector<double> parseNumbers(const std::string& path, const std::string& key,
                                 const std::string& v, std::size_t count) {
    std::istringstream in(v);
    std::vector<double> out;
    for (std::string tok; in >> tok;) {
        char* end = nullptr;
        const double d = std::strtod(tok.c_str(), &end);
        if (end == tok.c_str() || *end != '\0')
            io::fail(path, key + ": '" + tok + "' is not a number");
        out.push_back(d);
    }
    if (out.size() != count) {
        std::ostringstream s;
        s << key << " = '" << v << "' has " << out.size() << " values (expected " << count << ")";
        io::fail(path, s.str());
    }
    return out;
}

int64_t parseInt(const std::string& path, const std::string& key, const std::string& v) {
    char* end = nullptr;
    errno = 0;
    const long long n = std::strtoll(v.c_str(), &end, 10);
    if (end == v.c_str() || *end != '\0' || errno == ERANGE)
        io::fail(path, key + " = '" + v + "' is not an integer");
    return int64_t(n);
}

// What the header says of the samples: where they are, their type, order and layout.
struct MetaLayout {
    Dims dims{};
    ScalarType type = ScalarType::UInt8;
    Vec3d spacing{1, 1, 1};
    Endian endian = Endian::Little;
    bool compressed = false;
    uint64_t n = 0;  // compressed bytes
    std::string dataPath, where;
    uint64_t offset = 0, dataBytes = 0, volumeBytes = 0;
    int64_t frames = 1, components = 1, volumes = 1;
    std::size_t elem = 1;
};

// The header checked (InputError naming the field) and the data file's size against it.
MetaLayout analyse(const std::string& path, const ReadOptions& options, ReadInfo* info) {
    const uint64_t fsize = io::fileSize(path);
    const Header h = parseHeader(path, fsize);

    if (const std::string* v = h.find("ObjectType"); v && lower(*v) != "image")
        io::fail(path, "ObjectType = '" + *v + "' (expected Image)");
    const std::string* nd = h.find("NDims");
    if (!nd) io::fail(path, "MetaImage header has no NDims field (expected NDims = 3)");
    const int64_t ndims = parseInt(path, "NDims", *nd);
    if (ndims != 3 && ndims != 4)
        io::fail(path, "NDims = " + *nd +
                           " (expected 3 for a volume or 4 for a series of volumes (frames))");
    const std::size_t naxes = std::size_t(ndims);
    const std::string* ds = h.find("DimSize");
    if (!ds) io::fail(path, "MetaImage header has no DimSize field (expected " + *nd + " sizes)");
    const std::vector<double> dv = parseNumbers(path, "DimSize", *ds, naxes);
    Dims dims{};
    int64_t frames = 1;
    for (std::size_t a = 0; a < naxes; ++a) {
        if (!(dv[a] >= 1) || dv[a] > 9.0e18 || dv[a] != std::floor(dv[a]))
            io::fail(path, "DimSize = '" + *ds + "' (expected " + *nd + " positive integers)");
        (a < 3 ? dims[a] : frames) = int64_t(dv[a]);
    }

    const std::string* et = h.find("ElementType");
    if (!et) io::fail(path, "MetaImage header has no ElementType field");
    ScalarType type = ScalarType::UInt8;
    std::string etu = *et;
    for (char& c : etu) c = char(std::toupper(static_cast<unsigned char>(c)));
    if (etu == "MET_UCHAR")
        type = ScalarType::UInt8;
    else if (etu == "MET_USHORT")
        type = ScalarType::UInt16;
    else if (etu == "MET_SHORT")
        type = ScalarType::Int16;
    else if (etu == "MET_FLOAT")
        type = ScalarType::Float32;
    else if (etu == "MET_CHAR")
        type = ScalarType::Int8;
    else if (etu == "MET_INT")
        type = ScalarType::Int32;
    else if (etu == "MET_UINT")
        type = ScalarType::UInt32;
    else if (etu == "MET_DOUBLE")
        type = ScalarType::Float64;
    else
        io::fail(path, "unsupported ElementType '" + etu +
                           "' (expected MET_UCHAR, MET_CHAR, MET_USHORT, MET_SHORT, MET_UINT, "
                           "MET_INT, MET_FLOAT or MET_DOUBLE)");
    int64_t components = 1;
    if (const std::string* c = h.find("ElementNumberOfChannels")) {
        components = parseInt(path, "ElementNumberOfChannels", *c);
        if (components < 1 || components > 4096)
            io::fail(path, "ElementNumberOfChannels = " + *c +
                               " (expected 1 for scalars, up to 4096 interleaved components)");
    }
    io::checkFrame(path, options, frames, components, info);
    if (const std::string* b = h.find("BinaryData"); b && !parseBool(path, "BinaryData", *b))
        io::fail(path, "BinaryData = False: ASCII sample data is not supported (expected True)");

    Vec3d spacing{1, 1, 1};
    const char* spacingKey = h.find("ElementSpacing") ? "ElementSpacing" : "ElementSize";
    if (const std::string* sp = h.find(spacingKey)) {
        const std::vector<double> s = parseNumbers(path, spacingKey, *sp, naxes);
        spacing = io::sanitizeSpacing({s[0], s[1], s[2]});
    }

    Endian endian = Endian::Little;
    for (const char* key : {"BinaryDataByteOrderMSB", "ElementByteOrderMSB"})
        if (const std::string* b = h.find(key))
            endian = parseBool(path, key, *b) ? Endian::Big : Endian::Little;

    bool compressed = false;
    if (const std::string* c = h.find("CompressedData"))
        compressed = parseBool(path, "CompressedData", *c);
    int64_t compressedSize = -1;
    if (const std::string* c = h.find("CompressedDataSize")) {
        compressedSize = parseInt(path, "CompressedDataSize", *c);
        if (compressedSize <= 0)
            io::fail(path, "CompressedDataSize = " + *c + " (expected a positive byte count)");
    }
    int64_t headerSize = 0;
    if (const std::string* c = h.find("HeaderSize")) {
        headerSize = parseInt(path, "HeaderSize", *c);
        if (headerSize < -1)
            io::fail(path, "HeaderSize = " + *c + " (expected -1 or a byte count >= 0)");
        if (headerSize == -1 && compressed)
            io::fail(path,
                     "HeaderSize = -1 with CompressedData = True (expected HeaderSize "
                     ">= 0 for compressed data)");
    }

    const std::size_t elem = scalarSize(type);
    checkVolumeSize(dims, elem, path);
    // Every frame and component (read whole unless one frame block can be read alone).
    const int64_t volumes = frames * components;
    const uint64_t volumeBytes = uint64_t(dims[0]) * uint64_t(dims[1]) * uint64_t(dims[2]) * elem;
    if (double(volumeBytes) * double(volumes) > 281474976710656.0)  // 2^48
        io::fail(path, "DimSize = '" + *ds + "' with " + std::to_string(components) +
                           " channels exceeds 2^48 bytes (expected a file that can exist)");
    const uint64_t dataBytes = volumeBytes * uint64_t(volumes);
    const std::string sizeText =
        io::dimsString(dims) + (frames > 1 ? "x" + std::to_string(frames) : std::string()) +
        (components > 1 ? " x " + std::to_string(components) + " channels" : std::string());
    // Where the samples are.
    const std::string dataName = *h.find("ElementDataFile");
    std::string dataPath;
    uint64_t base = 0;
    if (lower(dataName) == "local") {
        dataPath = path;
        base = h.headerEnd;
    } else {
        std::istringstream in(dataName);
        std::vector<std::string> toks;
        for (std::string t; in >> t;) toks.push_back(t);
        if (toks.empty() || lower(toks[0]) == "list" ||
            (toks.size() > 1 && dataName.find('%') != std::string::npos))
            io::fail(path, "ElementDataFile = '" + dataName +
                               "': lists and patterns of data files are not supported "
                               "(expected LOCAL or one file name)");
        dataPath = io::resolveRelative(path, dataName);
    }
    uint64_t dsize = 0;
    try {
        dsize = io::fileSize(dataPath);
    } catch (const InputError& e) {
        const std::string why = io::reasonOf(e, dataPath);
        if (why == "file not found")
            io::fail(path,
                     "data file '" + dataName + "' (ElementDataFile) not found at " + dataPath);
        io::fail(path, "data file '" + dataName + "' (ElementDataFile) at " + dataPath + " " + why);
    }
    // Data errors name the header and, when detached, the data file.
    const std::string where = dataPath == path ? "" : "data file " + dataPath + ": ";

    uint64_t offset = base;
    if (headerSize > 0) {
        offset = base + uint64_t(headerSize);
    } else if (headerSize == -1) {
        if (dsize < base + dataBytes) {
            std::ostringstream s;
            s << "truncated data: HeaderSize = -1 needs " << dataBytes << " bytes of samples ("
              << sizeText << " " << scalarName(type) << "), the file has only "
              << (dsize > base ? dsize - base : 0);
            io::fail(path, where + s.str());
        }
        offset = dsize - dataBytes;
    }
    if (offset > dsize) {
        std::ostringstream s;
        s << "truncated data: the samples should start at byte " << offset << " but the file has "
          << dsize << " bytes";
        io::fail(path, where + s.str());
    }

    if (!compressed) {
        const uint64_t avail = dsize - offset;
        if (avail != dataBytes) {
            std::ostringstream s;
            s << (avail < dataBytes ? "truncated data" : "data size disagrees with the header")
              << ": DimSize " << sizeText << " of " << etu << " needs " << dataBytes
              << " bytes, the file holds " << avail << " bytes of samples";
            io::fail(path, where + s.str());
        }
    }

    uint64_t n = dsize - offset;  // compressed bytes
    if (compressed) {
        if (compressedSize > 0) {
            if (uint64_t(compressedSize) > n) {
                std::ostringstream s;
                s << "truncated data: CompressedDataSize = " << compressedSize
                  << " but the file holds only " << n << " bytes after the header";
                io::fail(path, where + s.str());
            }
            n = uint64_t(compressedSize);
        }
        // Before the volume is allocated: a tiny stream cannot declare a huge volume.
        io::checkInflatable(path, n, dataBytes, where + "compressed data");
    }

    MetaLayout L;
    L.dims = dims;
    L.type = type;
    L.spacing = spacing;
    L.endian = endian;
    L.compressed = compressed;
    L.n = n;
    L.dataPath = dataPath;
    L.where = where;
    L.offset = offset;
    L.dataBytes = dataBytes;
    L.volumeBytes = volumeBytes;
    L.frames = frames;
    L.components = components;
    L.volumes = volumes;
    L.elem = elem;
    return L;
}

}  // namespace

Volume readMetaImage(const std::string& path) {
    return readMetaImage(path, ReadOptions{});
}

Volume readMetaImage(const std::string& path, const ReadOptions& options, ReadInfo* info) {
    const MetaLayout L = analyse(path, options, info);
    const Dims& dims = L.dims;
    const std::size_t elem = L.elem;
    const int64_t components = L.components, volumes = L.volumes;
    const uint64_t offset = L.offset, dataBytes = L.dataBytes, volumeBytes = L.volumeBytes;
    const bool compressed = L.compressed;
    const std::string &dataPath = L.dataPath, &where = L.where;
    const uint64_t n = L.n;
    const ScalarType type = L.type;
    const Vec3d spacing = L.spacing;
    const Endian endian = L.endian;
    Volume v(dims, type, spacing);
    const uint64_t frameOffset = uint64_t(options.frame) * volumeBytes;
    if (!compressed && components == 1) {  // one frame block, read alone
        io::readExact(dataPath, offset + frameOffset, v.bytes(), v.byteSize());
    } else {
        if (volumes > 1) checkVolumeSize(dims, elem * std::size_t(volumes + 1), path);
        // Every frame and channel; zero pages until read or inflated (see fsw/volume.hpp).
        std::vector<uint8_t, detail::ZeroPageAllocator<uint8_t>> all;
        uint8_t* dst = v.bytes();
        if (volumes > 1) {
            all.resize(std::size_t(dataBytes));
            dst = all.data();
        }
        if (!compressed) {
            io::readExact(dataPath, offset, dst, std::size_t(dataBytes));
        } else {
            std::vector<uint8_t> packed(n);
            io::readExact(dataPath, offset, packed.data(), packed.size());
            io::inflateExact(packed.data(), packed.size(), dst, std::size_t(dataBytes), path,
                             where + "compressed data");
        }
        if (volumes > 1)  // channels interleaved (fastest), frames slowest
            io::gatherVolume(all.data() + frameOffset * std::size_t(components), elem, dims,
                             {components, components * dims[0], components * dims[0] * dims[1]},
                             options.component, v.bytes());
    }
    io::toNative(v.bytes(), std::size_t(v.voxelCount()), elem, endian);
    io::finishVolume(v, path, options, info);
    return v;
}

}  // namespace fsw

namespace fsw::io {

std::optional<InPlaceLayout> metaImageInPlace(const std::string& path, const ReadOptions& options) {
    InPlaceLayout out;
    const MetaLayout L = analyse(path, options, &out.info);
    if (L.compressed) return std::nullopt;
    out.dataPath = L.dataPath;
    out.offset = L.offset;
    out.type = L.type;
    out.endian = L.endian;
    out.dims = L.dims;
    out.spacing = L.spacing;
    const int64_t c = L.components;
    out.strides = {c, c * L.dims[0], c * L.dims[0] * L.dims[1]};
    out.base = options.frame * c * L.dims[0] * L.dims[1] * L.dims[2] + options.component;
    return out;
}

}  // namespace fsw::io
