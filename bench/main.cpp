// fsw-bench: benchmarks that print machine-readable figures (not pass/fail tests).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <map>

#include "commands.hpp"
#include "fsw/error.hpp"

namespace fsw::bench {
std::map<std::string, BenchAdder>& benchRegistry() {
    static std::map<std::string, BenchAdder> registry;
    return registry;
}
}  // namespace fsw::bench

int main(int argc, char** argv) {
    CLI::App app{"fsw-bench: speed and quality figures for the fsw renderers"};
    app.require_subcommand(1);
    std::map<std::string, fsw::bench::BenchAction> actions;
    for (const auto& [name, add] : fsw::bench::benchRegistry()) actions[name] = add(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        app.exit(e);
        return 2;
    }
    try {
        for (auto& [name, run] : actions)
            if (app.got_subcommand(name)) return run();
    } catch (const fsw::InputError& e) {
        std::fprintf(stderr, "fsw-bench: error: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fsw-bench: failed: %s\n", e.what());
        return 1;
    }
    return 2;
}
