// What one page of `fsw view` looks at: the camera, the transfer function and the rendering
// settings, and the client messages that change them (web/PROTOCOL.md). Every message is
// checked whole before anything changes: a bad one throws fsw::InputError naming the field
// and what is accepted, and the state stays as it was.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "fsw/render.hpp"
#include "fsw/transfer_function.hpp"

namespace fsw::viewer {

// Bounds of what a message may ask for (sent to the page in "hello").
struct Limits {
    static constexpr int kMinSize = 16, kMaxSize = 4096;
    static constexpr int kMaxPoints = 256;
    static constexpr std::size_t kMaxMessageBytes = 64 * 1024;
};

struct Camera {
    double azimuth = 30, elevation = 20, roll = 0, zoom = 1;
    int width = 512, height = 512;
};

struct Settings {
    Method fast = Method::Classic;
    Method quality = Method::Fourier;
    Backend backend = Backend::Cpu;
    int device = 0;
    double step = 0.5;
    double fourierZoom = 0;  // 0: automatic
    SpectralWindow window = SpectralWindow::Rectangular;
    FourierOptions::Classify classify = FourierOptions::Classify::Point;
    bool shading = false;  // as `fsw render`; shaded slice frames took 2.4-4.9x longer here
    bool refine = true;  // false: no quality frame when input rests
};

struct State {
    Camera camera;
    TransferFunction tf;
    bool tfEditing = false;  // a point is being dragged: the fast tables suffice
    Settings settings;
};

// What a message asked for beyond the new state.
struct Update {
    State state;
    bool changed = false;             // the image would change
    bool refineNow = false;           // "refine": the quality frame now
    std::optional<int64_t> input;     // the client's input event id, echoed in frames
};

// Applies one client message (JSON text) to `current`. Throws InputError for anything
// malformed, unknown or out of range; `current` is never touched.
Update applyMessage(const State& current, std::string_view text);

// The render options of `method` for these settings (threads: 0 = all cores).
RenderOptions renderOptions(Method method, const Settings& settings, bool tfEditing);
View cameraView(const Camera& camera);

// The state as the page reads it ("hello".state).
nlohmann::json toJson(const State& state);
nlohmann::json toJson(const TransferFunction& tf);

}  // namespace fsw::viewer
