// TIFF stack reader (OpenImageIO).
//
// A multi-page TIFF (one slice per subimage, page 1 first) or a folder of single-page TIFFs
// (.tif, .tiff; one slice per file in natural name order: slice2 before slice10), as
// microscopy tools export them. Samples: one channel of uint8, uint16, int16 or float32, the
// same size and type on every page; multichannel pages, other sample types, volume TIFFs
// (depth > 1) and mismatched pages are refused, naming the page or file. Every page's header
// is read before the volume is allocated. Only files with a TIFF header are opened, by
// OpenImageIO's TIFF reader (no other format's). The spacing is 1 1 1 (TIFF resolution tags are
// per-inch print sizes, not voxel spacings).
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "fsw/error.hpp"
#include "fsw/volume_io.hpp"
#include "io/io_util.hpp"

namespace fsw {

namespace {

namespace fs = std::filesystem;

// One page: the file, the subimage and its header.
struct Page {
    std::string path;
    int subimage = 0;
    int width = 0, height = 0, depth = 1, channels = 0;
    OIIO::TypeDesc format;
    bool compressed = false;
};

std::string pageName(const Page& p, bool multiPage) {
    return multiPage ? p.path + " page " + std::to_string(p.subimage + 1) : p.path;
}

// The TIFF reader of OpenImageIO only: ImageInput::open(path) tries each of its other formats
// (PNG, JPEG, OpenEXR, ...) on a file the TIFF reader refuses, and would read a .tif that holds
// another format. So the file must start with a TIFF (or BigTIFF) header, and only OIIO's
// "tiff" reader opens it.
std::unique_ptr<OIIO::ImageInput> openTiff(const std::string& path) {
    const uint64_t size = io::fileSize(path);
    unsigned char magic[4] = {};
    {
        std::ifstream f(path, std::ios::binary);
        if (size >= 4) f.read(reinterpret_cast<char*>(magic), 4);
    }
    const bool little =
        magic[0] == 'I' && magic[1] == 'I' && magic[3] == 0 && (magic[2] == 42 || magic[2] == 43);
    const bool big =
        magic[0] == 'M' && magic[1] == 'M' && magic[2] == 0 && (magic[3] == 42 || magic[3] == 43);
    if (!little && !big)
        io::fail(path, "not a TIFF file (expected the header II*\\0 or MM\\0* at its start)");
    auto in = OIIO::ImageInput::create("tiff");
    OIIO::ImageSpec spec;
    if (!in || !in->open(path, spec)) {
        std::string why = in ? in->geterror() : OIIO::geterror();
        if (why.empty()) why = OIIO::geterror();
        io::fail(path, "not a readable TIFF file (" + (why.empty() ? "unknown error" : why) + ")");
    }
    return in;
}

Page pageOf(const std::string& path, int subimage, const OIIO::ImageSpec& spec) {
    Page p;
    p.path = path;
    p.subimage = subimage;
    p.width = spec.width;
    p.height = spec.height;
    p.depth = spec.depth;
    p.channels = spec.nchannels;
    p.format = spec.format;
    const std::string compression = spec.get_string_attribute("compression", "none");
    p.compressed = !compression.empty() && compression != "none";
    return p;
}

// The pages of one file: one per subimage.
std::vector<Page> pagesOf(const std::string& path) {
    auto in = openTiff(path);
    std::vector<Page> pages;
    OIIO::ImageSpec spec;
    for (int sub = 0; in->seek_subimage(sub, 0, spec); ++sub)
        pages.push_back(pageOf(path, sub, spec));
    in->geterror();  // the failed seek past the last page is not an error
    if (pages.empty()) io::fail(path, "a TIFF file without pages");
    return pages;
}

ScalarType scalarTypeOf(const Page& p, bool multiPage) {
    if (p.format == OIIO::TypeDesc::UINT8) return ScalarType::UInt8;
    if (p.format == OIIO::TypeDesc::UINT16) return ScalarType::UInt16;
    if (p.format == OIIO::TypeDesc::INT16) return ScalarType::Int16;
    if (p.format == OIIO::TypeDesc::FLOAT) return ScalarType::Float32;
    io::fail(pageName(p, multiPage), std::string("unsupported sample type ") + p.format.c_str() +
                                         " of " + std::to_string(p.format.size() * 8) +
                                         " bits (expected uint8, uint16, int16 or float32)");
}

// One channel, depth 1, a supported type; the same size and type as the first page.
void checkPage(const Page& p, const Page& first, bool multiPage) {
    const std::string name = pageName(p, multiPage);
    if (p.channels != 1)
        io::fail(name, std::to_string(p.channels) +
                           " channels (expected 1: a stack of grey-level pages; colour or "
                           "multichannel images are not volumes)");
    if (p.depth != 1)
        io::fail(name, "a volume TIFF of depth " + std::to_string(p.depth) +
                           " (expected 2D pages, one slice each)");
    scalarTypeOf(p, multiPage);
    if (p.width != first.width || p.height != first.height) {
        std::ostringstream s;
        s << "page size " << p.width << "x" << p.height << " differs from "
          << pageName(first, multiPage) << " (" << first.width << "x" << first.height
          << "; expected every page the same size)";
        io::fail(name, s.str());
    }
    if (p.format != first.format)
        io::fail(name, std::string("sample type ") + p.format.c_str() + " differs from " +
                           pageName(first, multiPage) + " (" + first.format.c_str() +
                           "; expected every page the same type)");
}

// Natural order: digit runs compare as numbers ("slice2" < "slice10"), the rest by character.
bool naturalLess(const std::string& a, const std::string& b) {
    std::size_t i = 0, j = 0;
    while (i < a.size() && j < b.size()) {
        const bool da = std::isdigit(static_cast<unsigned char>(a[i])) != 0;
        const bool db = std::isdigit(static_cast<unsigned char>(b[j])) != 0;
        if (da && db) {
            std::size_t ie = i, je = j;
            while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
            while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
            std::size_t is = i, js = j;
            while (is + 1 < ie && a[is] == '0') ++is;  // leading zeros do not count
            while (js + 1 < je && b[js] == '0') ++js;
            if (ie - is != je - js) return ie - is < je - js;
            const int c = a.compare(is, ie - is, b, js, je - js);
            if (c != 0) return c < 0;
            i = ie;
            j = je;
        } else {
            if (a[i] != b[j]) return a[i] < b[j];
            ++i;
            ++j;
        }
    }
    if (a.size() - i != b.size() - j) return a.size() - i < b.size() - j;
    return a < b;
}

// The TIFF files of a folder in natural name order.
std::vector<std::string> tiffFiles(const std::string& dir) {
    std::vector<std::string> out;
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        std::error_code e2;
        if (it->is_regular_file(e2) && io::isTiffFile(it->path().string()))
            out.push_back(it->path().string());
    }
    if (ec) io::fail(dir, "cannot list the folder (" + ec.message() + ")");
    if (out.empty()) io::fail(dir, "no TIFF files (.tif, .tiff) in the folder");
    std::sort(out.begin(), out.end(), [](const std::string& a, const std::string& b) {
        return naturalLess(fs::path(a).filename().string(), fs::path(b).filename().string());
    });
    return out;
}

// Every page of the stack: a folder's files (one page each) or one file's subimages.
std::vector<Page> stackPages(const std::string& path, bool folder) {
    if (!folder) return pagesOf(path);
    std::vector<Page> pages;
    for (const std::string& f : tiffFiles(path)) {
        const std::vector<Page> p = pagesOf(f);
        if (p.size() != 1)
            io::fail(f, std::to_string(p.size()) +
                            " pages (expected single-page TIFFs in a folder; read a multi-page "
                            "TIFF by itself)");
        pages.push_back(p.front());
    }
    return pages;
}

void readPage(const Page& p, bool multiPage, OIIO::ImageInput& in, void* dst) {
    if (!in.read_image(p.subimage, 0, 0, 1, p.format, dst)) {
        const std::string why = in.geterror();
        io::fail(pageName(p, multiPage),
                 "cannot read the samples (" + (why.empty() ? "unknown error" : why) + ")");
    }
}

}  // namespace

Volume readTiffStack(const std::string& path) {
    return readTiffStack(path, ReadOptions{});
}

Volume readTiffStack(const std::string& path, const ReadOptions& options, ReadInfo* info) {
    io::checkFrame(path, options, 1, 1, info);
    std::error_code ec;
    const bool folder = fs::is_directory(path, ec);
    const std::vector<Page> pages = stackPages(path, folder);
    const bool multiPage = !folder && pages.size() > 1;
    for (const Page& p : pages) checkPage(p, pages.front(), multiPage);

    const Page& first = pages.front();
    const ScalarType type = scalarTypeOf(first, multiPage);
    const Dims dims{first.width, first.height, int64_t(pages.size())};
    checkVolumeSize(dims, scalarSize(type), path);
    // The samples must fit in the files: as stored, or compressed at most 4096:1 (beyond what
    // LZW, Deflate and PackBits reach). A small file declaring huge pages asked for gigabytes
    // here (found by fuzz_tiff).
    uint64_t fileBytes = 0;
    bool compressed = false;
    for (const Page& p : pages) {
        if (folder || &p == &pages.front()) fileBytes += io::fileSize(p.path);
        compressed = compressed || p.compressed;
    }
    const uint64_t need =
        uint64_t(dims[0]) * uint64_t(dims[1]) * uint64_t(dims[2]) * scalarSize(type);
    if (need / (compressed ? 4096 : 1) > fileBytes) {
        std::ostringstream s;
        s << first.width << "x" << first.height << "x" << pages.size() << " samples of "
          << scalarSize(type) << " bytes need " << need << " bytes, more than the " << fileBytes
          << " bytes of the file" << (folder ? "s" : "")
          << (compressed ? " could hold compressed" : " hold") << " (truncated or corrupt pages?)";
        io::fail(path, s.str());
    }
    Volume v(dims, type);
    const std::size_t sliceBytes = std::size_t(first.width) * first.height * scalarSize(type);
    std::unique_ptr<OIIO::ImageInput> in;
    for (std::size_t z = 0; z < pages.size(); ++z) {
        if (!in || folder) in = openTiff(pages[z].path);
        readPage(pages[z], multiPage, *in, v.bytes() + z * sliceBytes);
    }
    io::finishVolume(v, path, options, info);
    return v;
}

}  // namespace fsw
