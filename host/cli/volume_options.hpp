// Command-line options shared by every command that reads a volume: the path (or the
// built-in dataset) and the layout of raw files.
#pragma once
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "fsw/volume.hpp"

namespace fsw::cli {

struct VolumeOptions {
    std::string path;  // empty: the built-in Marschner-Lobb volume
    std::vector<int64_t> dims;
    std::string type = "uint8";
    std::string endian = "little";
    std::vector<double> spacing;
    uint64_t headerBytes = 0;

    void add(CLI::App& app, bool optionalPath);
    bool builtIn() const { return path.empty(); }
    // Loads the volume (throws InputError on bad input).
    Volume load() const;
    std::string describe() const;
};

}  // namespace fsw::cli
