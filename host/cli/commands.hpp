// The subcommands of the fsw tool.
#pragma once
#include <CLI/CLI.hpp>
#include <functional>

namespace fsw::cli {

// Each adds its subcommand to `app` and returns the action to run when it was chosen.
std::function<int()> addRenderCommand(CLI::App& app);
std::function<int()> addInfoCommand(CLI::App& app);
std::function<int()> addDevicesCommand(CLI::App& app);
std::function<int()> addViewCommand(CLI::App& app);

}  // namespace fsw::cli
