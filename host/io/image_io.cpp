// Image output and input with OpenImageIO, compositing and comparison metrics.
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <system_error>
#include <vector>

#include "fsw/error.hpp"
#include "fsw/image.hpp"

namespace fsw {

namespace {

enum class Format { Png, Exr, Tiff, Jpeg, Ppm };

std::string lowerExtension(const std::string& path) {
    std::string e = std::filesystem::path(path).extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
    return e;
}

bool formatFor(const std::string& ext, Format& f) {
    if (ext == ".png")
        f = Format::Png;
    else if (ext == ".exr")
        f = Format::Exr;
    else if (ext == ".tif" || ext == ".tiff")
        f = Format::Tiff;
    else if (ext == ".jpg" || ext == ".jpeg")
        f = Format::Jpeg;
    else if (ext == ".ppm")
        f = Format::Ppm;
    else
        return false;
    return true;
}

float clamp01(float v) {
    if (!(v > 0.0f)) return 0.0f;  // also NaN -> 0
    return v < 1.0f ? v : 1.0f;
}

// Un-premultiplied, clamped RGBA (or premultiplied-over-black RGB) of one pixel.
void integerPixel(const float* p, bool withAlpha, float out[4]) {
    if (withAlpha) {
        const float a = clamp01(p[3]);
        for (int c = 0; c < 3; ++c) out[c] = a > 0.0f ? clamp01(p[c] / a) : 0.0f;
        out[3] = a;
    } else {
        // Premultiplied colour is the image composited over black.
        for (int c = 0; c < 3; ++c) out[c] = clamp01(p[c]);
        out[3] = 1.0f;
    }
}

template <typename T>
std::vector<T> quantize(const Image& img, bool withAlpha, double maxValue) {
    const int nch = withAlpha ? 4 : 3;
    const std::size_t n = std::size_t(img.width()) * std::size_t(img.height());
    std::vector<T> out(n * std::size_t(nch));
    const float* src = img.pixels().data();
    for (std::size_t i = 0; i < n; ++i) {
        float px[4];
        integerPixel(src + 4 * i, withAlpha, px);
        for (int c = 0; c < nch; ++c)
            out[i * std::size_t(nch) + std::size_t(c)] = T(std::lround(double(px[c]) * maxValue));
    }
    return out;
}

void removeQuietly(const std::string& p) {
    std::error_code ec;
    std::filesystem::remove(p, ec);
}

}  // namespace

Image overBackground(const Image& img, const std::array<float, 3>& background) {
    Image out(img.width(), img.height());
    const std::size_t n = std::size_t(img.width()) * std::size_t(img.height());
    const float* s = img.pixels().data();
    float* d = out.pixels().data();
    for (std::size_t i = 0; i < n; ++i) {
        const float a = s[4 * i + 3];
        for (int c = 0; c < 3; ++c) d[4 * i + c] = s[4 * i + c] + (1.0f - a) * background[c];
        d[4 * i + 3] = 1.0f;
    }
    return out;
}

void writeImage(const std::string& path, const Image& img) {
    const std::string ext = lowerExtension(path);
    Format fmt;
    if (!formatFor(ext, fmt))
        throw InputError(path + ": unsupported image extension '" + ext +
                         "' (expected .png, .exr, .tif, .tiff, .jpg, .jpeg or .ppm)");
    if (img.width() <= 0 || img.height() <= 0) {
        std::ostringstream s;
        s << path << ": cannot write an empty image (" << img.width() << "x" << img.height() << ")";
        throw Error(s.str());
    }
    // Keep the real extension last so that OpenImageIO picks the format from the name.
    const std::string tmp = path + ".tmp" + std::filesystem::path(path).extension().string();

    const bool withAlpha = fmt == Format::Png || fmt == Format::Exr || fmt == Format::Tiff;
    const int nch = withAlpha ? 4 : 3;
    OIIO::TypeDesc type = OIIO::TypeDesc::UINT8;
    if (fmt == Format::Exr) type = OIIO::TypeDesc::FLOAT;
    if (fmt == Format::Tiff) type = OIIO::TypeDesc::UINT16;

    OIIO::ImageSpec spec(img.width(), img.height(), nch, type);
    spec.channelnames = withAlpha ? std::vector<std::string>{"R", "G", "B", "A"}
                                  : std::vector<std::string>{"R", "G", "B"};
    spec.alpha_channel = withAlpha ? 3 : -1;
    if (fmt == Format::Png || fmt == Format::Tiff) {
        // We un-premultiply in float ourselves; tell OpenImageIO the data is unassociated so
        // it neither converts it again nor marks TIFF alpha as associated.
        spec.attribute("oiio:UnassociatedAlpha", 1);
    }
    if (fmt == Format::Exr || fmt == Format::Tiff) spec.attribute("compression", "zip");
    if (fmt == Format::Jpeg) spec.attribute("Compression", "jpeg:95");

    std::vector<uint8_t> u8;
    std::vector<uint16_t> u16;
    const void* data = nullptr;
    if (fmt == Format::Exr) {
        data = img.pixels().data();
    } else if (fmt == Format::Tiff) {
        u16 = quantize<uint16_t>(img, true, 65535.0);
        data = u16.data();
    } else {
        u8 = quantize<uint8_t>(img, withAlpha, 255.0);
        data = u8.data();
    }

    auto fail = [&](const std::string& why) {
        removeQuietly(tmp);
        throw Error(path + ": cannot write image: " + why);
    };
    {
        auto out = OIIO::ImageOutput::create(tmp);
        if (!out) fail(OIIO::geterror());
        if (!out->open(tmp, spec)) {
            std::string why = out->geterror();
            out.reset();
            fail(why.empty() ? std::string("open failed") : why);
        }
        if (!out->write_image(type, data)) {
            std::string why = out->geterror();
            out->close();
            out.reset();
            fail(why.empty() ? std::string("write failed") : why);
        }
        if (!out->close()) {
            std::string why = out->geterror();
            out.reset();
            fail(why.empty() ? std::string("close failed") : why);
        }
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) fail("rename from " + tmp + " failed: " + ec.message());
}

Image readImage(const std::string& path) {
    OIIO::ImageSpec config;
    // Get the file's own values; premultiply below in float where the file is unassociated.
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(path, &config);
    if (!in) {
        std::string why = OIIO::geterror();
        throw InputError(path + ": cannot read image: " + (why.empty() ? "open failed" : why));
    }
    const OIIO::ImageSpec spec = in->spec();
    const int w = spec.width, h = spec.height, nch = spec.nchannels;
    if (w <= 0 || h <= 0 || nch <= 0 || spec.depth > 1) {
        std::ostringstream s;
        s << path << ": unsupported image layout " << w << "x" << h << "x" << spec.depth << " with "
          << nch << " channels (expected a 2D image)";
        throw InputError(s.str());
    }
    std::vector<float> buf(std::size_t(w) * std::size_t(h) * std::size_t(nch));
    if (!in->read_image(0, 0, 0, nch, OIIO::TypeDesc::FLOAT, buf.data())) {
        std::string why = in->geterror();
        in->close();
        throw InputError(path + ": cannot read image: " + (why.empty() ? "read failed" : why));
    }
    in->close();

    int alpha = spec.alpha_channel;
    if (alpha < 0 && nch == 2) alpha = 1;
    if (alpha < 0 && nch == 4) alpha = 3;
    if (alpha >= nch) alpha = -1;
    // Colour channels: the first (up to three) non-alpha channels.
    std::vector<int> colour;
    for (int c = 0; c < nch && colour.size() < 3; ++c)
        if (c != alpha) colour.push_back(c);
    const bool unassociated = alpha >= 0 && spec.get_int_attribute("oiio:UnassociatedAlpha", 0);

    Image img(w, h);
    float* d = img.pixels().data();
    const std::size_t n = std::size_t(w) * std::size_t(h);
    for (std::size_t i = 0; i < n; ++i) {
        const float* s = buf.data() + i * std::size_t(nch);
        float rgb[3];
        if (colour.size() >= 3) {
            for (int c = 0; c < 3; ++c) rgb[c] = s[colour[std::size_t(c)]];
        } else if (!colour.empty()) {
            rgb[0] = rgb[1] = rgb[2] = s[colour[0]];  // grey
        } else {
            rgb[0] = rgb[1] = rgb[2] = 0.0f;
        }
        const float a = alpha >= 0 ? s[alpha] : 1.0f;
        for (int c = 0; c < 3; ++c) d[4 * i + std::size_t(c)] = unassociated ? rgb[c] * a : rgb[c];
        d[4 * i + 3] = a;
    }
    return img;
}

ImageDiff compareImages(const Image& a, const Image& b) {
    if (a.width() != b.width() || a.height() != b.height()) {
        std::ostringstream s;
        s << "compareImages: sizes differ (" << a.width() << "x" << a.height() << " vs "
          << b.width() << "x" << b.height() << ")";
        throw Error(s.str());
    }
    ImageDiff d;
    const std::vector<float>& pa = a.pixels();
    const std::vector<float>& pb = b.pixels();
    double sum = 0.0, mx = 0.0;
    for (std::size_t i = 0; i < pa.size(); ++i) {
        const double e = double(pa[i]) - double(pb[i]);
        sum += e * e;
        mx = std::max(mx, std::fabs(e));
    }
    d.rmse = pa.empty() ? 0.0 : std::sqrt(sum / double(pa.size()));
    d.maxError = mx;
    d.psnr =
        d.rmse == 0.0 ? std::numeric_limits<double>::infinity() : 20.0 * std::log10(1.0 / d.rmse);
    return d;
}

}  // namespace fsw
