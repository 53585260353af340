// The extension module fsw._fsw: exceptions, devices, images, version; the topics are bound
// by volume.cpp, transfer_function.cpp and renderer.cpp. python/fsw/__init__.py re-exports it.
#include <cstring>

#include "common.hpp"

namespace fswpy {

namespace {

PyObject* gError = nullptr;
PyObject* gInputError = nullptr;
PyObject* gCancelled = nullptr;

PyObject* newException(py::module_& m, const char* name, PyObject* bases, const char* doc) {
    PyObject* e =
        PyErr_NewExceptionWithDoc((std::string("fsw.") + name).c_str(), doc, bases, nullptr);
    if (!e) throw py::error_already_set();
    m.add_object(name, py::handle(e));  // steals the reference
    Py_INCREF(e);                       // the module-wide pointer keeps one
    return e;
}

py::list devices() {
    py::list out;
    for (const auto& d : fsw::listOpenCLDevices()) {
        py::dict e;
        e["index"] = d.index;
        e["platform"] = d.platform;
        e["name"] = d.name;
        e["version"] = d.version;
        e["type"] = d.type;
        e["compute_units"] = d.computeUnits;
        e["global_mem_bytes"] = d.globalMemBytes;
        e["fp64"] = d.fp64;
        out.append(e);
    }
    return out;
}

void saveImage(const py::object& array, const std::string& path) {
    py::array_t<float, py::array::c_style | py::array::forcecast> a;
    try {
        a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(array);
    } catch (const py::error_already_set&) {
    }
    if (!a || a.ndim() != 3 || a.shape(2) != 4 || a.shape(0) < 1 || a.shape(1) < 1)
        inputError(
            "save_image: expected an (height, width, 4) array of premultiplied RGBA "
            "floats, got " +
            std::string(py::str(py::repr(py::getattr(array, "shape", py::type::of(array))))));
    fsw::Image img(int(a.shape(1)), int(a.shape(0)));
    std::memcpy(img.pixels().data(), a.data(), img.pixels().size() * sizeof(float));
    py::gil_scoped_release release;
    fsw::writeImage(path, img);
}

}  // namespace

}  // namespace fswpy

PYBIND11_MODULE(_fsw, m) {
    namespace py = pybind11;
    using namespace fswpy;
    m.doc() =
        "fsw: Fourier-domain and pre-integrated shear-warp volume rendering (the "
        "extension module; import fsw).";

    gError = newException(m, "Error", PyExc_RuntimeError,
                          "A failure inside fsw (OpenCL failures name the call, the error and "
                          "the device); the base of InputError and Cancelled.");
    py::tuple inputBases = py::make_tuple(py::handle(gError), py::handle(PyExc_ValueError));
    gInputError = newException(m, "InputError", inputBases.ptr(),
                               "Bad input: a malformed file, an unsupported value, an absurd "
                               "size, a bad option or argument; the message names it.");
    gCancelled = newException(m, "Cancelled", gError,
                              "A render stopped through its cancel flag (a progress callback "
                              "that returned False).");
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const fsw::Cancelled& e) {
            PyErr_SetString(gCancelled, e.what());
        } catch (const fsw::InputError& e) {
            PyErr_SetString(gInputError, e.what());
        } catch (const fsw::Error& e) {
            PyErr_SetString(gError, e.what());
        }
    });

    bindVolume(m);
    bindTransferFunction(m);
    bindRenderer(m);
    bindBricks(m);

    m.def("devices", &devices,
          "Every OpenCL device of every platform as a list of dicts (index, platform, name, "
          "version, type, compute_units, global_mem_bytes, fp64); index is the flat index that "
          "Renderer(..., backend=\"opencl\", device=index) takes. Empty when there is none.");
    m.def("save_image", &saveImage, py::arg("array"), py::arg("path"),
          "Writes an (height, width, 4) premultiplied RGBA float array (as Renderer.render "
          "returns) by extension: .png (8-bit), .exr (float), .tif/.tiff (16-bit), .jpg/.ppm "
          "(over black). Through fsw::writeImage: no half-written file is left.");
    m.def(
        "read_image",
        [](const std::string& path) {
            fsw::Image img;
            {
                py::gil_scoped_release release;
                img = fsw::readImage(path);
            }
            return imageToArray(img);
        },
        py::arg("path"),
        "Reads an image (any format OpenImageIO reads) as an (height, width, 4) premultiplied "
        "RGBA float32 array.");
    m.def("clfft_version", &fsw::clfftVersion, "The version of clFFT (the OpenCL FFT library).");
    m.attr("__version__") = fsw::libraryVersionString();
    m.attr("header_version") = FSW_VERSION_STRING;
}
