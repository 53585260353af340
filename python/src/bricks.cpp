// Sort-last rendering of bricks from Python (fsw/brick.hpp): fsw.split_into_slabs, fsw.Brick,
// fsw.BrickRenderer, fsw.compositing_order, fsw.composite_behind, fsw.warp_intermediate. With
// mpi4py (or processes, threads of one's own) each part of a volume renders on its own.
#include <cstring>
#include <mutex>

#include "common.hpp"

namespace fswpy {

namespace {

fsw::Dims toDims(const py::handle& h, const char* name) {
    std::vector<int64_t> d;
    try {
        d = h.cast<std::vector<int64_t>>();
    } catch (const py::cast_error&) {
    }
    if (d.size() != 3 || d[0] < 1 || d[1] < 1 || d[2] < 1)
        inputError(std::string(name) + "=" + std::string(py::str(py::repr(h))) +
                   " (expected (nx, ny, nz), each positive)");
    return {d[0], d[1], d[2]};
}

fsw::Vec3d toSpacing(const py::handle& h) {
    std::vector<double> s;
    try {
        s = h.cast<std::vector<double>>();
    } catch (const py::cast_error&) {
    }
    if (s.size() != 3)
        inputError("spacing=" + std::string(py::str(py::repr(h))) + " (expected (sx, sy, sz))");
    return {s[0], s[1], s[2]};
}

// A C-contiguous (h, w, 4) float32 array, checked.
py::array_t<float> rgbaArray(const py::handle& h, const char* name, bool writeable) {
    if (!py::isinstance<py::array>(h)) inputError(std::string(name) + ": expected a numpy array");
    auto a = py::reinterpret_borrow<py::array>(h);
    if (!isNativeFloat32(a.dtype()) || a.ndim() != 3 || a.shape(2) != 4 ||
        !(a.flags() & py::array::c_style) || (writeable && !a.writeable()))
        inputError(std::string(name) + ": expected a " + (writeable ? "writeable " : "") +
                   "C-contiguous float32 array of shape (height, width, 4)");
    return py::reinterpret_borrow<py::array_t<float>>(a);
}

fsw::Image toImage(const py::array_t<float>& a) {
    fsw::Image img(int(a.shape(1)), int(a.shape(0)));
    std::memcpy(img.pixels().data(), a.data(), img.pixels().size() * sizeof(float));
    return img;
}

py::tuple boxTuple(const fsw::Box& b) {
    return py::make_tuple(py::make_tuple(b.begin[0], b.begin[1], b.begin[2]),
                          py::make_tuple(b.end[0], b.end[1], b.end[2]));
}

// The numpy index (z, y, x slices) of a box of the whole array a[z][y][x].
py::tuple boxSlices(const fsw::Box& b) {
    const auto slice = [](int64_t lo, int64_t hi) {
        return py::slice(py::int_(lo), py::int_(hi), py::none());
    };
    return py::make_tuple(slice(b.begin[2], b.end[2]), slice(b.begin[1], b.end[1]),
                          slice(b.begin[0], b.end[0]));
}

class PyBrickRenderer {
  public:
    PyBrickRenderer(const py::object& volume, const fsw::Brick& brick, const std::string& method,
                    const py::kwargs& kw)
        : volume_(toVolume(volume)) {
        const fsw::RenderOptions o = parseOptions(method, "cpu", py::none(), kw);
        const fsw::VolumeView view = volume_->view;
        py::gil_scoped_release release;
        renderer_ = std::make_unique<fsw::BrickRenderer>(view, brick, o);
    }

    py::array_t<float> renderLayer(const py::object& tfObj, double azimuth, double elevation,
                                   double roll, double magnify, const py::object& size) {
        const fsw::View view = makeView(azimuth, elevation, roll, magnify, size);
        const auto range = volume_->view.range();
        const fsw::TransferFunction tf = toTransferFunction(tfObj, range.lo, range.hi);
        {
            py::gil_scoped_release release;
            std::lock_guard<std::mutex> lock(mutex_);
            renderer_->renderLayer(tf, view, layer_);
        }
        return imageToArray(layer_);
    }

    const fsw::Brick& brick() const { return renderer_->brick(); }

  private:
    std::shared_ptr<PyVolume> volume_;
    std::unique_ptr<fsw::BrickRenderer> renderer_;
    fsw::Image layer_;
    std::mutex mutex_;
};

}  // namespace

void bindBricks(py::module_& m) {
    py::class_<fsw::Brick> brick(m, "Brick", R"doc(
One part of a volume for sort-last rendering: `owned`, the voxels whose samples it renders,
and `stored`, those its renderer holds (owned plus ghost layers within the volume), each a
((x0, y0, z0), (x1, y1, z1)) box of the whole volume's indices (ends exclusive).
`stored_slices` indexes a whole numpy array a[z][y][x] to the brick's voxels (a view, no copy).
Made by fsw.split_into_slabs.)doc");
    brick.attr("__module__") = "fsw";
    brick
        .def_property_readonly(
            "global_dims",
            [](const fsw::Brick& b) {
                return py::make_tuple(b.global[0], b.global[1], b.global[2]);
            },
            "(nx, ny, nz) of the whole volume.")
        .def_property_readonly(
            "owned", [](const fsw::Brick& b) { return boxTuple(b.owned); },
            "((x0, y0, z0), (x1, y1, z1)): the voxels whose samples the brick renders.")
        .def_property_readonly(
            "stored", [](const fsw::Brick& b) { return boxTuple(b.stored); },
            "((x0, y0, z0), (x1, y1, z1)): the voxels its renderer holds (with ghosts).")
        .def_property_readonly(
            "stored_slices", [](const fsw::Brick& b) { return boxSlices(b.stored); },
            "(z, y, x) slices of the whole numpy array: array[brick.stored_slices].")
        .def("__repr__", [](const fsw::Brick& b) {
            return "fsw.Brick(owned=" + std::string(py::str(boxTuple(b.owned))) +
                   ", stored=" + std::string(py::str(boxTuple(b.stored))) + ")";
        });

    m.def("brick_ghost_layers", &fsw::brickGhostLayers,
          "Ghost layers a brick needs on each inner side (3).");
    m.def(
        "split_into_slabs",
        [](const py::object& dims, int parts, const py::object& ghost) {
            return fsw::splitIntoSlabs(
                toDims(dims, "dims"), parts,
                ghost.is_none() ? fsw::brickGhostLayers() : ghost.cast<int>());
        },
        py::arg("dims"), py::arg("parts"), py::arg("ghost") = py::none(), R"doc(
`parts` slabs along z of a volume of dims (nx, ny, nz), their owned slices as even as
possible, each stored box widened by `ghost` slices (default fsw.brick_ghost_layers()).)doc");
    m.def(
        "compositing_order",
        [](const std::vector<fsw::Brick>& bricks, double azimuth, double elevation, double roll,
           double magnify, const py::object& size, const py::object& spacing) {
            return fsw::compositingOrder(bricks, makeView(azimuth, elevation, roll, magnify, size),
                                         toSpacing(spacing));
        },
        py::arg("bricks"), py::arg("azimuth") = 0.0, py::arg("elevation") = 0.0,
        py::arg("roll") = 0.0, py::arg("magnify") = 1.0, py::arg("size") = 512,
        py::arg("spacing") = py::make_tuple(1.0, 1.0, 1.0),
        "The bricks' indices front to back for the view: composite their layers in this order.");
    m.def(
        "composite_behind",
        [](const py::object& front, const py::object& behind) {
            py::array_t<float> f = rgbaArray(front, "front", true);
            const py::array_t<float> b = rgbaArray(behind, "behind", false);
            if (f.shape(0) != b.shape(0) || f.shape(1) != b.shape(1))
                inputError("composite_behind: arrays of different shapes");
            float* fp = f.mutable_data();
            const float* bp = b.data();
            const py::ssize_t n = f.size();
            py::gil_scoped_release release;
            for (py::ssize_t p = 0; p < n; p += 4) {
                const float t = 1.0f - fp[p + 3];
                if (!(t > 0)) continue;
                for (int c = 0; c < 4; ++c) fp[p + c] += t * bp[p + c];
            }
        },
        py::arg("front"), py::arg("behind"),
        "front += (1 - front alpha) * behind, in place (premultiplied RGBA float32 arrays).");
    m.def(
        "warp_intermediate",
        [](const py::object& inter, const py::object& dims, const py::object& spacing,
           double azimuth, double elevation, double roll, double magnify, const py::object& size,
           const std::string& warp, int threads) {
            const fsw::Image img = toImage(rgbaArray(inter, "intermediate", false));
            fsw::RenderOptions o;
            o.method = fsw::Method::Classic;
            o.warp = fsw::parseWarpFilter(warp);
            o.threads = threads;
            const fsw::View view = makeView(azimuth, elevation, roll, magnify, size);
            const fsw::Dims d = toDims(dims, "dims");
            const fsw::Vec3d s = toSpacing(spacing);
            fsw::Image out;
            {
                py::gil_scoped_release release;
                out = fsw::warpIntermediate(img, view, d, s, o);
            }
            return imageToArray(out);
        },
        py::arg("intermediate"), py::arg("dims"),
        py::arg("spacing") = py::make_tuple(1.0, 1.0, 1.0), py::arg("azimuth") = 0.0,
        py::arg("elevation") = 0.0, py::arg("roll") = 0.0, py::arg("magnify") = 1.0,
        py::arg("size") = 512, py::arg("warp") = "catmull-rom", py::arg("threads") = 0,
        "The view's image (height, width, 4) of the whole volume's composited intermediate image.");
    m.def("ert_brick_bound", &fsw::ertBrickBound, py::arg("ert"),
          "Per channel, how far bricks' composited layers may differ from one renderer's with "
          "early ray termination at `ert`: 1 - ert (0 when off).");

    py::class_<PyBrickRenderer> cls(m, "BrickRenderer", R"doc(
BrickRenderer(volume, brick, method="classic", **options): renders one brick's samples on the
whole volume's slice grid into a layer (the whole intermediate image, not warped). `volume`
holds the brick's stored voxels (e.g. fsw.volume(array[brick.stored_slices],
value_range=whole_range)): its value range must be the whole volume's. method "classic" or
"preintegrated"; the options of fsw.Renderer (ert, shading, lookup, ...), CPU only.)doc");
    cls.attr("__module__") = "fsw";
    cls.def(py::init<const py::object&, const fsw::Brick&, const std::string&, const py::kwargs&>(),
            py::arg("volume"), py::arg("brick"), py::arg("method") = "classic")
        .def("render_layer", &PyBrickRenderer::renderLayer, py::arg("tf"), py::arg("azimuth") = 0.0,
             py::arg("elevation") = 0.0, py::arg("roll") = 0.0, py::arg("magnify") = 1.0,
             py::arg("size") = 512,
             "The brick's layer (inter_height, inter_width, 4), premultiplied RGBA float32.")
        .def_property_readonly("brick", &PyBrickRenderer::brick);
}

}  // namespace fswpy
