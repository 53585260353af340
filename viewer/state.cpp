// Client messages of `fsw view` (web/PROTOCOL.md), checked field by field.
#include "state.hpp"

#include <cmath>
#include <initializer_list>
#include <sstream>

#include "fsw/error.hpp"

namespace fsw::viewer {

namespace {

using nlohmann::json;

// `s` as valid UTF-8: each byte that does not belong to a well-formed sequence becomes '?'.
// The server sends a refusal back as JSON ({"type":"error"}), and nlohmann::json::dump throws
// on invalid UTF-8; the message's text (a value cut short, the JSON parser's report of the
// bytes it read) need not be valid.
std::string validUtf8(const std::string& s) {
    std::string out;
    out.reserve(s.size());
    const auto* b = reinterpret_cast<const unsigned char*>(s.data());
    const std::size_t n = s.size();
    for (std::size_t i = 0; i < n;) {
        const unsigned c = b[i];
        std::size_t len = 0;
        unsigned lo = 0x80, hi = 0xBF;  // the second byte's range (RFC 3629)
        if (c < 0x80)
            len = 1;
        else if (c >= 0xC2 && c <= 0xDF)
            len = 2;
        else if (c >= 0xE0 && c <= 0xEF) {
            len = 3;
            if (c == 0xE0) lo = 0xA0;
            if (c == 0xED) hi = 0x9F;  // no surrogates
        } else if (c >= 0xF0 && c <= 0xF4) {
            len = 4;
            if (c == 0xF0) lo = 0x90;
            if (c == 0xF4) hi = 0x8F;
        }
        bool ok = len > 0 && i + len <= n;
        for (std::size_t k = 1; ok && k < len; ++k) {
            const unsigned t = b[i + k];
            ok = k == 1 ? (t >= lo && t <= hi) : (t >= 0x80 && t <= 0xBF);
        }
        if (ok) {
            out.append(s, i, len);
            i += len;
        } else {
            out += '?';
            ++i;
        }
    }
    return out;
}

// At most `n` bytes of UTF-8 `s`, cut before a character, not inside one.
std::string clipped(const std::string& s, std::size_t n) {
    if (s.size() <= n) return s;
    while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) --n;
    return s.substr(0, n);
}

[[noreturn]] void refuse(const std::string& what) {
    throw InputError(validUtf8(what));
}

std::string shown(const json& v) {
    std::string s = v.dump();
    return s.size() > 40 ? clipped(s, 37) + "..." : s;
}

// Every key of `m` must be one of `known`.
void onlyKeys(const json& m, const std::string& type, std::initializer_list<const char*> known) {
    for (const auto& [key, value] : m.items()) {
        bool ok = false;
        for (const char* k : known) ok = ok || key == k;
        if (!ok) {
            std::string list;
            for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string(k);
            refuse("message \"" + type + "\": unknown field \"" + key + "\" (expected " + list +
                   ")");
        }
    }
}

double number(const json& m, const char* key, double lo, double hi) {
    const json& v = m.at(key);
    if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < lo ||
        v.get<double>() > hi) {
        std::ostringstream s;
        s << key << " is " << shown(v) << " (expected a number in [" << lo << ", " << hi << "])";
        refuse(s.str());
    }
    return v.get<double>();
}

int integer(const json& m, const char* key, int lo, int hi) {
    const double d = number(m, key, lo, hi);
    if (d != std::floor(d)) refuse(std::string(key) + " is " + shown(m.at(key)) + " (expected an integer)");
    return int(d);
}

bool boolean(const json& m, const char* key) {
    const json& v = m.at(key);
    if (!v.is_boolean()) refuse(std::string(key) + " is " + shown(v) + " (expected true or false)");
    return v.get<bool>();
}

std::string text(const json& m, const char* key) {
    const json& v = m.at(key);
    if (!v.is_string()) refuse(std::string(key) + " is " + shown(v) + " (expected a string)");
    return v.get<std::string>();
}

template <typename Fn>
void ifGiven(const json& m, const char* key, Fn&& fn) {
    if (m.contains(key)) fn();
}

void applyCamera(const json& m, Camera& c) {
    onlyKeys(m, "view", {"type", "azimuth", "elevation", "roll", "zoom", "width", "height", "input"});
    ifGiven(m, "azimuth", [&] { c.azimuth = number(m, "azimuth", -1e6, 1e6); });
    ifGiven(m, "elevation", [&] { c.elevation = number(m, "elevation", -1e6, 1e6); });
    ifGiven(m, "roll", [&] { c.roll = number(m, "roll", -1e6, 1e6); });
    ifGiven(m, "zoom", [&] { c.zoom = number(m, "zoom", 0.01, 100); });
    ifGiven(m, "width", [&] { c.width = integer(m, "width", Limits::kMinSize, Limits::kMaxSize); });
    ifGiven(m, "height", [&] { c.height = integer(m, "height", Limits::kMinSize, Limits::kMaxSize); });
}

void applyTransferFunction(const json& m, State& s) {
    onlyKeys(m, "tf", {"type", "points", "preset", "editing"});
    if (m.contains("points") == m.contains("preset"))
        refuse("message \"tf\": give either points or preset");
    if (m.contains("preset")) {
        s.tf = TransferFunction::preset(text(m, "preset"));
    } else {
        const json& p = m.at("points");
        if (!p.is_array() || p.size() < 2 || p.size() > std::size_t(Limits::kMaxPoints))
            refuse("points: " + std::to_string(p.is_array() ? p.size() : 0) +
                   (p.is_array() ? " points" : " (not an array)") + " (expected 2.." +
                   std::to_string(Limits::kMaxPoints) + " points)");
        s.tf = TransferFunction::fromJsonText(json{{"points", p}}.dump(), "message \"tf\"");
    }
    ifGiven(m, "editing", [&] { s.tfEditing = boolean(m, "editing"); });
}

const char* classifyName(FourierOptions::Classify c) {
    return c == FourierOptions::Classify::Point ? "point" : "preintegrated";
}

// The value of `key`: one of `options`, each named as `nameOf` names it (the library's own
// names: methodName, backendName, spectralWindowName).
template <typename T, typename NameOf>
T choice(const json& m, const char* key, std::initializer_list<T> options, NameOf nameOf) {
    const std::string v = text(m, key);
    std::string list;
    for (const T option : options) {
        if (v == nameOf(option)) return option;
        list += (list.empty() ? "" : ", ") + std::string(nameOf(option));
    }
    refuse(std::string(key) + " is \"" + clipped(v, 40) + "\" (expected one of " + list + ")");
}

void applySettings(const json& m, Settings& s) {
    onlyKeys(m, "settings", {"type", "fast", "quality", "backend", "device", "step",
                             "fourierZoom", "window", "classify", "shading", "refine"});
    ifGiven(m, "fast", [&] {
        s.fast = choice(m, "fast", {Method::Classic, Method::Preintegrated}, methodName);
    });
    ifGiven(m, "quality", [&] {
        s.quality = choice(m, "quality",
                           {Method::Fourier, Method::Spatial, Method::Classic, Method::Preintegrated},
                           methodName);
    });
    ifGiven(m, "backend", [&] {
        s.backend = choice(m, "backend", {Backend::Cpu, Backend::OpenCL}, backendName);
    });
    ifGiven(m, "device", [&] { s.device = integer(m, "device", 0, 1023); });
    ifGiven(m, "step", [&] { s.step = number(m, "step", 0.05, 4); });
    ifGiven(m, "fourierZoom", [&] {
        s.fourierZoom = number(m, "fourierZoom", 0, 8);
        if (s.fourierZoom != 0 && s.fourierZoom < 1)
            refuse("fourierZoom is " + shown(m.at("fourierZoom")) + " (expected 0 (automatic) or a number in [1, 8])");
    });
    ifGiven(m, "window", [&] {
        s.window = choice(m, "window",
                          {SpectralWindow::Rectangular, SpectralWindow::Bartlett,
                           SpectralWindow::Hann, SpectralWindow::Hamming},
                          spectralWindowName);
    });
    ifGiven(m, "classify", [&] {
        s.classify = choice(m, "classify",
                            {FourierOptions::Classify::Point, FourierOptions::Classify::Preintegrated},
                            classifyName);
    });
    ifGiven(m, "shading", [&] { s.shading = boolean(m, "shading"); });
    ifGiven(m, "refine", [&] { s.refine = boolean(m, "refine"); });
}

json parseObject(std::string_view text) {
    if (text.size() > Limits::kMaxMessageBytes)
        refuse("message of " + std::to_string(text.size()) + " bytes (expected at most " +
               std::to_string(Limits::kMaxMessageBytes) + ")");
    json m;
    try {
        m = json::parse(text.begin(), text.end());
    } catch (const json::exception& e) {
        refuse(std::string("message is not JSON: ") + e.what());
    }
    if (!m.is_object() || !m.contains("type") || !m.at("type").is_string())
        refuse("message: expected a JSON object with a \"type\" (view, tf, settings, refine)");
    return m;
}

}  // namespace

Update applyMessage(const State& current, std::string_view message) {
    const json m = parseObject(message);
    const std::string type = m.at("type").get<std::string>();
    Update u{current, true, false, std::nullopt};
    try {
        if (type == "view") {
            applyCamera(m, u.state.camera);
            if (m.contains("input")) u.input = int64_t(number(m, "input", 0, 9e15));
        } else if (type == "tf") {
            applyTransferFunction(m, u.state);
        } else if (type == "settings") {
            applySettings(m, u.state.settings);
        } else if (type == "refine") {
            onlyKeys(m, "refine", {"type"});
            u.changed = false;
            u.refineNow = true;
        } else {
            refuse("message type \"" + clipped(type, 40) +
                   "\" (expected view, tf, settings or refine)");
        }
    } catch (const json::exception& e) {
        refuse("message \"" + type + "\": " + e.what());
    } catch (const InputError& e) {
        refuse(e.what());  // the library's own (a transfer function's points, a preset's name)
    }
    return u;
}

RenderOptions renderOptions(Method method, const Settings& s, bool tfEditing) {
    RenderOptions o;
    o.method = method;
    o.backend = s.backend;
    o.device = s.backend == Backend::OpenCL ? s.device : -1;
    o.shading.enabled = s.shading;
    if (method == Method::Preintegrated && tfEditing)
        o.preintegrated.integration = PreintegrationMethod::Fast;
    if (method == Method::Fourier || method == Method::Spatial) {
        o.fourier.step = s.step;
        o.fourier.zoom = s.fourierZoom;
        if (method == Method::Fourier) o.fourier.window = s.window;  // spatial: no spectrum
        o.fourier.classify = s.classify;
    }
    return o;
}

View cameraView(const Camera& c) {
    View v;
    v.azimuth = c.azimuth;
    v.elevation = c.elevation;
    v.roll = c.roll;
    v.zoom = c.zoom;
    v.width = c.width;
    v.height = c.height;
    return v;
}

nlohmann::json toJson(const TransferFunction& tf) {
    json points = json::array();
    for (const TFPoint& p : tf.points())
        points.push_back({{"x", p.position}, {"rgb", {p.r, p.g, p.b}}, {"alpha", p.alpha}});
    return json{{"points", points}};
}

nlohmann::json toJson(const State& s) {
    const Camera& c = s.camera;
    const Settings& t = s.settings;
    return json{
        {"view", {{"azimuth", c.azimuth}, {"elevation", c.elevation}, {"roll", c.roll},
                  {"zoom", c.zoom}, {"width", c.width}, {"height", c.height}}},
        {"tf", toJson(s.tf)},
        {"settings",
         {{"fast", methodName(t.fast)}, {"quality", methodName(t.quality)},
          {"backend", backendName(t.backend)}, {"device", t.device}, {"step", t.step},
          {"fourierZoom", t.fourierZoom}, {"window", spectralWindowName(t.window)},
          {"classify", classifyName(t.classify)},
          {"shading", t.shading}, {"refine", t.refine}}}};
}

}  // namespace fsw::viewer
