// fsw: render volumes with the shear-warp factorization.
// Exit codes: 0 success, 2 bad input or options, 1 any other failure.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>
#include <utility>

#include "commands.hpp"
#include "fsw/error.hpp"

namespace {

// The library names its fields (RenderOptions::fourier.step); the tool's user typed a flag:
// the message is prefixed with the flag it came from.
std::string withFlag(const std::string& message) {
    static const std::pair<const char*, const char*> kFields[] = {
        {"fourier.step", "--step"},
        {"fourier step", "--step"},
        {"fourier.zoom", "--zoom"},
        {"fourier.border", "--border"},
        {"fourier window", "--window"},
        {"fourier.doublePrecision", "--precision"},
        {"fourier.classify", "--classify"},
        {"fourier.filter", "--filter"},
        {"Method::Spatial: not yet on OpenCL", "--method spatial"},
        {"preintegrated.tableSize", "--table-size"},
        {"RenderOptions::preintegrated", "--lookup/--buffer/--opacity-correction/--table-size"},
        {"RenderOptions::fourier", "--step/--zoom/--window/--border/--precision/--classify"},
        {"RenderOptions::threads", "--threads"},
        {"RenderOptions::ertThreshold", "--ert"},
        {"RenderOptions::memoryBudget", "--max-memory"},
        {"View::azimuth", "--azimuth"},
        {"View::elevation", "--elevation"},
        {"View::roll", "--roll"},
        {"View::zoom", "--magnify"},
        {"View size", "--size"},
        {"method: unknown", "--method"},
        {"warp: unknown", "--warp"},
        {"backend: unknown", "--backend"},
        {"RawLayout", "--dims/--type"},
    };
    // The field the message opens with: the earliest match (the longer one at a tie).
    const char* best = nullptr;
    std::size_t at = std::string::npos, length = 0;
    for (const auto& [field, flag] : kFields) {
        const std::size_t p = message.find(field);
        const std::size_t n = std::char_traits<char>::length(field);
        if (p != std::string::npos && (p < at || (p == at && n > length))) {
            best = flag;
            at = p;
            length = n;
        }
    }
    if (best) return std::string(best) + ": " + message;
    if (message.rfind("device ", 0) == 0) return "--" + message;
    if (message.find("use the CPU backend") != std::string::npos ||
        message.find("use Backend::Cpu") != std::string::npos)
        return message + " [--backend cpu]";
    return message;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"fsw: high-quality direct volume rendering with the shear-warp factorization"};
    app.require_subcommand(1);
    const auto render = fsw::cli::addRenderCommand(app);
    const auto info = fsw::cli::addInfoCommand(app);
    const auto devices = fsw::cli::addDevicesCommand(app);
    const auto view = fsw::cli::addViewCommand(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        app.exit(e);
        return 2;
    }
    try {
        if (app.got_subcommand("render")) return render();
        if (app.got_subcommand("info")) return info();
        if (app.got_subcommand("devices")) return devices();
        if (app.got_subcommand("view")) return view();
    } catch (const fsw::InputError& e) {
        std::fprintf(stderr, "fsw: error: %s\n", withFlag(e.what()).c_str());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fsw: failed: %s\n", e.what());
        return 1;
    }
    return 2;
}
