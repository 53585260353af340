// 1D RGBA transfer function: piecewise-linear control points over the normalized scalar
// range [0, 1] of a volume. Opacity is given per unit length (one voxel of the finest
// spacing), so renderers can correct it for their actual sample distance.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "fsw/export.hpp"

namespace fsw {

struct FSW_API TFPoint {
    double position;  // normalized scalar in [0, 1]
    double r, g, b;   // colour in [0, 1], not premultiplied
    double alpha;     // opacity per unit length, in [0, 1]
};

inline bool operator==(const TFPoint& a, const TFPoint& b) {
    return a.position == b.position && a.r == b.r && a.g == b.g && a.b == b.b && a.alpha == b.alpha;
}
inline bool operator!=(const TFPoint& a, const TFPoint& b) {
    return !(a == b);
}

class FSW_API TransferFunction {
  public:
    TransferFunction() = default;
    // Points must be sorted by position, positions in [0, 1], colours and alpha in [0, 1];
    // throws InputError otherwise. Outside the first/last point the end values hold.
    explicit TransferFunction(std::vector<TFPoint> points);

    const std::vector<TFPoint>& points() const { return points_; }
    // Piecewise-linear evaluation at normalized scalar s: {r, g, b, alpha}.
    std::array<double, 4> evaluate(double s) const;

    // Named presets: "grey-ramp", "ct-bone", "iso-peak" (a narrow opacity peak at 0.5),
    // "ml-iso" (the Marschner-Lobb iso-surface at 0.5), "iso-solid" (opaque from 0.5 up).
    // Throws InputError for unknown names.
    static TransferFunction preset(const std::string& name);
    // An iso-surface as a solid: transparent below v - 0.04, opaque from v (normalized
    // scalar in (0, 1)) up, light ivory. iso-solid is isoSolid(0.5).
    static TransferFunction isoSolid(double v);
    static std::vector<std::string> presetNames();

    // Reads the JSON format documented in README.md (and atop transfer_function.cpp):
    // {"units": "normalized" | "data" (optional, default normalized),
    //  "points": [{"x": 0.0, "rgb": [r, g, b], "alpha": a}, ...]}  or  {"preset": "name"}.
    // In "data" units (also implied by an optional "range": [lo, hi]) positions are data
    // values, mapped to normalized [0, 1] via (x - volumeMin) / (volumeMax - volumeMin) and
    // cut to [0, 1]; pass the volume's range for that.
    // Throws InputError naming the file and the field.
    static TransferFunction fromJsonFile(const std::string& path, double volumeMin = 0.0,
                                         double volumeMax = 1.0);
    static TransferFunction fromJsonText(const std::string& text, const std::string& what,
                                         double volumeMin = 0.0, double volumeMax = 1.0);
    // A preset name or a JSON file path.
    static TransferFunction fromSpec(const std::string& presetOrPath, double volumeMin = 0.0,
                                     double volumeMax = 1.0);

  private:
    std::vector<TFPoint> points_;
};

}  // namespace fsw
