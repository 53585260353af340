// Volume loading for the command-line tool.
#include "volume_options.hpp"

#include <iostream>
#include <sstream>

#include "fsw/error.hpp"
#include "fsw/generators.hpp"
#include "fsw/volume_io.hpp"

namespace fsw::cli {

void VolumeOptions::add(CLI::App& app, bool optionalPath) {
    auto* p = app.add_option(
        "volume", path,
        "Volume file: .nrrd .nhdr .nii .nii.gz .mhd .mha .den .dcm .tif .tiff, a folder "
        "(DICOM series or TIFF stack), or raw with --dims/--type" +
            std::string(optionalPath ? " (default: built-in Marschner-Lobb 41^3)" : ""));
    if (!optionalPath) p->required();
    app.add_option("--dims", dims, "Raw volumes: dimensions X Y Z")->expected(3);
    app.add_option("--type", type, "Raw volumes: uint8, uint16, int16 or float32")
        ->capture_default_str();
    app.add_option("--endian", endian, "Raw volumes: little or big")
        ->check(CLI::IsMember({"little", "big"}))
        ->capture_default_str();
    app.add_option("--spacing", spacing,
                   "Voxel spacing X Y Z (overrides the file's; raw files default to 1 1 1)")
        ->expected(3);
    app.add_option("--header-bytes", headerBytes, "Raw volumes: bytes to skip before the data");
    app.add_option(
        "--frame", frame,
        "4D files (NRRD, NIfTI dim[4], MetaImage NDims 4): the frame to read (default 0)");
    app.add_option("--component", component,
                   "Vector files (NRRD vector/list axis, NIfTI dim[5], MetaImage channels): the "
                   "component to read (default 0)");
    app.add_option("--nan", nan,
                   "Float data holding NaN: transparent (NaN voxels take the minimum, which "
                   "renders empty where the transfer function is transparent at 0) or refuse")
        ->check(CLI::IsMember({"transparent", "refuse"}))
        ->capture_default_str();
}

ReadOptions VolumeOptions::readOptions() const {
    ReadOptions options;
    options.frame = frame < 0 ? 0 : frame;
    options.component = component < 0 ? 0 : component;
    options.nan = nan == "refuse" ? NanPolicy::Refuse : NanPolicy::Transparent;
    return options;
}

bool VolumeOptions::rawLayout(RawLayout& raw) const {
    if (dims.empty()) return false;
    raw.dims = {dims[0], dims[1], dims[2]};
    raw.type = parseScalarType(type, "--type");
    raw.endian = endian == "big" ? Endian::Big : Endian::Little;
    raw.headerBytes = headerBytes;
    return true;
}

std::optional<Vec3d> VolumeOptions::spacingOverride() const {
    if (spacing.empty()) return std::nullopt;
    for (int a = 0; a < 3; ++a) {
        if (!(spacing[a] >= 1e-6 && spacing[a] <= 1e6)) {
            std::ostringstream m;
            m << "--spacing: "
              << "xyz"[a] << " is " << spacing[a] << " (expected a voxel spacing in [1e-6, 1e6])";
            throw InputError(m.str());
        }
    }
    return Vec3d{spacing[0], spacing[1], spacing[2]};
}

Volume VolumeOptions::load() const {
    Volume v;
    const ReadOptions options = readOptions();
    ReadInfo info;
    RawLayout raw;
    if (path.empty()) {
        if (frame > 0 || component > 0)
            throw InputError(
                "--frame/--component: the built-in volume has one frame of one "
                "component (expected 0)");
        v = MarschnerLobbField::standard(41).sample();
    } else {
        v = readVolume(path, rawLayout(raw) ? &raw : nullptr, options, &info);
    }
    if (frame < 0 && info.frames > 1)
        std::cerr << "note: " << path << " has " << info.frames
                  << " frames; frame 0 was read (--frame N reads another)\n";
    if (component < 0 && info.components > 1)
        std::cerr << "note: " << path << " has " << info.components
                  << " components per voxel; component 0 was read (--component N reads another)\n";
    if (info.nanVoxels > 0)
        std::cerr << "warning: " << path << ": " << info.nanVoxels << " NaN voxel"
                  << (info.nanVoxels == 1 ? "" : "s") << " of " << v.voxelCount()
                  << " taken as no data: filled with the minimum " << v.rangeMin()
                  << " (transparent where the transfer function is; --nan refuse refuses them)\n";
    if (const std::optional<Vec3d> s = spacingOverride()) v.setSpacing(*s);
    return v;
}

std::string VolumeOptions::describe() const {
    return path.empty() ? std::string("built-in Marschner-Lobb 41^3") : path;
}

}  // namespace fsw::cli
