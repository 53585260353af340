// fsw-bench subcommands.
#pragma once
#include <CLI/CLI.hpp>
#include <functional>

namespace fsw::bench {

std::function<int()> addClassicBench(CLI::App& app);
std::function<int()> addSpectralBench(CLI::App& app);
std::function<int()> addFourierStandardBench(CLI::App& app);
std::function<int()> addFourierVolumeBench(CLI::App& app);
std::function<int()> addPreintegratedBench(CLI::App& app);
std::function<int()> addZoomErrorBench(CLI::App& app);
std::function<int()> addShiftErrorBench(CLI::App& app);

}  // namespace fsw::bench
