// fsw: render volumes with the shear-warp factorization.
// Exit codes: 0 success, 2 bad input or options, 1 any other failure.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "cli/commands.hpp"
#include "fsw/error.hpp"

int main(int argc, char** argv) {
    CLI::App app{"fsw: high-quality direct volume rendering with the shear-warp factorization"};
    app.require_subcommand(1);
    const auto render = fsw::cli::addRenderCommand(app);
    const auto info = fsw::cli::addInfoCommand(app);
    const auto devices = fsw::cli::addDevicesCommand(app);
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
    } catch (const fsw::InputError& e) {
        std::fprintf(stderr, "fsw: error: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fsw: failed: %s\n", e.what());
        return 1;
    }
    return 2;
}
