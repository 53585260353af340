// fsw render: render a volume (or the built-in dataset) to an image file.
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <system_error>

#include "commands.hpp"
#include "fsw/backend.hpp"
#include "fsw/error.hpp"
#include "fsw/render.hpp"
#include "fsw/renderer.hpp"
#include "render_args.hpp"
#include "volume_options.hpp"

namespace fsw::cli {

// -o: a path that cannot be written (missing folder, read-only or virtual file system, name
// too long) is bad input, refused before the volume is loaded. writeImage writes
// "<path>.tmp<ext>" first and renames it, so that is the name probed (and removed).
void checkOutputPath(const std::string& path, const std::string& flag, const std::string& what) {
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    std::error_code ec;
    if (!parent.empty() && !std::filesystem::is_directory(parent, ec))
        throw InputError(
            flag + " " + path + ": cannot write " + what + ": folder " + parent.string() +
            (std::filesystem::exists(parent, ec) ? " is not a folder" : " does not exist") +
            " (expected a path in an existing, writable folder)");
    const std::string tmp = path + ".tmp" + std::filesystem::path(path).extension().string();
    errno = 0;
    std::FILE* probe = std::fopen(tmp.c_str(), "wb");
    if (!probe) {
        const int err = errno;
        throw InputError(flag + " " + path + ": cannot write " + what + ": cannot create " + tmp +
                         " (" + std::strerror(err) + "; expected a path in a writable folder)");
    }
    std::fclose(probe);
    std::filesystem::remove(tmp, ec);
}

namespace {

std::pair<int, int> parseSize(const std::string& s) {
    int w = 0, h = 0;
    char x = 0, extra = 0;
    std::istringstream in(s);
    if (!(in >> w >> x >> h) || (x != 'x' && x != 'X') || (in >> extra) || w <= 0 || h <= 0 ||
        w > 16384 || h > 16384)
        throw InputError("--size: '" + s +
                         "' (expected WIDTHxHEIGHT, each 1..16384, e.g. 512x512)");
    return {w, h};
}

bool parseBackground(const std::string& s, std::array<float, 3>& rgb) {
    if (s == "none") return false;
    std::istringstream in(s);
    char c1 = 0, c2 = 0;
    if (!(in >> rgb[0] >> c1 >> rgb[1] >> c2 >> rgb[2]) || c1 != ',' || c2 != ',')
        throw InputError("--background: '" + s + "' (expected R,G,B in [0, 1] or none)");
    for (float v : rgb)
        if (!(v >= 0 && v <= 1))
            throw InputError("--background: '" + s + "' (components must lie in [0, 1])");
    return true;
}

// A progress line on stderr for renders that take longer than half a second, redrawn at most
// every 0.2 s (through RenderControl::progress).
class ProgressBar {
  public:
    ProgressBar(std::string what, bool enabled) : what_(std::move(what)), enabled_(enabled) {}
    ProgressBar(const ProgressBar&) = delete;
    ProgressBar& operator=(const ProgressBar&) = delete;
    // A render that threw leaves the line open: the error goes on a line of its own.
    ~ProgressBar() {
        if (shown_ && !finished_) std::fprintf(stderr, "\n");
    }
    void update(double fraction) {
        if (!enabled_) return;
        const double t = seconds();
        if (t < 0.5 || t - last_ < 0.2) return;
        last_ = t;
        shown_ = true;
        const int width = 30, filled = int(fraction * width + 0.5);
        std::fprintf(stderr, "\r%s [%s%s] %3d%%", what_.c_str(), std::string(filled, '#').c_str(),
                     std::string(width - filled, ' ').c_str(), int(fraction * 100 + 0.5));
        std::fflush(stderr);
    }
    void finish() {
        if (!shown_) return;
        last_ = 0;  // the last line always drawn
        update(1.0);
        std::fprintf(stderr, "\n");
        finished_ = true;
    }

  private:
    double seconds() const {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    }
    std::string what_;
    bool enabled_;
    bool shown_ = false, finished_ = false;
    double last_ = 0;
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace

void addRenderOptions(CLI::App& sub, RenderArgs& a) {
    a.volume.add(sub, true);
    sub.add_option("-o,--output", a.output,
                   "Output image: .png (8-bit), .exr (float), .tif (16-bit)")
        ->capture_default_str();
    sub.add_option("--method", a.method,
                   "Renderer: fourier, classic, preintegrated or spatial (the Fourier "
                   "pipeline with spatial filters, --filter)")
        ->capture_default_str();
    sub.add_option("--size", a.size, "Output size WxH")->capture_default_str();
    sub.add_option("--azimuth", a.azimuth, "Rotation about the vertical axis, degrees")
        ->capture_default_str();
    sub.add_option("--elevation", a.elevation, "Rotation about the horizontal axis, degrees")
        ->capture_default_str();
    sub.add_option("--roll", a.roll, "Rotation about the viewing axis, degrees")
        ->capture_default_str();
    sub.add_option("--magnify", a.magnify, "1: the volume's bounding sphere fits the image")
        ->capture_default_str();
    sub.add_option("--step", a.fourier.step,
                   "fourier: ray sampling distance in voxels (any view direction)")
        ->capture_default_str();
    sub.add_option("--zoom", a.fourier.zoom,
                   "fourier: intermediate-image pixels per voxel (zero-padding zoom, 1..64; "
                   "0: the output's pixels per voxel, 1..8)")
        ->capture_default_str();
    sub.add_option("--window", a.window, "fourier: spectral window none, bartlett, hann or hamming")
        ->capture_default_str();
    sub.add_option("--border", a.fourier.border,
                   "fourier: zero border in voxels around the volume before the FFT")
        ->capture_default_str();
    sub.add_option("--precision", a.precision, "fourier: float, or double (the reference path)")
        ->capture_default_str();
    sub.add_option("--classify", a.classify,
                   "fourier: point (transfer function at each sample) or preintegrated (table "
                   "of the slab between consecutive slices)")
        ->capture_default_str();
    sub.add_option("--filter", a.filter,
                   "spatial: reconstruction filter do-c0-1ef (linear), do-c1-3ef (catmull-rom), "
                   "dn-c2-2ef (b-spline), do-c2-2ef, do-c3-4ef (default) or dn-c3-4ef");
    sub.add_option("--lookup", a.lookup, "preintegrated: table lookup nearest or bilinear")
        ->capture_default_str();
    sub.add_option("--buffer", a.buffer,
                   "preintegrated: buffer slices, slice (two slice-sized) or image (one "
                   "intermediate-image-sized); the same image")
        ->capture_default_str();
    sub.add_option("--opacity-correction", a.opacityCorrection,
                   "preintegrated: on (table corrected to the view's slab length) or off")
        ->capture_default_str();
    sub.add_option("--table-size", a.tableSize,
                   "preintegrated: pre-integration table entries per axis (2..4096)")
        ->check(CLI::Range(2, 4096))
        ->capture_default_str();
    a.isoOption =
        sub.add_option("--iso", a.iso,
                       "Iso-surface at this data value (a solid: opaque from the value up); "
                       "overrides --tf");
    sub.add_option(
        "--tf", a.tf,
        "Transfer function: a JSON file or a preset (grey-ramp, ct-bone, iso-peak, "
        "ml-iso, iso-solid); default iso-solid for the built-in volume, grey-ramp otherwise");
    sub.add_flag("--shading", a.shading, "Blinn-Phong shading (headlight) from gradients");
    sub.add_option("--threads", a.threads, "Worker threads (0 = all cores)")->capture_default_str();
    sub.add_option("--warp", a.warp, "Warp filter: bilinear or catmull-rom")->capture_default_str();
    sub.add_option("--ert", a.ert, "Early ray termination opacity (1 = off)")
        ->check(CLI::Range(0.0, 1.0))
        ->capture_default_str();
    sub.add_option("--background", a.background, "Background R,G,B in [0,1], or none (keep alpha)")
        ->capture_default_str();
    sub.add_flag("--no-skip", a.noSkip, "Disable empty-space skipping (same image, slower)");
    sub.add_option("--max-memory", a.maxMemory,
                   "Memory the renderer may hold, e.g. 8G or 512M (default: what the machine "
                   "has available); classic and preintegrated drop other axes' slice stacks "
                   "to stay under it and refuse a frame that cannot");
    sub.add_option("--backend", a.backend,
                   "Compute backend: cpu, opencl, or auto (an OpenCL GPU if there is one, else "
                   "the CPU; default: $FSW_BACKEND, else cpu)");
    sub.add_option("--device", a.device,
                   "OpenCL device index, see `fsw devices` (default: $FSW_DEVICE, else 0)")
        ->check(CLI::NonNegativeNumber);
    sub.add_flag("-q,--quiet", a.quiet, "Print nothing on success");
}

uint64_t parseByteSize(const std::string& text, const std::string& flag) {
    const auto bad = [&] {
        return InputError(flag + ": '" + text +
                          "' (expected a size such as 8G, 512M, 300K or a number of bytes)");
    };
    std::size_t used = 0;
    double value = 0;
    try {
        value = std::stod(text, &used);
    } catch (const std::exception&) {
        throw bad();
    }
    std::string unit = text.substr(used);
    for (char& c : unit) c = char(std::toupper(static_cast<unsigned char>(c)));
    // "", "B", or K, M, G, T alone or followed by "B", "i" or "iB" (binary multiples every way).
    const std::string units = "KMGT";
    double scale = 1;
    if (!unit.empty() && unit != "B") {
        const std::string suffix = unit.substr(1);
        if (units.find(unit[0]) == std::string::npos ||
            (!suffix.empty() && suffix != "B" && suffix != "I" && suffix != "IB"))
            throw bad();
        scale = std::pow(1024.0, double(units.find(unit[0]) + 1));
    }
    if (!std::isdigit(static_cast<unsigned char>(text[0])) && text[0] != '.') throw bad();
    const double bytes = value * scale;
    if (!(bytes >= 1) || bytes > 1e18) throw bad();
    return uint64_t(bytes);
}

RenderPlan planRender(const RenderArgs& a, bool resolveDevice) {
    RenderPlan p;
    RenderOptions& o = p.options;
    if (!a.maxMemory.empty()) o.memoryBudget = parseByteSize(a.maxMemory, "--max-memory");
    o.method = parseMethod(a.method);
    o.warp = parseWarpFilter(a.warp);
    o.shading.enabled = a.shading;
    o.threads = a.threads;
    o.ertThreshold = a.ert;
    o.skipEmpty = !a.noSkip;
    o.fourier = a.fourier;
    o.fourier.window = parseSpectralWindow(a.window);
    if (a.precision != "float" && a.precision != "double")
        throw InputError("--precision: '" + a.precision + "' (expected float or double)");
    o.fourier.doublePrecision = a.precision == "double";
    if (a.classify != "point" && a.classify != "preintegrated")
        throw InputError("--classify: '" + a.classify + "' (expected point or preintegrated)");
    o.fourier.classify = a.classify == "preintegrated" ? FourierOptions::Classify::Preintegrated
                                                       : FourierOptions::Classify::Point;
    if (!a.filter.empty()) {
        if (o.method != Method::Spatial)
            throw InputError("--filter " + a.filter + ": only for --method spatial");
        o.fourier.filter = parseFilter(a.filter);
    }
    if (a.lookup != "nearest" && a.lookup != "bilinear")
        throw InputError("--lookup: '" + a.lookup + "' (expected nearest or bilinear)");
    o.preintegrated.lookup = a.lookup == "bilinear" ? TableLookup::Bilinear : TableLookup::Nearest;
    if (a.buffer != "slice" && a.buffer != "image")
        throw InputError("--buffer: '" + a.buffer + "' (expected slice or image)");
    o.preintegrated.buffer = a.buffer == "image" ? PreintegratedOptions::Buffer::Image
                                                 : PreintegratedOptions::Buffer::Slice;
    if (a.opacityCorrection != "on" && a.opacityCorrection != "off")
        throw InputError("--opacity-correction: '" + a.opacityCorrection +
                         "' (expected on or off)");
    o.preintegrated.opacityCorrection = a.opacityCorrection == "on";
    o.preintegrated.tableSize = a.tableSize;
    // The backend: --backend, else $FSW_BACKEND, else cpu; "auto" takes the first OpenCL GPU,
    // else the CPU (without resolveDevice: the CPU, no OpenCL call).
    const char* envBackend = std::getenv("FSW_BACKEND");
    const std::string chosen = !a.backend.empty() ? a.backend : envBackend ? envBackend : "";
    const auto deviceName = [](int d) {
        return "opencl device " + std::to_string(d) + ": " +
               listOpenCLDevices()[std::size_t(d)].name;
    };
    if (chosen == "auto") {
        int gpu = -1;
        o.backend = resolveDevice ? autoBackend(&gpu) : Backend::Cpu;
        o.device = gpu;
        if (gpu >= 0) p.where = deviceName(gpu);
        p.note = "--backend auto: " + (gpu >= 0 ? "the OpenCL GPU " + p.where
                                                : std::string("the CPU (no OpenCL GPU found)"));
    } else {
        o.backend = a.backend.empty() ? backendFromEnv() : parseBackend(a.backend);
        if (o.backend == Backend::OpenCL) {
            // Fails early (before loading the volume) when there is no such device.
            o.device = resolveDevice ? resolveOpenCLDevice(a.device) : a.device;
            p.where = resolveDevice ? deviceName(o.device) : "opencl";
        }
    }
    View& view = p.view;
    std::tie(view.width, view.height) = parseSize(a.size);
    view.azimuth = a.azimuth;
    view.elevation = a.elevation;
    view.roll = a.roll;
    view.zoom = a.magnify;
    if (!(a.magnify > 0 && a.magnify <= 1000))
        throw InputError("--magnify: " + std::to_string(a.magnify) +
                         " (expected a number in (0, 1000])");
    p.opaque = parseBackground(a.background, p.background);
    return p;
}

uint64_t imageCopyBytes(const RenderPlan& plan) {
    const uint64_t pixels = uint64_t(plan.view.width) * uint64_t(plan.view.height);
    return (plan.opaque ? pixels * 4 * sizeof(float) : 0) + pixels * 16;
}

std::function<int()> addRenderCommand(CLI::App& app) {
    auto a = std::make_shared<RenderArgs>();
    addRenderOptions(*app.add_subcommand("render", "Render a volume to an image (PNG, EXR, TIFF)"),
                     *a);
    return [a]() {
        const RenderPlan plan = planRender(*a);
        if (!plan.note.empty() && !a->quiet) std::fprintf(stderr, "fsw: %s\n", plan.note.c_str());
        const View& view = plan.view;
        checkOutputPath(a->output);
        const Volume vol = a->volume.load();
        std::string tfSpec =
            !a->tf.empty() ? a->tf : (a->volume.builtIn() ? "iso-solid" : "grey-ramp");
        TransferFunction tf = TransferFunction::fromSpec(tfSpec, vol.rangeMin(), vol.rangeMax());
        if (a->isoOption->count() > 0) {
            const double span = vol.rangeMax() - vol.rangeMin();
            const double v = span > 0 ? (a->iso - vol.rangeMin()) / span : 0.5;
            if (!(v > 0 && v < 1))
                throw InputError(
                    "--iso " + std::to_string(a->iso) + ": outside the volume's value range (" +
                    std::to_string(vol.rangeMin()) + ", " + std::to_string(vol.rangeMax()) + ")");
            tf = TransferFunction::isoSolid(v);
            tfSpec = "iso " + std::to_string(a->iso);
        }
        RenderStats stats;
        std::unique_ptr<Renderer> renderer = makeRenderer(vol, plan.options);
        renderer->checkFrameMemory(view, imageCopyBytes(plan));
        ProgressBar bar(a->method, !a->quiet);
        RenderControl control;
        control.progress = [&bar](double f) { bar.update(f); };
        Image img = renderer->render(tf, view, &stats, &control);
        bar.finish();
        if (plan.opaque) img = overBackground(img, plan.background);
        writeImage(a->output, img);
        if (!a->quiet)
            std::printf("fsw: rendered %s (%s, %dx%d, %s, %s) in %.1f ms -> wrote %s\n",
                        a->volume.describe().c_str(), a->method.c_str(), view.width, view.height,
                        tfSpec.c_str(), plan.where.c_str(), stats.totalMs, a->output.c_str());
        return 0;
    };
}

}  // namespace fsw::cli
