// fsw view's client messages (viewer/state.cpp, web/PROTOCOL.md): the input is one message's
// text, applied to a fixed state. Bad messages must be refused with fsw::InputError only (any
// other exception escapes to libFuzzer as a crash), whose message the server can send back in
// its {"type":"error"} JSON (valid UTF-8: nlohmann::json::dump throws otherwise). A message
// that is accepted must leave a
// state the server can use, checked here (abort on a violation):
//   - the camera within the protocol's bounds (viewer::Limits: width, height; zoom; finite
//     angles), the fast method one of the fast ones;
//   - the render options of its settings (viewer::renderOptions for the fast and the quality
//     method, editing or not) accepted by fsw::validateOptions;
//   - the state as the page reads it ("hello".state: viewer::toJson) sent back as view,
//     settings and tf messages accepted and giving the same state.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "fsw/error.hpp"
#include "fsw/renderer.hpp"
#include "fuzz_common.hpp"
#include "state.hpp"

namespace {

using fsw::viewer::Limits;
using nlohmann::json;

[[noreturn]] void violation(const std::string& what, const std::string& message) {
    std::fprintf(stderr, "fuzz_viewer_message: %s\n  message: %.400s\n", what.c_str(),
                 message.c_str());
    std::abort();
}

void checkOptions(const fsw::viewer::State& s, fsw::Method method, bool editing,
                  const std::string& message) {
    try {
        fsw::validateOptions(fsw::viewer::renderOptions(method, s.settings, editing));
    } catch (const std::exception& e) {
        violation(std::string("accepted settings give options validateOptions refuses (") +
                      fsw::methodName(method) + (editing ? ", editing" : "") +
                      "): " + e.what(),
                  message);
    }
}

// The "hello" state's part `key` sent back as a message of `type`: accepted, the same state.
fsw::viewer::State echoed(const fsw::viewer::State& s, const char* type, const json& fields,
                          const std::string& message) {
    json m = fields;
    m["type"] = type;
    try {
        return fsw::viewer::applyMessage(s, m.dump()).state;
    } catch (const std::exception& e) {
        violation(std::string("the state's own ") + type + " refused: " + e.what() + " (" +
                      m.dump().substr(0, 300) + ")",
                  message);
    }
}

void checkState(const fsw::viewer::State& s, const std::string& message) {
    const fsw::viewer::Camera& c = s.camera;
    if (c.width < Limits::kMinSize || c.width > Limits::kMaxSize || c.height < Limits::kMinSize ||
        c.height > Limits::kMaxSize)
        violation("camera size " + std::to_string(c.width) + "x" + std::to_string(c.height) +
                      " outside the limits",
                  message);
    if (!(c.zoom >= 0.01 && c.zoom <= 100) || !std::isfinite(c.azimuth) ||
        !std::isfinite(c.elevation) || !std::isfinite(c.roll))
        violation("camera angles or zoom out of range", message);
    if (s.settings.fast != fsw::Method::Classic && s.settings.fast != fsw::Method::Preintegrated)
        violation("fast method is not a fast one", message);
    for (const bool editing : {false, true}) {
        checkOptions(s, s.settings.fast, editing, message);
        checkOptions(s, s.settings.quality, editing, message);
    }

    const json j = fsw::viewer::toJson(s);
    const fsw::viewer::State base;
    const fsw::viewer::State v = echoed(base, "view", j.at("view"), message);
    if (v.camera.azimuth != c.azimuth || v.camera.elevation != c.elevation ||
        v.camera.roll != c.roll || v.camera.zoom != c.zoom || v.camera.width != c.width ||
        v.camera.height != c.height)
        violation("the state's own view gives another camera", message);
    const fsw::viewer::State t = echoed(base, "settings", j.at("settings"), message);
    if (fsw::viewer::toJson(t).at("settings") != j.at("settings"))
        violation("the state's own settings give other settings", message);
    const std::size_t n = s.tf.points().size();
    if (n >= 2 && n <= std::size_t(Limits::kMaxPoints)) {
        const fsw::viewer::State f = echoed(base, "tf", j.at("tf"), message);
        if (f.tf.points() != s.tf.points())
            violation("the state's own tf gives other points", message);
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
    static const fsw::viewer::State state = [] {
        fsw::viewer::State s;
        s.tf = fsw::TransferFunction::preset("ct-bone");
        return s;
    }();
    const std::string message(reinterpret_cast<const char*>(data), size);
    fsw::viewer::Update u;
    try {
        u = fsw::viewer::applyMessage(state, message);
    } catch (const fsw::InputError& e) {
        // Refused: the documented outcome; the server sends the reason back as JSON text.
        try {
            (void)json{{"type", "error"}, {"message", e.what()}}.dump();
        } catch (const json::exception& j) {
            violation(std::string("a refusal the server cannot send (") + j.what() + ")", message);
        }
        return 0;
    }
    checkState(u.state, message);
    if (u.refineNow && u.changed) violation("refine both changes the state and refines", message);
    return 0;
}
