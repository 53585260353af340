// Shared pieces of the Python module: the volume object, the exception types and the
// functions that bind each topic (volume.cpp, transfer_function.cpp, renderer.cpp).
#pragma once
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <utility>

#include "fsw/fsw.hpp"

namespace fswpy {

namespace py = pybind11;

// A volume as Python sees it (fsw.Volume): a VolumeView over a numpy array it keeps alive
// (no copy unless the docstring of fsw.volume says one is made), or over a Volume it owns
// (fsw.load, fsw.marschner_lobb).
struct PyVolume {
    py::object array;                    // the array the view reads (None for owned volumes)
    std::shared_ptr<fsw::Volume> owned;  // loaded or generated volume
    fsw::VolumeView view;
    bool copied = false;      // the array was copied (dtype, byte order, strides)
    bool rangeGiven = false;  // value_range given by the caller
    std::string source;       // what it is, for repr
    fsw::ReadInfo info;       // loaded volumes: frames, components, NaN voxels filled

    // Recomputes the value range from the data (after the data changed).
    void updateRange();
};

// True for float32 in this machine's byte order, whichever dtype object says so (an array
// that came through pickle, e.g. from mpi4py, has an equal dtype but not the same object).
inline bool isNativeFloat32(const py::dtype& d) {
    const char order = d.byteorder();
    const bool little = py::dtype("<f4").byteorder() == '=';
    return d.num() == py::dtype::of<float>().num() &&
           (order == '=' || order == '|' || order == (little ? '<' : '>'));
}

// Throws fsw::InputError with the message.
[[noreturn]] void inputError(const std::string& message);

// The PyVolume behind `obj`: an fsw.Volume, or a numpy array viewed as by fsw.volume().
std::shared_ptr<PyVolume> toVolume(const py::handle& obj);

// A TransferFunction from what Python code passes: an fsw.TransferFunction, a preset name or
// a JSON file path (data units mapped with `lo`, `hi`).
fsw::TransferFunction toTransferFunction(const py::handle& obj, double lo, double hi);

// A numpy (h, w, 4) float32 array with the image's pixels (a copy).
py::array_t<float> imageToArray(const fsw::Image& image);

// RenderOptions from fsw.Renderer's keywords (the CLI's names and checks).
fsw::RenderOptions parseOptions(const std::string& method, const std::string& backend,
                                const py::object& device, const py::kwargs& kw);
// (width, height) from a pair or one number, each 1..16384.
std::pair<int, int> toSize(const py::handle& size);
// The view of render()'s arguments (magnify in (0, 1000], size as toSize).
fsw::View makeView(double azimuth, double elevation, double roll, double magnify,
                   const py::handle& size);

void bindVolume(py::module_& m);
void bindBricks(py::module_& m);
void bindTransferFunction(py::module_& m);
void bindRenderer(py::module_& m);

}  // namespace fswpy
