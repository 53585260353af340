// fsw.Renderer: a fsw::Renderer made from keyword options named as the CLI's (fsw render),
// rendering into numpy arrays with the GIL released, Ctrl-C and progress callbacks through
// RenderControl.
#include <atomic>
#include <cmath>
#include <cstring>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "common.hpp"

namespace fswpy {

namespace {

const char* const kOptionNames[] = {
    "step",       "zoom",      "window", "border", "precision",
    "classify",   "filter",    "lookup", "buffer", "opacity_correction",
    "table_size", "shading",   "warp",   "ert",    "threads",
    "skip_empty", "max_memory"};

std::string optionList() {
    std::string s;
    for (const char* n : kOptionNames) s += std::string(s.empty() ? "" : ", ") + n;
    return s;
}

std::string reprOf(const py::handle& h) {
    return py::str(py::repr(h));
}

template <typename T>
T number(const py::handle& value, const char* name, const char* expected) {
    if (py::isinstance<py::bool_>(value) ||
        !(py::isinstance<py::int_>(value) ||
          (std::is_floating_point<T>::value && py::isinstance<py::float_>(value)) ||
          py::hasattr(value, "__index__") ||
          (std::is_floating_point<T>::value && py::hasattr(value, "__float__"))))
        inputError(std::string(name) + "=" + reprOf(value) + " (expected " + expected + ")");
    try {
        return value.cast<T>();
    } catch (const py::cast_error&) {
        inputError(std::string(name) + "=" + reprOf(value) + " (expected " + expected + ")");
    }
}

std::string choice(const py::handle& value, const char* name, const std::set<std::string>& ok) {
    std::string list;
    for (const auto& c : ok) list += (list.empty() ? "" : " or ") + c;
    if (!py::isinstance<py::str>(value))
        inputError(std::string(name) + "=" + reprOf(value) + " (expected " + list + ")");
    const auto s = value.cast<std::string>();
    if (!ok.empty() && !ok.count(s))
        inputError(std::string(name) + "='" + s + "' (expected " + list + ")");
    return s;
}

bool flag(const py::handle& value, const char* name) {
    if (py::isinstance<py::bool_>(value)) return value.cast<bool>();
    if (py::isinstance<py::str>(value)) {
        const auto s = value.cast<std::string>();
        if (s == "on") return true;
        if (s == "off") return false;
    }
    inputError(std::string(name) + "=" + reprOf(value) + " (expected True or False, or on/off)");
}

}  // namespace

// RenderOptions from the keywords, with the CLI's names and checks (host/cli/render_command.cpp);
// validateOptions (in makeRenderer) checks the rest against the method.
fsw::RenderOptions parseOptions(const std::string& method, const std::string& backend,
                                const py::object& device, const py::kwargs& kw) {
    fsw::RenderOptions o;
    o.method = fsw::parseMethod(method);
    o.backend = fsw::parseBackend(backend);
    const std::set<std::string> known(std::begin(kOptionNames), std::end(kOptionNames));
    for (const auto& item : kw) {
        const auto key = item.first.cast<std::string>();
        if (!known.count(key))
            inputError("Renderer: unknown keyword '" + key +
                       "' (accepted: method, backend, "
                       "device, " +
                       optionList() + ")");
    }
    auto get = [&](const char* k) -> py::object {
        return kw.contains(k) ? py::object(kw[k]) : py::object();
    };
    if (auto v = get("step")) o.fourier.step = number<double>(v, "step", "a number of voxels");
    if (auto v = get("zoom")) o.fourier.zoom = number<double>(v, "zoom", "a number, 0 = auto");
    if (auto v = get("window"))
        o.fourier.window =
            fsw::parseSpectralWindow(choice(v, "window", {"none", "bartlett", "hann", "hamming"}));
    if (auto v = get("border")) o.fourier.border = number<int>(v, "border", "an integer");
    if (auto v = get("precision"))
        o.fourier.doublePrecision = choice(v, "precision", {"float", "double"}) == "double";
    if (auto v = get("classify"))
        o.fourier.classify = choice(v, "classify", {"point", "preintegrated"}) == "preintegrated"
                                 ? fsw::FourierOptions::Classify::Preintegrated
                                 : fsw::FourierOptions::Classify::Point;
    if (auto v = get("filter")) {
        if (o.method != fsw::Method::Spatial)
            inputError("filter=" + reprOf(v) + ": only for method='spatial'");
        o.fourier.filter = fsw::parseFilter(choice(v, "filter", {}));
    }
    if (auto v = get("lookup"))
        o.preintegrated.lookup = choice(v, "lookup", {"nearest", "bilinear"}) == "bilinear"
                                     ? fsw::TableLookup::Bilinear
                                     : fsw::TableLookup::Nearest;
    if (auto v = get("buffer"))
        o.preintegrated.buffer = choice(v, "buffer", {"slice", "image"}) == "image"
                                     ? fsw::PreintegratedOptions::Buffer::Image
                                     : fsw::PreintegratedOptions::Buffer::Slice;
    if (auto v = get("opacity_correction"))
        o.preintegrated.opacityCorrection = flag(v, "opacity_correction");
    if (auto v = get("table_size")) {
        o.preintegrated.tableSize = number<int>(v, "table_size", "an integer in 2..4096");
        if (o.preintegrated.tableSize < 2 || o.preintegrated.tableSize > 4096)
            inputError("table_size=" + reprOf(v) + " (expected an integer in 2..4096)");
    }
    if (auto v = get("shading")) o.shading.enabled = flag(v, "shading");
    if (auto v = get("warp")) o.warp = fsw::parseWarpFilter(choice(v, "warp", {}));
    if (auto v = get("ert")) {
        o.ertThreshold = number<double>(v, "ert", "an opacity in [0, 1]");
        if (!(o.ertThreshold >= 0 && o.ertThreshold <= 1))
            inputError("ert=" + reprOf(v) + " (expected an opacity in [0, 1]; 1 = off)");
    }
    if (auto v = get("threads")) {
        o.threads = number<int>(v, "threads", "an integer >= 0");
        if (o.threads < 0) inputError("threads=" + reprOf(v) + " (expected >= 0, 0 = all cores)");
    }
    if (auto v = get("skip_empty")) o.skipEmpty = flag(v, "skip_empty");
    if (auto v = get("max_memory")) {
        const int64_t bytes = number<int64_t>(v, "max_memory", "a number of bytes >= 0");
        if (bytes < 0)
            inputError("max_memory=" + reprOf(v) + " (expected bytes >= 0, 0 = what is available)");
        o.memoryBudget = uint64_t(bytes);
    }
    if (o.backend == fsw::Backend::OpenCL) {
        const int requested =
            device.is_none() ? -1 : number<int>(device, "device", "a device index >= 0");
        if (requested < -1) inputError("device=" + reprOf(device) + " (expected an index >= 0)");
        o.device = fsw::resolveOpenCLDevice(requested);
    } else if (!device.is_none()) {
        inputError("device=" + reprOf(device) + ": only for backend='opencl'");
    }
    return o;
}

py::dict optionsDict(const fsw::RenderOptions& o) {
    py::dict d;
    d["step"] = o.fourier.step;
    d["zoom"] = o.fourier.zoom;
    d["window"] = fsw::spectralWindowName(o.fourier.window);
    d["border"] = o.fourier.border;
    d["precision"] = o.fourier.doublePrecision ? "double" : "float";
    d["classify"] = o.fourier.classify == fsw::FourierOptions::Classify::Preintegrated
                        ? "preintegrated"
                        : "point";
    d["filter"] = fsw::filterName(o.fourier.filter);
    d["lookup"] = o.preintegrated.lookup == fsw::TableLookup::Bilinear ? "bilinear" : "nearest";
    d["buffer"] =
        o.preintegrated.buffer == fsw::PreintegratedOptions::Buffer::Image ? "image" : "slice";
    d["opacity_correction"] = o.preintegrated.opacityCorrection;
    d["table_size"] = o.preintegrated.tableSize;
    d["shading"] = o.shading.enabled;
    d["warp"] = o.warp == fsw::WarpFilter::Bilinear ? "bilinear" : "catmull-rom";
    d["ert"] = o.ertThreshold;
    d["threads"] = o.threads;
    d["skip_empty"] = o.skipEmpty;
    d["max_memory"] = o.memoryBudget;
    return d;
}

std::pair<int, int> toSize(const py::handle& size) {
    std::vector<int> s;
    try {
        if (py::isinstance<py::int_>(size))
            s = {size.cast<int>(), size.cast<int>()};
        else
            s = size.cast<std::vector<int>>();
    } catch (const py::cast_error&) {
    }
    if (s.size() != 2 || s[0] < 1 || s[1] < 1 || s[0] > 16384 || s[1] > 16384)
        inputError("size=" + reprOf(size) +
                   " (expected (width, height), each 1..16384, or one number)");
    return {s[0], s[1]};
}

fsw::View makeView(double azimuth, double elevation, double roll, double magnify,
                   const py::handle& size) {
    fsw::View view;
    std::tie(view.width, view.height) = toSize(size);
    view.azimuth = azimuth;
    view.elevation = elevation;
    view.roll = roll;
    if (!(magnify > 0 && magnify <= 1000))
        inputError("magnify=" + std::to_string(magnify) + " (expected a number in (0, 1000])");
    view.zoom = magnify;
    return view;
}

namespace {

class PyRenderer {
  public:
    PyRenderer(const py::object& volume, const std::string& method, const std::string& backend,
               const py::object& device, const py::kwargs& kw)
        : volume_(toVolume(volume)) {
        const fsw::RenderOptions o = parseOptions(method, backend, device, kw);
        if (o.backend == fsw::Backend::OpenCL)
            deviceName_ = fsw::listOpenCLDevices()[std::size_t(o.device)].name;
        const fsw::VolumeView view = volume_->view;
        py::gil_scoped_release release;
        renderer_ = fsw::makeRenderer(view, o);
    }

    py::array_t<float> render(const py::object& tfObj, double azimuth, double elevation,
                              double roll, double magnify, const py::object& size,
                              const py::object& out, const py::object& progress) {
        const fsw::View view = makeView(azimuth, elevation, roll, magnify, size);
        const auto range = volume_->view.range();
        const fsw::TransferFunction tf = toTransferFunction(tfObj, range.lo, range.hi);
        if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
            inputError("progress=" + reprOf(progress) + " (expected a callable or None)");

        const py::ssize_t h = view.height, w = view.width;
        py::array_t<float> result;
        if (out.is_none()) {
            result = py::array_t<float>({h, w, py::ssize_t(4)});
        } else {
            const auto want = "(" + std::to_string(h) + ", " + std::to_string(w) + ", 4)";
            if (!py::isinstance<py::array>(out))
                inputError("out=: expected a numpy float32 array of shape " + want);
            auto a = py::reinterpret_borrow<py::array>(out);
            if (!isNativeFloat32(a.dtype()) || a.ndim() != 3 || a.shape(0) != h ||
                a.shape(1) != w || a.shape(2) != 4 || !(a.flags() & py::array::c_style) ||
                !a.writeable())
                inputError("out=: expected a writeable C-contiguous float32 array of shape " +
                           want + ", got " + std::string(py::str(a.dtype().attr("name"))) +
                           " of shape " + reprOf(a.attr("shape")));
            result = py::reinterpret_borrow<py::array_t<float>>(out);
        }
        float* dst = result.mutable_data();
        checkNotReentrant();

        // The progress callback runs on this thread with the GIL released: it takes the GIL,
        // checks for signals (Ctrl-C) and calls the caller's callback; a signal, an exception
        // or a callback returning False raises the cancel flag.
        std::atomic<bool> cancel{false};
        std::unique_ptr<py::error_already_set> pending;
        bool stoppedByCallback = false;
        fsw::RenderControl control;
        control.cancel = &cancel;
        control.progress = [&](double fraction) {
            if (cancel.load()) return;
            py::gil_scoped_acquire gil;
            if (PyErr_CheckSignals() != 0) {
                pending = std::make_unique<py::error_already_set>();
                cancel = true;
                return;
            }
            if (progress.is_none()) return;
            try {
                py::object r = progress(fraction);
                if (r.ptr() == Py_False) {
                    stoppedByCallback = true;
                    cancel = true;
                }
            } catch (py::error_already_set& e) {
                pending = std::make_unique<py::error_already_set>(std::move(e));
                cancel = true;
            }
        };

        std::string cancelled;
        fsw::RenderStats stats;
        {
            py::gil_scoped_release release;
            std::lock_guard<std::mutex> lock(mutex_);
            Busy busy(rendering_);
            try {
                renderer_->render(tf, view, frame_, &stats, &control);
                const fsw::Image& f = frame_;  // const: keeps the image's record of spans
                std::memcpy(dst, f.pixels().data(), f.pixels().size() * sizeof(float));
                stats_ = stats;
                hasStats_ = true;
            } catch (const fsw::Cancelled& e) {
                cancelled = e.what();
            }
        }
        if (pending) throw py::error_already_set(*pending);  // KeyboardInterrupt, the callback's
        if (!cancelled.empty())
            throw fsw::Cancelled(stoppedByCallback ? "render stopped: the progress callback "
                                                     "returned False (" +
                                                         cancelled + ")"
                                                   : cancelled);
        return result;
    }

    void invalidate(const py::object& volume) {
        checkNotReentrant();
        if (!volume.is_none()) volume_ = toVolume(volume);
        const fsw::VolumeView view = volume_->view;
        py::gil_scoped_release release;
        std::lock_guard<std::mutex> lock(mutex_);
        renderer_->invalidate(view);
    }

    py::object stats() {
        checkNotReentrant();
        fsw::RenderStats s;
        {
            py::gil_scoped_release release;
            std::lock_guard<std::mutex> lock(mutex_);
            if (!hasStats_) return py::none();
            s = stats_;
        }
        py::dict d;
        d["total_ms"] = s.totalMs;
        d["composite_ms"] = s.compositeMs;
        d["warp_ms"] = s.warpMs;
        d["preprocess_ms"] = s.preprocessMs;
        d["samples"] = s.samples;
        d["slices"] = s.slices;
        d["inter_width"] = s.interWidth;
        d["inter_height"] = s.interHeight;
        d["sample_distance"] = s.sampleDistance;
        d["zoom"] = py::make_tuple(s.zoom[0], s.zoom[1]);
        return std::move(d);
    }

    template <typename F>
    auto locked(F f) {
        checkNotReentrant();
        py::gil_scoped_release release;
        std::lock_guard<std::mutex> lock(mutex_);
        return f(*renderer_);
    }

    std::shared_ptr<PyVolume> volume() const { return volume_; }
    const std::string& deviceName() const { return deviceName_; }
    fsw::Image intermediate() {
        return locked([](fsw::Renderer& r) { return r.intermediate(); });
    }
    std::string repr() {
        const auto o = locked([](fsw::Renderer& r) { return r.options(); });
        std::ostringstream s;
        s << "fsw.Renderer(method='" << fsw::methodName(o.method) << "', backend='"
          << fsw::backendName(o.backend) << "'";
        if (!deviceName_.empty()) s << ", device=" << o.device << " (" << deviceName_ << ")";
        s << ")";
        return s.str();
    }

  private:
    // The thread inside render() (its progress callback runs there), for checkNotReentrant.
    struct Busy {
        explicit Busy(std::atomic<std::thread::id>& id) : id_(id) {
            id_ = std::this_thread::get_id();
        }
        ~Busy() { id_ = std::thread::id(); }
        std::atomic<std::thread::id>& id_;
    };
    // A progress callback calling its own renderer would wait for itself.
    void checkNotReentrant() const {
        if (rendering_.load() == std::this_thread::get_id())
            throw fsw::Error(
                "Renderer: called from its own progress callback (a renderer is "
                "not re-entrant)");
    }

    std::shared_ptr<PyVolume> volume_;  // keeps the array alive for invalidate()
    std::unique_ptr<fsw::Renderer> renderer_;
    fsw::Image frame_;  // kept across frames: the library reuses its memory
    fsw::RenderStats stats_;
    bool hasStats_ = false;
    std::string deviceName_;
    std::atomic<std::thread::id> rendering_{};
    std::mutex mutex_;  // one renderer is not re-entrant: calls from two threads wait in turn
};

}  // namespace

py::array_t<float> imageToArray(const fsw::Image& image) {
    py::array_t<float> a({py::ssize_t(image.height()), py::ssize_t(image.width()), py::ssize_t(4)});
    std::memcpy(a.mutable_data(), image.pixels().data(), image.pixels().size() * sizeof(float));
    return a;
}

void bindRenderer(py::module_& m) {
    py::class_<PyRenderer> cls(m, "Renderer", R"doc(
Renderer(volume, method="fourier", backend="cpu", device=None, **options)

A renderer of one volume: it reads the volume once when made (and again on invalidate()),
keeps its own preprocessed representation and its caches, and renders frames of any view.

volume: an fsw.Volume (fsw.volume, fsw.load, fsw.marschner_lobb) or a numpy array (viewed
    as by fsw.volume(array)).
method: "fourier" (Fourier-domain shear-warp), "classic", "preintegrated", or "spatial" (the
    Fourier pipeline with spatial filters).
backend: "cpu" or "opencl"; device: the OpenCL device index (fsw.devices()), None = the
    environment variable FSW_DEVICE, else 0.

Options (the CLI's `fsw render` options, same names with '_' for '-'; a method refuses
options of another method's group set away from their defaults):
    step=0.5            fourier/spatial: ray sampling distance in voxels
    zoom=0              fourier/spatial: intermediate pixels per voxel (0 = auto)
    window="none"       fourier: spectral window none, bartlett, hann or hamming
    border=1            fourier/spatial: zero border in voxels before the FFT
    precision="float"   fourier: "float" or "double" (the reference path)
    classify="point"    fourier/spatial: "point" or "preintegrated"
    filter="do-c3-4ef"  spatial only: reconstruction filter (do-c0-1ef, do-c1-3ef, ...)
    lookup="nearest"    pre-integration table lookup: "nearest" or "bilinear"
    buffer="slice"      preintegrated: "slice" or "image" (same image)
    opacity_correction=True   preintegrated: table corrected to the slab length
    table_size=256      pre-integration table entries per axis, 2..4096
    shading=False       Blinn-Phong shading with a headlight
    warp="catmull-rom"  warp filter: "bilinear" or "catmull-rom"
    ert=0.99            early ray termination opacity (1 = off)
    threads=0           worker threads (0 = all cores)
    skip_empty=True     empty-space skipping (same image; the CLI's --no-skip turns it off)
    max_memory=0        bytes the renderer may hold (0 = what is available; the CLI's
                        --max-memory): other axes' slice stacks are dropped to stay under it,
                        a frame that cannot fit raises fsw.InputError
Unknown keywords and out-of-range values raise fsw.InputError naming them.

Threads: rendering releases the GIL, so renderers in different Python threads render at
the same time; calls on one renderer from two threads wait for each other.)doc");
    cls.attr("__module__") = "fsw";
    cls.def(py::init<const py::object&, const std::string&, const std::string&, const py::object&,
                     const py::kwargs&>(),
            py::arg("volume"), py::arg("method") = "fourier", py::arg("backend") = "cpu",
            py::arg("device") = py::none())
        .def("render", &PyRenderer::render, py::arg("tf"), py::arg("azimuth") = 0.0,
             py::arg("elevation") = 0.0, py::arg("roll") = 0.0, py::arg("magnify") = 1.0,
             py::arg("size") = py::make_tuple(512, 512), py::arg("out") = py::none(),
             py::arg("progress") = py::none(), R"doc(
Renders one frame; returns an (height, width, 4) float32 array of premultiplied RGBA, row 0
at the top.

tf: an fsw.TransferFunction, a preset name, or a JSON file path ("data" units use the
    volume's value_range).
azimuth, elevation, roll: rotation of the volume in degrees: azimuth about the vertical
    axis first, then elevation about the horizontal axis, then roll about the viewing axis.
    All zero: looking along -z, x to the right, y up.
magnify: 1 fits the volume's bounding sphere to the smaller image side; (0, 1000].
size: (width, height) in pixels, each 1..16384, or one number for a square.
out: a writeable C-contiguous float32 array of shape (height, width, 4), reused across
    frames (no allocation per frame) and returned. The frame is rendered into an image the
    renderer keeps and copied into out (about 0.1 ms for 512^2).
progress: called as progress(fraction) on this thread (with the GIL) at least once per slice
    batch of a Fourier or spatial frame and with 1.0 at the end; returning False cancels the
    render (fsw.Cancelled), an exception it raises cancels it and is re-raised.

Ctrl-C (SIGINT) during a render raises the library's cancel flag: the frame stops within
tens of milliseconds and KeyboardInterrupt is raised. The GIL is released while rendering.
Raises fsw.InputError for bad arguments, fsw.Cancelled, fsw.Error for other failures.)doc")
        .def_property_readonly("stats", &PyRenderer::stats,
                               "The last frame's figures as a dict (total_ms, composite_ms, "
                               "warp_ms, preprocess_ms, samples, slices, inter_width, "
                               "inter_height, sample_distance, zoom), None before the first.")
        .def("invalidate", &PyRenderer::invalidate, py::arg("volume") = py::none(),
             "Reads the volume again: after its data changed, or another volume (an "
             "fsw.Volume or an array) given here, which the renderer then keeps.")
        .def_property_readonly("volume", &PyRenderer::volume, "The fsw.Volume it renders.")
        .def_property_readonly(
            "method",
            [](PyRenderer& r) {
                return fsw::methodName(r.locked([](fsw::Renderer& x) { return x.method(); }));
            },
            "The method name.")
        .def_property_readonly(
            "backend",
            [](PyRenderer& r) {
                return fsw::backendName(r.locked([](fsw::Renderer& x) { return x.backend(); }));
            },
            "The backend name, cpu or opencl.")
        .def_property_readonly(
            "device",
            [](PyRenderer& r) -> py::object {
                if (r.deviceName().empty()) return py::none();
                return py::str(r.deviceName());
            },
            "The OpenCL device's name, None on the CPU.")
        .def_property_readonly(
            "options",
            [](PyRenderer& r) {
                return optionsDict(r.locked([](fsw::Renderer& x) { return x.options(); }));
            },
            "Every option as a dict of the keyword names (the effective values).")
        .def_property_readonly(
            "memory_bytes",
            [](PyRenderer& r) {
                return r.locked([](fsw::Renderer& x) { return x.memoryBytes(); });
            },
            "Bytes the renderer holds: its volume representation, caches, the last frame.")
        .def_property_readonly(
            "intermediate", [](PyRenderer& r) { return imageToArray(r.intermediate()); },
            "The last frame's intermediate (sheared, unwarped) image, premultiplied RGBA.")
        .def("__repr__", &PyRenderer::repr);
}

}  // namespace fswpy
