// Command-line options shared by every command that reads a volume: the path (or the
// built-in dataset), the layout of raw files, the frame and component of 4D and vector files
// and how NaN is taken.
#pragma once
#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "fsw/volume.hpp"
#include "fsw/volume_io.hpp"

namespace fsw::cli {

struct VolumeOptions {
    std::string path;  // empty: the built-in Marschner-Lobb volume
    std::vector<int64_t> dims;
    std::string type = "uint8";
    std::string endian = "little";
    std::vector<double> spacing;
    uint64_t headerBytes = 0;
    int64_t frame = -1;      // -1: not given (frame 0, with a note when the file has more)
    int64_t component = -1;  // -1: not given (component 0, with a note)
    std::string nan = "transparent";

    void add(CLI::App& app, bool optionalPath);
    bool builtIn() const { return path.empty(); }
    // Loads the volume (throws InputError on bad input). Notes on stderr: a file of several
    // frames or components read without --frame/--component, NaN voxels made transparent.
    Volume load() const;
    // The reader's options from --frame, --component and --nan.
    ReadOptions readOptions() const;
    // The raw layout from --dims, --type, --endian, --header-bytes (false: not given, the
    // file's header says).
    bool rawLayout(RawLayout& raw) const;
    // --spacing, checked (InputError naming the flag); nullopt when not given.
    std::optional<Vec3d> spacingOverride() const;
    std::string describe() const;
};

}  // namespace fsw::cli
