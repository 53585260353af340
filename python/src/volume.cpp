// fsw.Volume, fsw.volume(), fsw.load(), fsw.marschner_lobb(): volumes over numpy arrays
// (zero-copy VolumeView) and volumes the module owns (readers, generators).
#include <cmath>
#include <optional>
#include <sstream>

#include "common.hpp"

namespace fswpy {

void inputError(const std::string& message) {
    throw fsw::InputError(message);
}

namespace {

const char* kAccepted =
    "accepted without a copy: uint8, int8, uint16, int16, uint32, int32, float32, float64; "
    "converted with a copy: float16 -> float32, bool -> uint8";

py::module_ numpy() {
    return py::module_::import("numpy");
}

std::string dtypeName(const py::dtype& dt) {
    return py::str(dt.attr("name"));
}

py::dtype numpyDtype(fsw::ScalarType t) {
    switch (t) {
        case fsw::ScalarType::UInt8:
            return py::dtype::of<uint8_t>();
        case fsw::ScalarType::UInt16:
            return py::dtype::of<uint16_t>();
        case fsw::ScalarType::Int16:
            return py::dtype::of<int16_t>();
        case fsw::ScalarType::Float32:
            return py::dtype::of<float>();
        case fsw::ScalarType::Int8:
            return py::dtype::of<int8_t>();
        case fsw::ScalarType::Int32:
            return py::dtype::of<int32_t>();
        case fsw::ScalarType::UInt32:
            return py::dtype::of<uint32_t>();
        case fsw::ScalarType::Float64:
            return py::dtype::of<double>();
    }
    return py::dtype::of<float>();
}

fsw::Vec3d toSpacing(const py::handle& obj, const char* what) {
    fsw::Vec3d s{1, 1, 1};
    try {
        if (py::isinstance<py::float_>(obj) || py::isinstance<py::int_>(obj)) {
            const double v = obj.cast<double>();
            s = {v, v, v};
        } else {
            const auto seq = obj.cast<std::vector<double>>();
            if (seq.size() != 3) throw py::cast_error();
            s = {seq[0], seq[1], seq[2]};
        }
    } catch (const py::cast_error&) {
        inputError(std::string(what) + ": " + std::string(py::str(py::repr(obj))) +
                   " (expected three numbers (x, y, z) or one number)");
    }
    for (double v : s)
        if (!(v > 0 && std::isfinite(v)))
            inputError(std::string(what) + ": " + std::string(py::str(py::repr(obj))) +
                       " (each spacing must be positive and finite)");
    return s;
}

std::optional<fsw::ValueRange> toRange(const py::handle& obj) {
    if (obj.is_none()) return std::nullopt;
    std::vector<double> r;
    try {
        r = obj.cast<std::vector<double>>();
    } catch (const py::cast_error&) {
    }
    if (r.size() != 2)
        inputError("value_range: " + std::string(py::str(py::repr(obj))) +
                   " (expected (lo, hi) or None)");
    return fsw::ValueRange{r[0], r[1]};
}

// The scalar type numpy's dtype maps to without conversion, or the dtype to convert to.
bool scalarTypeOf(const py::dtype& dt, fsw::ScalarType& type, py::object& convertTo) {
    const char kind = dt.kind();
    const auto size = dt.itemsize();
    if (kind == 'u' && size == 1)
        type = fsw::ScalarType::UInt8;
    else if (kind == 'u' && size == 2)
        type = fsw::ScalarType::UInt16;
    else if (kind == 'i' && size == 2)
        type = fsw::ScalarType::Int16;
    else if (kind == 'f' && size == 4)
        type = fsw::ScalarType::Float32;
    else if (kind == 'i' && size == 1)
        type = fsw::ScalarType::Int8;
    else if (kind == 'i' && size == 4)
        type = fsw::ScalarType::Int32;
    else if (kind == 'u' && size == 4)
        type = fsw::ScalarType::UInt32;
    else if (kind == 'f' && size == 8)
        type = fsw::ScalarType::Float64;
    else if (kind == 'f' && size == 2)
        convertTo = numpy().attr("float32");
    else if (kind == 'b')
        convertTo = numpy().attr("uint8");
    else
        return false;
    return true;
}

std::string shapeText(const py::array& a) {
    std::ostringstream s;
    s << "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) s << (i ? ", " : "") << a.shape(i);
    s << (a.ndim() == 1 ? ",)" : ")");
    return s.str();
}

fsw::NanPolicy toNanPolicy(const std::string& nan) {
    if (nan == "transparent") return fsw::NanPolicy::Transparent;
    if (nan != "refuse") inputError("nan: '" + nan + "' (expected 'transparent' or 'refuse')");
    return fsw::NanPolicy::Refuse;
}

std::shared_ptr<PyVolume> makeVolume(const py::handle& obj, const py::handle& spacing,
                                     const py::handle& valueRange, const std::string& nan) {
    auto v = std::make_shared<PyVolume>();
    py::array a;
    if (py::isinstance<py::array>(obj)) {
        a = py::reinterpret_borrow<py::array>(obj);
    } else {
        try {
            a = numpy().attr("asarray")(obj);
        } catch (py::error_already_set& e) {
            inputError("fsw.volume: cannot make an array of " +
                       std::string(py::str(py::type::of(obj).attr("__name__"))) + ": " + e.what());
        }
        v->copied = true;
    }
    if (a.ndim() != 3)
        inputError("fsw.volume: the array has " + std::to_string(a.ndim()) + " dimension" +
                   (a.ndim() == 1 ? "" : "s") + ", shape " + shapeText(a) +
                   " (expected 3: a[z, y, x])");
    if (a.size() == 0) inputError("fsw.volume: the array is empty, shape " + shapeText(a));
    fsw::ScalarType type = fsw::ScalarType::UInt8;
    py::object convertTo;
    if (!scalarTypeOf(a.dtype(), type, convertTo))
        inputError("fsw.volume: dtype " + dtypeName(a.dtype()) + " is not accepted (" + kAccepted +
                   "); convert it first, e.g. a.astype(numpy.float32)");
    if (convertTo) {
        a = a.attr("astype")(convertTo);
        v->copied = true;
        scalarTypeOf(a.dtype(), type, convertTo);
    }
    if (!a.dtype().attr("isnative").cast<bool>()) {  // byte-swapped: native order, a copy
        a = a.attr("astype")(a.dtype().attr("newbyteorder")("="));
        v->copied = true;
    }
    // numpy a[z, y, x] -> fsw x fastest: dims and strides reversed, strides in elements.
    const auto item = a.itemsize();
    bool stridesOk = true;
    for (int i = 0; i < 3; ++i)
        if (a.shape(i) > 1 && (a.strides(i) <= 0 || a.strides(i) % item != 0)) stridesOk = false;
    if (!stridesOk) {  // negative, zero or unaligned strides: a C-order copy
        a = numpy().attr("ascontiguousarray")(a);
        v->copied = true;
    }
    fsw::Dims dims{a.shape(2), a.shape(1), a.shape(0)};
    fsw::Strides strides{};
    for (int i = 0; i < 3; ++i) {
        const int axis = 2 - i;
        strides[i] = a.shape(axis) > 1 ? a.strides(axis) / item : 1;
    }
    const fsw::Vec3d sp = toSpacing(spacing, "spacing");
    const auto range = toRange(valueRange);
    const fsw::NanPolicy policy = toNanPolicy(nan);
    v->rangeGiven = range.has_value();
    const void* data = a.data();
    {
        py::gil_scoped_release release;  // the range is a pass over the data
        v->view = fsw::VolumeView(data, type, dims, strides, sp, range, policy);
    }
    v->array = a;
    v->source = "array";
    return v;
}

std::shared_ptr<PyVolume> ownVolume(fsw::Volume&& volume, const std::string& source) {
    auto v = std::make_shared<PyVolume>();
    v->owned = std::make_shared<fsw::Volume>(std::move(volume));
    v->view = fsw::VolumeView(*v->owned);
    v->array = py::none();
    v->source = source;
    return v;
}

std::shared_ptr<PyVolume> loadVolume(const std::string& path, const py::handle& dims,
                                     const py::handle& dtype, const py::handle& endian,
                                     const py::handle& spacing, uint64_t headerBytes, int64_t frame,
                                     int64_t component, const std::string& nan) {
    fsw::Volume vol;
    fsw::ReadOptions options;
    options.frame = frame;
    options.component = component;
    options.nan = toNanPolicy(nan);
    fsw::ReadInfo info;
    if (!dims.is_none()) {
        fsw::RawLayout raw;
        std::vector<int64_t> d;
        try {
            d = dims.cast<std::vector<int64_t>>();
        } catch (const py::cast_error&) {
        }
        if (d.size() != 3)
            inputError("dims: " + std::string(py::str(py::repr(dims))) +
                       " (expected three sizes (nx, ny, nz), x fastest in the file)");
        raw.dims = {d[0], d[1], d[2]};
        if (!dtype.is_none())
            raw.type = fsw::parseScalarType(
                py::isinstance<py::str>(dtype)
                    ? dtype.cast<std::string>()
                    : std::string(py::str(numpy().attr("dtype")(dtype).attr("name"))),
                "dtype");
        if (!endian.is_none()) {
            const auto e = endian.cast<std::string>();
            if (e != "little" && e != "big")
                inputError("endian: '" + e + "' (expected little or big)");
            raw.endian = e == "big" ? fsw::Endian::Big : fsw::Endian::Little;
        }
        raw.headerBytes = headerBytes;
        py::gil_scoped_release release;
        vol = fsw::readVolume(path, &raw, options, &info);
    } else {
        if (!dtype.is_none() || !endian.is_none() || headerBytes != 0)
            inputError("dtype, endian and header_bytes describe raw files: give dims too (" + path +
                       ")");
        py::gil_scoped_release release;
        vol = fsw::readVolume(path, nullptr, options, &info);
    }
    if (!spacing.is_none()) vol.setSpacing(toSpacing(spacing, "spacing"));
    auto v = ownVolume(std::move(vol), path);
    v->info = info;
    return v;
}

py::object arrayOf(const std::shared_ptr<PyVolume>& v, const py::handle& self) {
    if (!v->owned) return v->array;
    const auto& d = v->view.dims();
    const auto size = py::ssize_t(fsw::scalarSize(v->view.type()));
    return py::array(numpyDtype(v->view.type()), {d[2], d[1], d[0]},
                     {d[0] * d[1] * size, d[0] * size, size}, v->view.data(), self);
}

}  // namespace

void PyVolume::updateRange() {
    const fsw::VolumeView o = view;
    py::gil_scoped_release release;
    view = fsw::VolumeView(o.data(), o.type(), o.dims(), o.strides(), o.spacing(), std::nullopt,
                           o.nanPolicy());
    rangeGiven = false;
}

std::shared_ptr<PyVolume> toVolume(const py::handle& obj) {
    if (py::isinstance<PyVolume>(obj)) return obj.cast<std::shared_ptr<PyVolume>>();
    return makeVolume(obj, py::float_(1.0), py::none(), "refuse");
}

void bindVolume(py::module_& m) {
    py::class_<PyVolume, std::shared_ptr<PyVolume>> cls(m, "Volume", R"doc(
A volume fsw can render: a view over a numpy array (fsw.volume, no copy) or a volume read
from a file or generated (fsw.load, fsw.marschner_lobb).

Axis order: the numpy array is indexed a[z, y, x]; fsw's x is the fastest axis of a C-order
array, so `dims` is (shape[2], shape[1], shape[0]) and `spacing` is given as (x, y, z).
An array-backed volume keeps its array alive and reads it where it is: after changing the
array, renderers made afterwards see the change, and Renderer.invalidate() reads it again.
The value range (the data values that map to 0 and 1 of the transfer function) is taken
when the volume is made; call update_range() after a change that alters it.)doc");
    cls.attr("__module__") = "fsw";
    cls.def_property_readonly(
           "dims",
           [](const PyVolume& v) {
               return py::make_tuple(v.view.dims()[0], v.view.dims()[1], v.view.dims()[2]);
           },
           "(nx, ny, nz): voxels along x (fastest), y and z.")
        .def_property_readonly(
            "shape",
            [](const PyVolume& v) {
                const auto& d = v.view.dims();
                return py::make_tuple(d[2], d[1], d[0]);
            },
            "(nz, ny, nx): the numpy shape of the data.")
        .def_property_readonly(
            "strides",
            [](const PyVolume& v) {
                const auto& s = v.view.strides();
                return py::make_tuple(s[0], s[1], s[2]);
            },
            "Elements (not bytes) between neighbours along x, y and z.")
        .def_property_readonly(
            "spacing",
            [](const PyVolume& v) {
                const auto& s = v.view.spacing();
                return py::make_tuple(s[0], s[1], s[2]);
            },
            "Physical voxel spacing (x, y, z).")
        .def_property_readonly(
            "value_range",
            [](const PyVolume& v) { return py::make_tuple(v.view.range().lo, v.view.range().hi); },
            "(lo, hi): the data values that map to 0 and 1 of the transfer function's axis.")
        .def_property_readonly(
            "dtype", [](const PyVolume& v) { return numpyDtype(v.view.type()); },
            "The scalar type as a numpy dtype (uint8, int8, uint16, int16, uint32, int32, "
            "float32 or float64).")
        .def_property_readonly(
            "nan_count",
            [](const PyVolume& v) { return v.owned ? v.info.nanVoxels : v.view.nanCount(); },
            "NaN voxels taken as no data: for fsw.volume(nan='transparent') those of the array "
            "(rendered as the range's low end), for fsw.load those filled with the minimum; 0 "
            "otherwise.")
        .def_property_readonly(
            "frames", [](const PyVolume& v) { return v.info.frames; },
            "Frames in the file a loaded volume came from (it is one of them); 1 otherwise.")
        .def_property_readonly(
            "components", [](const PyVolume& v) { return v.info.components; },
            "Components per voxel in the file a loaded volume came from; 1 otherwise.")
        .def_property_readonly(
            "copied", [](const PyVolume& v) { return v.copied; },
            "True when fsw.volume() had to copy the array (dtype, byte order or strides; see "
            "fsw.volume); False for a zero-copy view and for owned volumes.")
        .def_property_readonly(
            "array",
            [](py::object self) { return arrayOf(self.cast<std::shared_ptr<PyVolume>>(), self); },
            "The data as a numpy array a[z, y, x] sharing the volume's memory (the array it "
            "views, or a view of the memory of a loaded or generated volume).")
        .def("update_range", &PyVolume::updateRange,
             "Recomputes the value range from the data (min, max), e.g. after the array "
             "changed; NaN or Inf in float data raises fsw.InputError naming the voxel.")
        .def("__repr__", [](const PyVolume& v) {
            const auto& d = v.view.dims();
            std::ostringstream s;
            s << "fsw.Volume(" << v.source << ", dims=(" << d[0] << ", " << d[1] << ", " << d[2]
              << "), dtype=" << fsw::scalarName(v.view.type()) << ", value_range=("
              << v.view.range().lo << ", " << v.view.range().hi << "))";
            return s.str();
        });

    m.def("volume", &makeVolume, py::arg("array"), py::arg("spacing") = py::make_tuple(1, 1, 1),
          py::arg("value_range") = py::none(), py::arg("nan") = "refuse", R"doc(
A volume over a numpy array, without copying it (the Volume keeps the array alive).

array: a 3-D array indexed a[z, y, x]: x is fsw's fastest axis in C order, so
    dims = (shape[2], shape[1], shape[0]) and the strides are reversed and converted from
    bytes to elements. C order, Fortran order and any positive strides (slices, transposes)
    are read in place.
    dtypes read in place: uint8, int8, uint16, int16, uint32, int32, float32, float64
    (native byte order).
    Converted with a copy: float16 -> float32, bool -> uint8,
    byte-swapped arrays of the types above -> native order; also arrays with negative or
    zero strides (e.g. a[::-1], np.broadcast_to) -> a C-order copy, and objects that are not
    arrays (np.asarray). Volume.copied tells whether a copy was made.
    Refused (fsw.InputError naming the dtype): every other dtype (int64, uint64, complex,
    object, ...): convert it first, e.g. a.astype(np.float32).
spacing: physical voxel spacing (x, y, z), or one number for all axes; positive, finite.
value_range: (lo, hi), the data values mapped to 0 and 1 of the transfer function; None
    computes (min, max) from the data, refusing NaN and Inf with the voxel position (x, y, z).
nan: "refuse" (default): NaN in float data raises fsw.InputError naming the voxel;
    "transparent": NaN voxels are "no data": left out of the computed range and rendered as
    the range's low end (normalized 0), empty where the transfer function's opacity at 0 is 0;
    Volume.nan_count counts them. Inf is always refused.

Raises fsw.InputError for an array that is not 3-D, empty, or of a refused dtype, a bad
spacing or range, NaN or Inf.)doc");

    m.def("load", &loadVolume, py::arg("path"), py::arg("dims") = py::none(),
          py::arg("dtype") = py::none(), py::arg("endian") = py::none(),
          py::arg("spacing") = py::none(), py::arg("header_bytes") = 0, py::arg("frame") = 0,
          py::arg("component") = 0, py::arg("nan") = "transparent", R"doc(
Reads a volume file: .nrrd/.nhdr, .nii/.nii.gz, .mhd/.mha, .den (VolPack), or headerless raw.

path: the file; the reader is chosen by extension and the content is checked.
dims: (nx, ny, nz) for a raw file (x fastest in the file); required to read a file as raw.
dtype: raw files: "uint8" (default), "int8", "uint16", "int16", "uint32", "int32",
    "float32", "float64" or a numpy dtype.
endian: raw files: "little" (default) or "big".
spacing: (x, y, z) overriding the file's spacing (raw files default to 1, 1, 1).
header_bytes: raw files: bytes to skip before the samples.
frame: the frame of a 4D file (NRRD time axis, NIfTI dim[4], MetaImage NDims = 4); 0 first.
component: the component of a vector file (NRRD vector/list axis, NIfTI dim[5], MetaImage
    ElementNumberOfChannels). Out of range raises fsw.InputError naming the count.
    Volume.frames and Volume.components tell what the file holds.
nan: "transparent" (default): NaN samples of float data are filled with the minimum of the
    finite ones (Volume.nan_count counts them); "refuse": fsw.InputError naming the voxel.

Returns an fsw.Volume that owns its memory (Volume.array views it). Raises fsw.InputError
naming the file and the problem.)doc");

    m.def(
        "marschner_lobb",
        [](int n) {
            if (n < 2 || n > 1024)
                inputError("marschner_lobb: n = " + std::to_string(n) + " (expected 2..1024)");
            return ownVolume(fsw::MarschnerLobbField::standard(n).sample(),
                             "marschner-lobb " + std::to_string(n) + "^3");
        },
        py::arg("n") = 41, R"doc(
The Marschner-Lobb test volume: n^3 float32 samples over [-1, 1]^3, values in [0, 1]
(the value range is [0, 1]); the CLI's built-in volume is marschner_lobb(41). Its
iso-surface at 0.5 is the classic test: TransferFunction.preset("iso-solid") or "ml-iso".)doc");
}

}  // namespace fswpy
