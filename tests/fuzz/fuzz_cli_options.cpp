// The fsw tool's option parsing: the input split at NUL and newline bytes is the command line
// after "fsw" (argv[1..]). The CLI::App is the tool's own (host/cli: the render, info and
// devices subcommands); what runs after a successful parse is not the command but the checks
// it makes before it reads or writes a file: `fsw render`'s options and view (planRender,
// without looking up an OpenCL device), validateOptions, a preset transfer function, and the
// frame's memory estimate for the view (checkFrameMemory, in place of the render) on a
// renderer of the chosen method made once for a small volume on the CPU. No volume file is
// read, no image written; info and devices stop after parsing.
#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "fsw/renderer.hpp"
#include "fsw/transfer_function.hpp"
#include "fsw/volume.hpp"
#include "fuzz_common.hpp"
#include "render_args.hpp"

namespace {

// Renderers of each method (made on first use) for a 6^3 volume: their estimate of a frame's
// memory is what `fsw render` checks before it renders.
fsw::Renderer& rendererFor(fsw::Method method) {
    static std::map<fsw::Method, std::unique_ptr<fsw::Renderer>> renderers;
    static const fsw::Volume volume = [] {
        fsw::Volume v({6, 6, 6}, fsw::ScalarType::UInt8);
        for (int64_t i = 0; i < v.voxelCount(); ++i) v.setValueAt(i, double((i * 37) % 256));
        v.updateRange();
        return v;
    }();
    auto& r = renderers[method];
    if (!r) {
        fsw::RenderOptions o;
        o.method = method;
        o.threads = 1;
        r = fsw::makeRenderer(volume, o);
    }
    return *r;
}

void runChecks(const fsw::cli::RenderArgs& a) {
    const fsw::cli::RenderPlan plan = fsw::cli::planRender(a, /*resolveDevice=*/false);
    fsw::validateOptions(plan.options);
    if (!a.volume.dims.empty()) fsw::parseScalarType(a.volume.type, "--type");
    if (!a.tf.empty()) {
        for (const std::string& name : fsw::TransferFunction::presetNames())
            if (a.tf == name) fsw::TransferFunction::preset(name);
    }
    fsw::RenderOptions cpu = plan.options;  // the size check on the CPU: no OpenCL call
    cpu.backend = fsw::Backend::Cpu;
    cpu.device = -1;
    fsw::Renderer& r = rendererFor(cpu.method);
    r.setOptions(cpu);
    r.checkFrameMemory(plan.view, fsw::cli::imageCopyBytes(plan));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
    std::vector<std::string> args{"fsw"};
    std::string cur;
    for (std::size_t i = 0; i < size; ++i) {
        if (data[i] == 0 || data[i] == '\n') {
            args.push_back(cur);
            cur.clear();
        } else {
            cur.push_back(char(data[i]));
        }
    }
    if (!cur.empty()) args.push_back(cur);
    if (args.size() > 128) return 0;
    std::vector<char*> argv;
    for (std::string& s : args) argv.push_back(s.data());

    CLI::App app{"fsw"};
    app.require_subcommand(1);
    auto renderArgs = std::make_shared<fsw::cli::RenderArgs>();
    CLI::App* render = app.add_subcommand("render", "Render a volume to an image");
    fsw::cli::addRenderOptions(*render, *renderArgs);
    const auto info = fsw::cli::addInfoCommand(app);  // the actions own their options' storage
    const auto devices = fsw::cli::addDevicesCommand(app);
    try {
        app.parse(int(argv.size()), argv.data());
    } catch (const CLI::Error&) {
        return 0;  // the tool prints the usage and exits 2 (or 0 for --help)
    }
    if (render->parsed()) fsw::fuzz::expectFswErrorsOnly([&] { runChecks(*renderArgs); });
    return 0;
}
