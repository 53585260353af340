// fsw.TransferFunction: presets, control points from dicts (the JSON format) or an (N, 5)
// array, JSON text and files.
#include <sstream>

#include "common.hpp"

namespace fswpy {

namespace {

py::object json() {
    return py::module_::import("json");
}

py::list pointsToList(const fsw::TransferFunction& tf) {
    py::list out;
    for (const auto& p : tf.points()) {
        py::dict d;
        d["x"] = p.position;
        d["rgb"] = py::make_tuple(p.r, p.g, p.b);
        d["alpha"] = p.alpha;
        out.append(d);
    }
    return out;
}

fsw::TransferFunction fromPoints(const py::handle& points) {
    // A dict: the JSON format's object ({"points": [...]} or {"preset": name}).
    if (py::isinstance<py::dict>(points))
        return fsw::TransferFunction::fromJsonText(json().attr("dumps")(points).cast<std::string>(),
                                                   "TransferFunction");
    // A list of dicts: the JSON format's points, checked by the same reader.
    if (py::isinstance<py::list>(points) || py::isinstance<py::tuple>(points)) {
        const auto seq = py::reinterpret_borrow<py::sequence>(points);
        bool dicts = seq.size() > 0;
        for (const auto& item : seq) dicts = dicts && py::isinstance<py::dict>(item);
        if (dicts) {
            py::dict doc;
            doc["points"] = points;
            return fsw::TransferFunction::fromJsonText(
                json().attr("dumps")(doc).cast<std::string>(), "TransferFunction");
        }
    }
    // An (N, 5) array of (x, r, g, b, alpha).
    py::array_t<double, py::array::c_style | py::array::forcecast> a;
    try {
        a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(points);
    } catch (const py::error_already_set&) {
    }
    if (!a || a.ndim() != 2 || a.shape(1) != 5 || a.shape(0) < 1)
        inputError(
            "TransferFunction: expected a list of points {\"x\", \"rgb\", \"alpha\"}, a "
            "dict in the JSON format, or an (N, 5) array of (x, r, g, b, alpha); got " +
            std::string(py::str(py::repr(points))).substr(0, 200));
    std::vector<fsw::TFPoint> pts;
    auto r = a.unchecked<2>();
    for (py::ssize_t i = 0; i < r.shape(0); ++i)
        pts.push_back({r(i, 0), r(i, 1), r(i, 2), r(i, 3), r(i, 4)});
    return fsw::TransferFunction(std::move(pts));
}

std::pair<double, double> rangeOf(const py::handle& valueRange) {
    if (valueRange.is_none()) return {0.0, 1.0};
    const auto r = valueRange.cast<std::vector<double>>();
    if (r.size() != 2) inputError("value_range: expected (lo, hi)");
    return {r[0], r[1]};
}

}  // namespace

fsw::TransferFunction toTransferFunction(const py::handle& obj, double lo, double hi) {
    if (py::isinstance<fsw::TransferFunction>(obj)) return obj.cast<fsw::TransferFunction>();
    if (py::isinstance<py::str>(obj))
        return fsw::TransferFunction::fromSpec(obj.cast<std::string>(), lo, hi);
    return fromPoints(obj);
}

void bindTransferFunction(py::module_& m) {
    py::class_<fsw::TransferFunction> cls(m, "TransferFunction", R"doc(
A 1-D RGBA transfer function: piecewise-linear control points over the volume's normalized
value axis [0, 1] (0 and 1 are the volume's value_range). Colours are not premultiplied;
alpha is the opacity per unit length (one voxel of the finest spacing), corrected by the
renderers for their sample distance.

    TransferFunction(points)              points: a list of {"x", "rgb", "alpha"} dicts (the
                                          JSON format's points), a dict in the JSON format,
                                          or an (N, 5) array of (x, r, g, b, alpha)
    TransferFunction.preset("ct-bone")    a named preset (TransferFunction.presets())
    TransferFunction.from_json(text)      JSON text; TransferFunction.from_file(path)
    tf.to_json()                          JSON text that from_json reads back

Points must be sorted by x, with x, colour and alpha in [0, 1]; fsw.InputError otherwise.)doc");
    cls.attr("__module__") = "fsw";
    cls.def(py::init([](const py::object& points) { return fromPoints(points); }),
            py::arg("points"))
        .def_static("preset", &fsw::TransferFunction::preset, py::arg("name"),
                    "A named preset: grey-ramp, ct-bone, iso-peak, ml-iso or iso-solid.")
        .def_static("presets", &fsw::TransferFunction::presetNames, "The preset names.")
        .def_static("iso_solid", &fsw::TransferFunction::isoSolid, py::arg("value"),
                    "An iso-surface as a solid: transparent below value - 0.04, opaque from "
                    "the normalized value (in (0, 1)) up.")
        .def_static(
            "from_json",
            [](const std::string& text, const py::object& valueRange) {
                const auto [lo, hi] = rangeOf(valueRange);
                return fsw::TransferFunction::fromJsonText(text, "JSON text", lo, hi);
            },
            py::arg("text"), py::arg("value_range") = py::none(),
            "Reads the JSON format (README.md). value_range=(lo, hi): the volume's range, "
            "for points in \"data\" units.")
        .def_static(
            "from_file",
            [](const std::string& path, const py::object& valueRange) {
                const auto [lo, hi] = rangeOf(valueRange);
                return fsw::TransferFunction::fromJsonFile(path, lo, hi);
            },
            py::arg("path"), py::arg("value_range") = py::none(),
            "Reads a JSON file in the format of README.md (see from_json).")
        .def_property_readonly("points", &pointsToList,
                               "The control points as a list of {\"x\", \"rgb\", \"alpha\"} dicts.")
        .def(
            "to_array",
            [](const fsw::TransferFunction& tf) {
                py::array_t<double> a({py::ssize_t(tf.points().size()), py::ssize_t(5)});
                auto w = a.mutable_unchecked<2>();
                for (std::size_t i = 0; i < tf.points().size(); ++i) {
                    const auto& p = tf.points()[i];
                    const double row[5] = {p.position, p.r, p.g, p.b, p.alpha};
                    for (int j = 0; j < 5; ++j) w(py::ssize_t(i), j) = row[j];
                }
                return a;
            },
            "The control points as an (N, 5) array of (x, r, g, b, alpha).")
        .def(
            "to_json",
            [](const fsw::TransferFunction& tf, py::object indent) {
                py::dict doc;
                doc["units"] = "normalized";
                doc["points"] = pointsToList(tf);
                return json().attr("dumps")(doc, py::arg("indent") = indent).cast<std::string>();
            },
            py::arg("indent") = 2, "The JSON format (units normalized); from_json reads it back.")
        .def("evaluate", &fsw::TransferFunction::evaluate, py::arg("s"),
             "(r, g, b, alpha) at the normalized value s.")
        .def("__eq__", [](const fsw::TransferFunction& a,
                          const fsw::TransferFunction& b) { return a.points() == b.points(); })
        .def("__len__", [](const fsw::TransferFunction& tf) { return tf.points().size(); })
        .def("__repr__", [](const fsw::TransferFunction& tf) {
            std::ostringstream s;
            s << "fsw.TransferFunction(" << tf.points().size() << " points)";
            return s.str();
        });
}

}  // namespace fswpy
