// Private helpers of the volume readers and writers.
#include "io/io_util.hpp"

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <system_error>

#include "fsw/error.hpp"

namespace fsw::io {

namespace fs = std::filesystem;

void fail(const std::string& path, const std::string& message) {
    throw InputError(path + ": " + message);
}

std::string lowerFileName(const std::string& path) {
    std::string name = fs::path(path).filename().string();
    std::transform(name.begin(), name.end(), name.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return name;
}

bool hasSuffix(const std::string& path, const std::string& suffix) {
    const std::string name = lowerFileName(path);
    return name.size() > suffix.size() &&
           name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string resolveRelative(const std::string& headerPath, const std::string& name) {
    const fs::path p(name);
    if (p.is_absolute()) return name;
    const fs::path dir = fs::path(headerPath).parent_path();
    return dir.empty() ? name : (dir / p).string();
}

bool isDicomFile(const std::string& path) {
    if (hasSuffix(path, ".dcm")) return true;
    char magic[4] = {};
    std::ifstream in(path, std::ios::binary);
    return in.seekg(128) && in.read(magic, 4) && std::memcmp(magic, "DICM", 4) == 0;
}

bool isTiffFile(const std::string& path) {
    return hasSuffix(path, ".tif") || hasSuffix(path, ".tiff");
}

uint64_t fileSize(const std::string& path) {
    return fileSize(path, path);
}

uint64_t fileSize(const std::string& path, const std::string& what) {
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (ec || !fs::exists(st)) fail(what, "file not found");
    if (fs::is_directory(st)) fail(what, "is a directory (expected a file)");
    if (!fs::is_regular_file(st)) fail(what, "is not a regular file");
    const uintmax_t n = fs::file_size(path, ec);
    if (ec) fail(what, "cannot read the file size (" + ec.message() + ")");
    return uint64_t(n);
}

std::string reasonOf(const std::exception& e, const std::string& path) {
    const std::string m = e.what();
    const std::string prefix = path + ": ";
    return m.compare(0, prefix.size(), prefix) == 0 ? m.substr(prefix.size()) : m;
}

namespace {
struct FileCloser {
    void operator()(std::FILE* f) const {
        if (f) std::fclose(f);
    }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

FilePtr openRead(const std::string& path) {
    FilePtr f(std::fopen(path.c_str(), "rb"));
    if (!f) fail(path, std::string("cannot open the file (") + std::strerror(errno) + ")");
    return f;
}

bool seekTo(std::FILE* f, uint64_t offset) {
    if (offset > uint64_t(std::numeric_limits<long>::max())) return false;
    return std::fseek(f, long(offset), SEEK_SET) == 0;
}
}  // namespace

void readExact(const std::string& path, uint64_t offset, void* dst, std::size_t n) {
    FilePtr f = openRead(path);
    if (!seekTo(f.get(), offset)) {
        std::ostringstream s;
        s << "truncated file: cannot seek to byte " << offset;
        fail(path, s.str());
    }
    const std::size_t got = std::fread(dst, 1, n, f.get());
    if (got != n) {
        std::ostringstream s;
        s << "truncated data: expected " << n << " bytes at offset " << offset << ", read " << got;
        fail(path, s.str());
    }
}

std::vector<uint8_t> readUpTo(const std::string& path, uint64_t offset, std::size_t maxBytes) {
    FilePtr f = openRead(path);
    std::vector<uint8_t> out;
    if (!seekTo(f.get(), offset)) return out;
    out.resize(maxBytes);
    const std::size_t got = maxBytes ? std::fread(out.data(), 1, maxBytes, f.get()) : 0;
    out.resize(got);
    return out;
}

bool nativeIsLittleEndian() {
    const uint16_t one = 1;
    uint8_t b;
    std::memcpy(&b, &one, 1);
    return b == 1;
}

void swapBytes(void* data, std::size_t count, std::size_t elemSize) {
    if (elemSize <= 1) return;
    uint8_t* p = static_cast<uint8_t*>(data);
    for (std::size_t i = 0; i < count; ++i, p += elemSize) std::reverse(p, p + elemSize);
}

void toNative(void* data, std::size_t count, std::size_t elemSize, Endian fileEndian) {
    const bool fileLittle = fileEndian == Endian::Little;
    if (fileLittle != nativeIsLittleEndian()) swapBytes(data, count, elemSize);
}

std::string dimsString(const Dims& d) {
    std::ostringstream s;
    s << d[0] << "x" << d[1] << "x" << d[2];
    return s.str();
}

Vec3d sanitizeSpacing(const Vec3d& s) {
    Vec3d r;
    for (int a = 0; a < 3; ++a) {
        const double v = std::fabs(s[a]);
        r[a] = (std::isfinite(v) && v > 0) ? v : 1.0;
    }
    return r;
}

void finishVolume(Volume& v, const std::string& path) {
    try {
        v.updateRange();
    } catch (const InputError& e) {
        fail(path, e.what());
    }
}

void finishVolume(Volume& v, const std::string& path, const ReadOptions& options,
                  ReadInfo* info) {
    if (options.nan == NanPolicy::Refuse) return finishVolume(v, path);
    try {
        const int64_t n = v.fillNan();
        if (info) info->nanVoxels = n;
    } catch (const InputError& e) {
        fail(path, e.what());
    }
}

void checkFrame(const std::string& path, const ReadOptions& options, int64_t frames,
                int64_t components, ReadInfo* info) {
    auto check = [&](const char* what, const char* plural, int64_t index, int64_t count) {
        if (index >= 0 && index < count) return;
        std::ostringstream s;
        s << what << " " << index << " is out of range: the file has " << count << " "
          << (count == 1 ? what : plural) << " (expected 0"
          << (count > 1 ? ".." + std::to_string(count - 1) : std::string()) << ")";
        fail(path, s.str());
    };
    check("frame", "frames", options.frame, frames);
    check("component", "components", options.component, components);
    if (info) {
        info->frames = frames;
        info->components = components;
    }
}

void gatherVolume(const uint8_t* src, std::size_t elemSize, const Dims& dims,
                  const std::array<int64_t, 3>& strides, int64_t base, uint8_t* dst) {
    for (int64_t z = 0; z < dims[2]; ++z)
        for (int64_t y = 0; y < dims[1]; ++y) {
            const int64_t row = base + y * strides[1] + z * strides[2];
            for (int64_t x = 0; x < dims[0]; ++x, dst += elemSize)
                std::memcpy(dst, src + std::size_t(row + x * strides[0]) * elemSize, elemSize);
        }
}

void inflateExact(const uint8_t* src, std::size_t n, uint8_t* dst, std::size_t expected,
                  const std::string& path, const std::string& what) {
    z_stream zs;
    std::memset(&zs, 0, sizeof zs);
    // 15 + 32: accept both zlib and gzip wrappers.
    if (inflateInit2(&zs, 15 + 32) != Z_OK) fail(path, "cannot initialize zlib");
    const std::size_t chunk = std::size_t(1) << 30;  // avail_in/out are 32-bit
    std::size_t inPos = 0, outPos = 0;
    uint8_t extra[1];
    int rc = Z_OK;
    while (true) {
        if (zs.avail_in == 0 && inPos < n) {
            const std::size_t c = std::min(chunk, n - inPos);
            zs.next_in = const_cast<Bytef*>(src + inPos);
            zs.avail_in = uInt(c);
            inPos += c;
        }
        if (zs.avail_out == 0) {
            if (outPos < expected) {
                const std::size_t c = std::min(chunk, expected - outPos);
                zs.next_out = dst + outPos;
                zs.avail_out = uInt(c);
                outPos += c;
            } else {
                zs.next_out = extra;  // detects data beyond the expected size
                zs.avail_out = 1;
            }
        }
        rc = inflate(&zs, Z_NO_FLUSH);
        if (uint64_t(zs.total_out) > uint64_t(expected) || rc == Z_STREAM_END) break;
        if (rc == Z_BUF_ERROR && zs.avail_in == 0 && inPos >= n) break;  // input exhausted
        if (rc != Z_OK && rc != Z_BUF_ERROR) break;
    }
    const uint64_t produced = uint64_t(zs.total_out);
    const std::string msg = zs.msg ? zs.msg : "error " + std::to_string(rc);
    inflateEnd(&zs);
    if (produced > uint64_t(expected)) {
        std::ostringstream s;
        s << what << ": holds more than the expected " << expected
          << " bytes of samples after decompression (header dims disagree with the data size)";
        fail(path, s.str());
    }
    if (rc != Z_OK && rc != Z_STREAM_END && rc != Z_BUF_ERROR)
        fail(path, what + ": corrupt stream (zlib: " + msg + ")");
    if (produced < uint64_t(expected)) {
        std::ostringstream s;
        s << what << ": truncated data, expected " << expected
          << " bytes of samples after decompression, got " << produced;
        fail(path, s.str());
    }
}

void checkInflatable(const std::string& path, uint64_t compressedBytes, uint64_t expected,
                     const std::string& what) {
    // 1032:1 is deflate's largest ratio; the slack covers the wrappers' headers.
    const uint64_t most = compressedBytes * 1032 + 4096;
    if (compressedBytes < (uint64_t(1) << 50) / 1032 && expected > most) {
        std::ostringstream s;
        s << what << ": truncated data, " << compressedBytes
          << " bytes of compressed data cannot hold the expected " << expected
          << " bytes of samples (deflate expands at most 1032:1)";
        fail(path, s.str());
    }
}

static std::vector<uint8_t> deflateWith(const void* src, std::size_t n, int windowBits) {
    z_stream zs;
    std::memset(&zs, 0, sizeof zs);
    if (deflateInit2(&zs, Z_DEFAULT_COMPRESSION, Z_DEFLATED, windowBits, 8, Z_DEFAULT_STRATEGY) !=
        Z_OK)
        throw Error("zlib deflateInit2 failed");
    std::vector<uint8_t> out(deflateBound(&zs, uLong(n)) + 64);
    zs.next_in = static_cast<Bytef*>(const_cast<void*>(src));
    zs.avail_in = uInt(n);
    zs.next_out = out.data();
    zs.avail_out = uInt(out.size());
    const int rc = deflate(&zs, Z_FINISH);
    const std::size_t produced = std::size_t(zs.total_out);
    deflateEnd(&zs);
    if (rc != Z_STREAM_END) throw Error("zlib deflate failed");
    out.resize(produced);
    return out;
}

std::vector<uint8_t> zlibCompress(const void* src, std::size_t n) {
    return deflateWith(src, n, 15);
}

std::vector<uint8_t> gzipCompress(const void* src, std::size_t n) {
    return deflateWith(src, n, 15 + 16);
}

std::vector<uint8_t> readMaybeGzipPrefix(const std::string& path, std::size_t maxBytes) {
    std::vector<uint8_t> out(maxBytes);
    out.resize(readMaybeGzip(path, 0, out.data(), maxBytes));
    return out;
}

std::size_t readMaybeGzip(const std::string& path, uint64_t offset, void* dst, std::size_t n,
                          bool* more) {
    if (more) *more = false;
    gzFile g = gzopen(path.c_str(), "rb");
    if (!g) fail(path, std::string("cannot open the file (") + std::strerror(errno) + ")");
    struct Closer {
        gzFile g;
        ~Closer() { gzclose(g); }
    } closer{g};
    gzbuffer(g, 1 << 17);
    auto gzFailure = [&](const char* what) {
        int err = 0;
        const char* msg = gzerror(g, &err);
        fail(path, std::string(what) + " (zlib: " + (msg && *msg ? msg : "read error") +
                       "; truncated or corrupt gzip stream?)");
    };
    if (offset > 0) {
        if (offset > uint64_t(std::numeric_limits<z_off_t>::max()) ||
            gzseek(g, z_off_t(offset), SEEK_SET) < 0) {
            int err = 0;
            gzerror(g, &err);
            if (err != Z_OK && err != Z_BUF_ERROR) gzFailure("cannot seek in the data");
            return 0;
        }
    }
    std::size_t total = 0;
    uint8_t* p = static_cast<uint8_t*>(dst);
    const std::size_t chunk = std::size_t(1) << 30;
    while (total < n) {
        const unsigned want = unsigned(std::min(chunk, n - total));
        const int got = gzread(g, p + total, want);
        if (got < 0) gzFailure("cannot read the data");
        total += std::size_t(got);
        if (unsigned(got) < want) {
            int err = 0;
            gzerror(g, &err);
            // Z_BUF_ERROR: the gzip stream ended in the middle (truncated file).
            if (err != Z_OK && err != Z_BUF_ERROR) gzFailure("cannot read the data");
            return total;
        }
    }
    if (more) {  // one byte past the n asked for
        uint8_t extra = 0;
        const int got = gzread(g, &extra, 1);
        if (got < 0) gzFailure("cannot read the data");
        *more = got > 0;
    }
    return total;
}

void writeFileBytes(const std::string& path, const void* data, std::size_t n) {
    writeFileBytes(path, std::string(), data, n);
}

void writeFileBytes(const std::string& path, const std::string& prefix, const void* data,
                    std::size_t n) {
    FilePtr f(std::fopen(path.c_str(), "wb"));
    if (!f) fail(path, std::string("cannot create the file (") + std::strerror(errno) + ")");
    bool ok = std::fwrite(prefix.data(), 1, prefix.size(), f.get()) == prefix.size();
    ok = ok && (n == 0 || std::fwrite(data, 1, n, f.get()) == n);
    ok = (std::fclose(f.release()) == 0) && ok;
    if (!ok) fail(path, std::string("write failed (") + std::strerror(errno) + ")");
}

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r\n");
    if (b == std::string::npos) return "";
    const auto e = s.find_last_not_of(" \t\r\n");
    return s.substr(b, e - b + 1);
}

std::string lower(std::string s) {
    for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

}  // namespace fsw::io
