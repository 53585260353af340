// fsw render's options: parsed by CLI11 into RenderArgs, then checked into a RenderPlan before
// any file is read or written (the fuzz harness tests/fuzz/fuzz_cli_options.cpp runs these two
// steps alone, with a size check in place of the render).
#pragma once
#include <CLI/CLI.hpp>
#include <array>
#include <cstdint>
#include <string>

#include "fsw/render.hpp"
#include "fsw/view.hpp"
#include "volume_options.hpp"

namespace fsw::cli {

struct RenderArgs {
    VolumeOptions volume;
    std::string output = "fsw-render.png";
    std::string method = "fourier";
    std::string size = "512x512";
    double azimuth = 30, elevation = 20, roll = 0, magnify = 1;
    FourierOptions fourier;
    std::string window = "none";
    std::string precision = "float";
    std::string lookup = "nearest", buffer = "slice", opacityCorrection = "on";
    int tableSize = 256;
    std::string classify = "point";
    std::string filter;  // spatial only; empty: do-c3-4ef
    double iso = 0;
    CLI::Option* isoOption = nullptr;  // given when count() > 0
    std::string tf;                    // preset or file; default depends on the volume
    bool shading = false;
    int threads = 0;
    std::string warp = "catmull-rom";
    double ert = 0.99;
    std::string background = "0,0,0";
    bool noSkip = false;
    std::string maxMemory;  // empty: what the machine has available
    bool quiet = false;
    std::string backend;  // empty: FSW_BACKEND, else cpu
    int device = -1;      // -1: FSW_DEVICE, else 0
};

// Adds the options of `fsw render` to its subcommand `sub`, bound to `a` (which must outlive
// the parse).
void addRenderOptions(CLI::App& sub, RenderArgs& a);

// "8G", "512M", "1.5G", "300K" or plain bytes (binary units, case-insensitive, an optional
// trailing B or iB) as bytes; InputError naming `flag` otherwise.
uint64_t parseByteSize(const std::string& text, const std::string& flag);

// The render options and the view, checked.
struct RenderPlan {
    RenderOptions options;
    View view;
    bool opaque = true;  // composited over `background` (--background none: keep alpha)
    std::array<float, 3> background{0, 0, 0};
    std::string where = "cpu";  // the backend, as the summary line names it
    std::string note;           // what --backend auto chose (printed on stderr)
};

// Checks the parsed options (InputError naming the flag) without reading or writing a file.
// With resolveDevice, an OpenCL backend's device is looked up (an error where there is none);
// without, the device is left as given and no OpenCL call is made.
RenderPlan planRender(const RenderArgs& a, bool resolveDevice = true);

// -o: refuses (InputError naming the flag) a path that cannot be written, before the volume
// is read: a missing folder, a read-only one. `flag` and `what` name it in the message.
void checkOutputPath(const std::string& path, const std::string& flag = "-o",
                     const std::string& what = "the image");

// Bytes the command holds beyond the renderer's frame: the copy over the background, the
// quantized pixels and the image writer's own copy of them.
uint64_t imageCopyBytes(const RenderPlan& plan);

}  // namespace fsw::cli
