// Transfer functions: piecewise-linear RGBA control points, presets and a JSON file format.
//
// ## Transfer function files (JSON)
//
// `--tf` takes either a preset name (`grey-ramp`, `ct-bone`, `iso-peak`, `ml-iso`,
// `iso-solid`) or the
// path of a JSON file like this one:
//
// ```json
// {
//   "units": "normalized",
//   "points": [
//     {"x": 0.0,  "rgb": [0.0, 0.0, 0.0], "alpha": 0.0},
//     {"x": 0.3,  "rgb": [1.0, 0.5, 0.2], "alpha": 0.05},
//     {"x": 0.65, "rgb": [1.0, 1.0, 1.0], "alpha": 0.9}
//   ]
// }
// ```
//
// - `points` (required, at least one): control points sorted by `x` (equal positions are
//   allowed and make a step). Colour and opacity are interpolated linearly between points;
//   below the first and above the last point the end values hold.
//   - `x`: scalar position (see `units`).
//   - `rgb`: colour, three numbers in [0, 1], not premultiplied.
//   - `alpha`: opacity per unit length (one voxel of the finest spacing), in [0, 1];
//     renderers correct it for their actual sample distance.
// - `units` (optional): `"normalized"` (default): `x` is in [0, 1], where 0 and 1 are the
//   volume's value range (its minimum and maximum, or the range its file declares).
//   `"data"`: `x` is in the volume's own data units (e.g. Hounsfield units) and is mapped
//   with `(x - min) / (max - min)` using the volume's range; the function is cut to that
//   range, so points outside it may be given (a CT function for -1000..3000 works on a
//   volume holding 0..2000).
// - `range` (optional): `[lo, hi]`, accepted for compatibility and as documentation of the
//   data range the function was designed for; it implies `"units": "data"`. The mapping
//   always uses the volume's actual range.
// - `preset` (alternative to `points`): `{"preset": "ct-bone"}` names a built-in function.
// - `name`, `description`, `comment` (optional): ignored. Any other key is an error (to
//   catch typos); a point may also carry a `comment`.
//
// Errors name the file and the field, e.g.
// `tf.json: points[2].alpha is 1.5 (expected a number in [0, 1])`.
#include "fsw/transfer_function.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fsw/error.hpp"

namespace fsw {

namespace {

using nlohmann::json;

std::string num(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
}

std::string presetList() {
    std::string s;
    const auto names = TransferFunction::presetNames();
    for (std::size_t i = 0; i < names.size(); ++i) {
        if (i) s += ", ";
        s += names[i];
    }
    return s;
}

bool in01(double v) {
    return std::isfinite(v) && v >= 0.0 && v <= 1.0;
}

TFPoint lerp(const TFPoint& a, const TFPoint& b, double t, double position) {
    return {position, a.r + t * (b.r - a.r), a.g + t * (b.g - a.g), a.b + t * (b.b - a.b),
            a.alpha + t * (b.alpha - a.alpha)};
}

// Evaluates the piecewise-linear function given by (possibly unnormalized) sorted points.
TFPoint evalPoints(const std::vector<TFPoint>& p, double s) {
    if (s <= p.front().position) return {s, p.front().r, p.front().g, p.front().b, p.front().alpha};
    if (s >= p.back().position) return {s, p.back().r, p.back().g, p.back().b, p.back().alpha};
    // First point with position > s; its predecessor has position <= s.
    auto it = std::upper_bound(p.begin(), p.end(), s,
                               [](double v, const TFPoint& q) { return v < q.position; });
    const TFPoint& b = *it;
    const TFPoint& a = *(it - 1);
    const double d = b.position - a.position;
    const double t = d > 0 ? (s - a.position) / d : 1.0;
    return lerp(a, b, t, s);
}

// Cuts a sorted point list (positions already mapped, possibly outside [0, 1]) to [0, 1].
std::vector<TFPoint> clipToUnit(const std::vector<TFPoint>& p) {
    std::vector<TFPoint> out;
    if (p.front().position < 0.0) {
        TFPoint q = evalPoints(p, 0.0);
        q.position = 0.0;
        out.push_back(q);
    }
    for (const TFPoint& q : p)
        if (q.position >= 0.0 && q.position <= 1.0) out.push_back(q);
    if (p.back().position > 1.0) {
        TFPoint q = evalPoints(p, 1.0);
        q.position = 1.0;
        out.push_back(q);
    }
    return out;
}

const json& requireKey(const json& obj, const char* key, const std::string& where,
                       const std::string& what) {
    auto it = obj.find(key);
    if (it == obj.end()) throw InputError(what + ": " + where + "." + key + " is missing");
    return *it;
}

std::string typeName(const json& j) {
    return j.type_name();
}

double numberIn01(const json& j, const std::string& field, const std::string& what,
                  bool restrict01) {
    if (!j.is_number()) {
        throw InputError(what + ": " + field + " is " + j.dump() + " (a " + typeName(j) +
                         "; expected a number" + (restrict01 ? " in [0, 1])" : ")"));
    }
    const double v = j.get<double>();
    if (restrict01 && !in01(v))
        throw InputError(what + ": " + field + " is " + num(v) + " (expected a number in [0, 1])");
    if (!std::isfinite(v))
        throw InputError(what + ": " + field + " is " + num(v) + " (expected a finite number)");
    return v;
}

TransferFunction presetFromJson(const json& doc, const std::string& what) {
    for (auto it = doc.begin(); it != doc.end(); ++it) {
        const std::string& k = it.key();
        if (k != "preset" && k != "name" && k != "description" && k != "comment")
            throw InputError(what + ": key '" + k +
                             "' cannot be combined with 'preset' (give either a preset or "
                             "points)");
    }
    const json& p = doc["preset"];
    if (!p.is_string())
        throw InputError(what + ": preset is " + p.dump() +
                         " (expected a preset name: " + presetList() + ")");
    const std::string name = p.get<std::string>();
    const auto names = TransferFunction::presetNames();
    if (std::find(names.begin(), names.end(), name) == names.end())
        throw InputError(what + ": preset '" + name + "' is unknown (expected one of " +
                         presetList() + ")");
    return TransferFunction::preset(name);
}

}  // namespace

// ---------------------------------------------------------------------------------------------

TransferFunction::TransferFunction(std::vector<TFPoint> points) : points_(std::move(points)) {
    if (points_.empty())
        throw InputError("transfer function: no control points (expected at least one)");
    for (std::size_t i = 0; i < points_.size(); ++i) {
        const TFPoint& p = points_[i];
        const std::string where = "transfer function point " + std::to_string(i) + ": ";
        auto check = [&](double v, const char* field) {
            if (!in01(v))
                throw InputError(where + field + " is " + num(v) +
                                 " (expected a number in [0, 1])");
        };
        check(p.position, "position");
        check(p.r, "r");
        check(p.g, "g");
        check(p.b, "b");
        check(p.alpha, "alpha");
        if (i > 0 && p.position < points_[i - 1].position)
            throw InputError(where + "position " + num(p.position) + " is below point " +
                             std::to_string(i - 1) + "'s position " + num(points_[i - 1].position) +
                             " (expected positions sorted in increasing order)");
    }
}

std::array<double, 4> TransferFunction::evaluate(double s) const {
    if (points_.empty()) return {0, 0, 0, 0};
    if (std::isnan(s)) s = 0.0;
    const TFPoint p = evalPoints(points_, s);
    return {p.r, p.g, p.b, p.alpha};
}

std::vector<std::string> TransferFunction::presetNames() {
    return {"grey-ramp", "ct-bone", "iso-peak", "ml-iso", "iso-solid"};
}

TransferFunction TransferFunction::isoSolid(double v) {
    if (!(v > 0 && v < 1)) throw InputError("iso value must lie inside (0, 1) after normalization");
    const double lo = std::max(0.0, v - 0.04);
    std::vector<TFPoint> p;
    if (lo > 0) p.push_back({0.0, 0.90, 0.85, 0.70, 0.0});
    p.push_back({lo, 0.90, 0.85, 0.70, 0.0});
    p.push_back({v, 0.90, 0.85, 0.70, 1.0});
    p.push_back({1.0, 0.90, 0.85, 0.70, 1.0});
    return TransferFunction(p);
}

TransferFunction TransferFunction::preset(const std::string& name) {
    if (name == "grey-ramp") {
        // Linear grey and opacity ramps; opacity reaches 0.5 per voxel at the top.
        return TransferFunction({{0.0, 0.0, 0.0, 0.0, 0.0}, {1.0, 1.0, 1.0, 1.0, 0.5}});
    }
    if (name == "ct-bone") {
        // Air and fat transparent; soft tissue (0.3-0.45) faint orange-red; bone (>= 0.6)
        // white and nearly opaque.
        return TransferFunction({{0.00, 0.00, 0.00, 0.00, 0.00},
                                 {0.27, 0.80, 0.30, 0.20, 0.00},
                                 {0.32, 0.90, 0.40, 0.28, 0.03},
                                 {0.43, 0.95, 0.55, 0.40, 0.03},
                                 {0.48, 0.95, 0.65, 0.50, 0.00},
                                 {0.54, 1.00, 0.92, 0.80, 0.00},
                                 {0.62, 1.00, 0.98, 0.94, 0.85},
                                 {1.00, 1.00, 1.00, 1.00, 1.00}});
    }
    if (name == "iso-peak") {
        // A narrow opacity triangle at 0.5 (0.48 / 0.5 / 0.52), white-ish.
        return TransferFunction({{0.00, 0.95, 0.95, 0.90, 0.0},
                                 {0.48, 0.95, 0.95, 0.90, 0.0},
                                 {0.50, 0.95, 0.95, 0.90, 1.0},
                                 {0.52, 0.95, 0.95, 0.90, 0.0},
                                 {1.00, 0.95, 0.95, 0.90, 0.0}});
    }
    if (name == "ml-iso") {
        // The Marschner-Lobb iso-surface at 0.5: opacity triangle 0.475 / 0.5 / 0.525,
        // light ivory.
        return TransferFunction({{0.000, 0.90, 0.85, 0.70, 0.0},
                                 {0.475, 0.90, 0.85, 0.70, 0.0},
                                 {0.500, 0.90, 0.85, 0.70, 1.0},
                                 {0.525, 0.90, 0.85, 0.70, 0.0},
                                 {1.000, 0.90, 0.85, 0.70, 0.0}});
    }
    if (name == "iso-solid") {
        // Transparent below 0.46, opaque from 0.5 up: the region inside the 0.5 iso-surface
        // as a solid, which renders as a closed surface at any sampling rate.
        return isoSolid(0.5);
    }
    throw InputError("transfer function preset '" + name + "' is unknown (expected one of " +
                     presetList() + ")");
}

TransferFunction TransferFunction::fromJsonText(const std::string& text, const std::string& what,
                                                double volumeMin, double volumeMax) {
    json doc;
    // Where the parser is, for messages about errors found while parsing (a number overflow
    // names its field: "points[0].x").
    struct Frame {
        bool array;
        std::string key;
        std::size_t index;
    };
    std::vector<Frame> stack;
    auto where = [&] {
        std::string w;
        for (const Frame& f : stack) {
            if (f.array)
                w += "[" + std::to_string(f.index) + "]";
            else if (!f.key.empty())
                w += (w.empty() ? "" : ".") + f.key;
        }
        return w.empty() ? std::string("(top level)") : w;
    };
    const json::parser_callback_t track = [&](int, json::parse_event_t ev, json& parsed) {
        switch (ev) {
            case json::parse_event_t::object_start:
                stack.push_back({false, "", 0});
                break;
            case json::parse_event_t::array_start:
                stack.push_back({true, "", 0});
                break;
            case json::parse_event_t::key:
                if (!stack.empty() && parsed.is_string())
                    stack.back().key = parsed.get<std::string>();
                break;
            case json::parse_event_t::object_end:
            case json::parse_event_t::array_end:
                if (!stack.empty()) stack.pop_back();
                if (!stack.empty() && stack.back().array) ++stack.back().index;
                break;
            case json::parse_event_t::value:
                if (!stack.empty() && stack.back().array) ++stack.back().index;
                break;
        }
        return true;
    };
    try {
        doc = json::parse(text, track);
    } catch (const json::parse_error& e) {
        // e.what() carries "[json.exception.parse_error.101] parse error at line L, column C: ..."
        std::string msg = e.what();
        const auto pos = msg.find("] ");
        if (pos != std::string::npos) msg = msg.substr(pos + 2);
        throw InputError(what + ": malformed JSON: " + msg + " (byte " + std::to_string(e.byte) +
                         ")");
    } catch (const json::exception& e) {
        // e.g. out_of_range.406 "number overflow parsing '1e400'"
        std::string msg = e.what();
        const auto pos = msg.find("] ");
        if (pos != std::string::npos) msg = msg.substr(pos + 2);
        throw InputError(what + ": " + where() + ": invalid JSON: " + msg +
                         " (expected finite numbers within the range of a double)");
    }
    if (!doc.is_object())
        throw InputError(what + ": top level is a " + typeName(doc) +
                         " (expected an object with \"points\" or \"preset\")");
    if (doc.contains("preset")) return presetFromJson(doc, what);

    bool dataUnits = false;
    for (auto it = doc.begin(); it != doc.end(); ++it) {
        const std::string& k = it.key();
        if (k != "points" && k != "units" && k != "range" && k != "name" && k != "description" &&
            k != "comment")
            throw InputError(what + ": unknown key '" + k +
                             "' (expected points, units, range, preset, name, description, "
                             "comment)");
    }
    if (auto it = doc.find("range"); it != doc.end()) {
        const json& r = *it;
        if (!r.is_array() || r.size() != 2 || !r[0].is_number() || !r[1].is_number() ||
            !(r[0].get<double>() < r[1].get<double>()))
            throw InputError(what + ": range is " + r.dump() +
                             " (expected [lo, hi], two numbers with lo < hi)");
        dataUnits = true;
    }
    if (auto it = doc.find("units"); it != doc.end()) {
        const json& u = *it;
        const std::string s = u.is_string() ? u.get<std::string>() : std::string();
        if (s == "normalized") {
            if (doc.contains("range"))
                throw InputError(what +
                                 ": units is \"normalized\" but range is given (range "
                                 "implies \"data\" units)");
            dataUnits = false;
        } else if (s == "data") {
            dataUnits = true;
        } else {
            throw InputError(what + ": units is " + u.dump() +
                             " (expected \"normalized\" or \"data\")");
        }
    }
    if (dataUnits && !(volumeMax > volumeMin))
        throw InputError(what + ": positions are in data units but the volume's range [" +
                         num(volumeMin) + ", " + num(volumeMax) +
                         "] is empty (expected min < max)");

    const json& pts = requireKey(doc, "points", "(top level)", what);
    if (!pts.is_array())
        throw InputError(what + ": points is a " + typeName(pts) +
                         " (expected an array of control points)");
    if (pts.empty())
        throw InputError(what + ": points is empty (expected at least one control point)");

    std::vector<TFPoint> points;
    points.reserve(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
        const std::string where = "points[" + std::to_string(i) + "]";
        const json& p = pts[i];
        if (!p.is_object())
            throw InputError(what + ": " + where + " is a " + typeName(p) +
                             " (expected an object with x, rgb and alpha)");
        for (auto it = p.begin(); it != p.end(); ++it) {
            const std::string& k = it.key();
            if (k != "x" && k != "rgb" && k != "alpha" && k != "comment")
                throw InputError(what + ": " + where + " has unknown key '" + k +
                                 "' (expected x, rgb, alpha)");
        }
        TFPoint q{};
        q.position = numberIn01(requireKey(p, "x", where, what), where + ".x", what, !dataUnits);
        const json& rgb = requireKey(p, "rgb", where, what);
        if (!rgb.is_array() || rgb.size() != 3)
            throw InputError(what + ": " + where + ".rgb is " + rgb.dump() +
                             " (expected an array of three numbers in [0, 1])");
        q.r = numberIn01(rgb[0], where + ".rgb[0]", what, true);
        q.g = numberIn01(rgb[1], where + ".rgb[1]", what, true);
        q.b = numberIn01(rgb[2], where + ".rgb[2]", what, true);
        q.alpha = numberIn01(requireKey(p, "alpha", where, what), where + ".alpha", what, true);
        if (i > 0 && q.position < points.back().position)
            throw InputError(what + ": " + where + ".x is " + num(q.position) + ", below points[" +
                             std::to_string(i - 1) + "].x = " + num(points.back().position) +
                             " (expected points sorted by x in increasing order)");
        points.push_back(q);
    }
    if (dataUnits) {
        const double inv = 1.0 / (volumeMax - volumeMin);
        for (TFPoint& q : points) q.position = (q.position - volumeMin) * inv;
        points = clipToUnit(points);
    }
    try {
        return TransferFunction(std::move(points));
    } catch (const InputError& e) {
        throw InputError(what + ": " + e.what());
    }
}

TransferFunction TransferFunction::fromJsonFile(const std::string& path, double volumeMin,
                                                double volumeMax) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
        throw InputError(path + ": transfer function file not found");
    if (std::filesystem::is_directory(path, ec))
        throw InputError(path + ": is a directory (expected a transfer function JSON file)");
    if (!std::filesystem::is_regular_file(path, ec))
        throw InputError(path + ": is not a regular file (expected a transfer function JSON file)");
    constexpr std::uintmax_t kMaxBytes = std::uintmax_t(16) << 20;
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (ec)
        throw InputError(path + ": cannot read the transfer function file's size (" + ec.message() +
                         ")");
    if (size > kMaxBytes)
        throw InputError(path + ": transfer function file is " + std::to_string(size) +
                         " bytes (expected at most 16 MiB)");
    std::ifstream f(path, std::ios::binary);
    if (!f) {
        const int err = errno;
        throw InputError(path + ": cannot open transfer function file (" + std::strerror(err) +
                         ")");
    }
    std::ostringstream ss;
    ss << f.rdbuf();
    if (f.bad()) throw InputError(path + ": cannot read transfer function file");
    return fromJsonText(ss.str(), path, volumeMin, volumeMax);
}

TransferFunction TransferFunction::fromSpec(const std::string& presetOrPath, double volumeMin,
                                            double volumeMax) {
    const auto names = presetNames();
    if (std::find(names.begin(), names.end(), presetOrPath) != names.end())
        return preset(presetOrPath);
    std::error_code ec;
    if (std::filesystem::exists(presetOrPath, ec))
        return fromJsonFile(presetOrPath, volumeMin, volumeMax);
    throw InputError("transfer function '" + presetOrPath + "' is neither a preset (" +
                     presetList() + ") nor an existing JSON file");
}

}  // namespace fsw
