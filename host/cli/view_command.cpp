// fsw view: the volume in a browser (viewer/, web/PROTOCOL.md).
#include <spawn.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "commands.hpp"
#include "fsw/error.hpp"
#include "scene.hpp"
#include "server.hpp"
#include "volume_options.hpp"

extern char** environ;

namespace fsw::cli {

namespace {

struct ViewArgs {
    VolumeOptions volume;
    std::string bind = "127.0.0.1";
    int port = 0;
    bool open = false;
    std::string tf;
    std::string fast = "classic", quality = "fourier";
    std::string webDir;
    bool shading = false;
};

bool loopback(const std::string& address) {
    return address.rfind("127.", 0) == 0 || address == "::1" || address == "localhost";
}

// Starts the desktop's browser (xdg-open) on the URL; a warning when there is none.
void openBrowser(const std::string& url) {
    pid_t pid = 0;
    const char* argv[] = {"xdg-open", url.c_str(), nullptr};
    if (posix_spawnp(&pid, "xdg-open", nullptr, nullptr, const_cast<char**>(argv), environ) != 0)
        std::fprintf(stderr, "fsw view: warning: --open: cannot start xdg-open; open the URL by hand\n");
}

viewer::State initialState(const ViewArgs& a, const Volume& v) {
    viewer::State s;
    const std::string spec =
        !a.tf.empty() ? a.tf : (a.volume.builtIn() ? "iso-solid" : "grey-ramp");
    s.tf = TransferFunction::fromSpec(spec, v.rangeMin(), v.rangeMax());
    const std::string settings = nlohmann::json{{"type", "settings"}, {"fast", a.fast},
                                                {"quality", a.quality},
                                                {"shading", a.shading}}.dump();
    try {
        s = viewer::applyMessage(s, settings).state;
    } catch (const InputError& e) {
        throw InputError(std::string("--fast/--quality: ") + e.what());
    }
    return s;
}

int runView(const ViewArgs& a) {
    if (!a.webDir.empty() && !std::filesystem::is_directory(a.webDir))
        throw InputError("--web-dir " + a.webDir + ": not a folder");
    const std::string name =
        a.volume.builtIn() ? "Marschner-Lobb 41^3"
                           : std::filesystem::path(a.volume.path).filename().string();
    viewer::Scene scene(a.volume.load(), name);  // its volume has a range
    viewer::ServerConfig config;
    config.bind = a.bind;
    config.port = a.port;
    config.webDir = a.webDir;
    config.initial = initialState(a, scene.volume());
    const viewer::Settings& s = config.initial.settings;
    // The first frame comes at once, and no turn waits for a slice stack.
    scene.prepare(viewer::renderOptions(s.fast, s, false), config.initial.tf);
    viewer::Server server(scene, config);
    if (!loopback(a.bind))
        std::fprintf(stderr,
                     "fsw view: warning: listening on %s, reachable from other machines; the "
                     "token is all that guards it\n",
                     a.bind.c_str());
    const Dims& d = scene.volume().dims();
    std::fprintf(stderr, "fsw view: %s (%lldx%lldx%lld %s); Ctrl-C stops\n", name.c_str(),
                 (long long)d[0], (long long)d[1], (long long)d[2],
                 scalarName(scene.volume().type()));
    std::printf("fsw view: %s\n", server.url().c_str());
    std::fflush(stdout);
    if (a.open) openBrowser(server.url());
    server.run(true);
    return 0;
}

}  // namespace

std::function<int()> addViewCommand(CLI::App& app) {
    auto args = std::make_shared<ViewArgs>();
    CLI::App* cmd = app.add_subcommand(
        "view", "Serve an interactive view of the volume as a local web page (prints its URL)");
    args->volume.add(*cmd, true);
    cmd->add_option("--port", args->port, "TCP port; 0 = a free one")->capture_default_str();
    cmd->add_option("--bind", args->bind,
                    "Address to listen on (default 127.0.0.1; anything else is reachable from "
                    "other machines)")
        ->capture_default_str();
    cmd->add_flag("--open", args->open, "Open the page in the desktop's browser (xdg-open)");
    cmd->add_option("--tf", args->tf, "Initial transfer function: a preset or a JSON file");
    cmd->add_option("--fast", args->fast, "Method while the view moves: classic, preintegrated")
        ->capture_default_str();
    cmd->add_option("--quality", args->quality,
                    "Method when input rests: fourier, spatial, classic, preintegrated")
        ->capture_default_str();
    cmd->add_flag("--shading", args->shading, "Start with Blinn-Phong shading on");
    cmd->add_option("--web-dir", args->webDir,
                    "Developers: serve the page's files from this folder instead of the "
                    "embedded copies (only the embedded names)");
    return [args] { return runView(*args); };
}

}  // namespace fsw::cli
