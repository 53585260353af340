// The frames of one page: a fast thread renders the newest state with the fast method as
// soon as it changes (JPEG); a quality thread renders it with the quality method once no
// change came for kRest (PNG), reporting progress, and is cancelled (the library's cancel
// flag) by the next change, so a fast frame never waits for a quality one.
#pragma once
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "scene.hpp"
#include "state.hpp"

namespace fsw::viewer {

// A message for the page. Frames and progress: only the newest one waits to be sent.
struct Outgoing {
    enum class Kind { Text, Progress, Frame };
    Kind kind = Kind::Text;
    std::string text;            // Text, Progress: JSON
    std::vector<uint8_t> bytes;  // Frame: header length, JSON header, image file
    uint64_t seq = 0;            // Frame: the state version it shows
};
using Sink = std::function<void(Outgoing)>;

class FrameLoop {
  public:
    static constexpr std::chrono::milliseconds kRest{150};

    // Starts both threads; the first fast frame of `initial` is rendered at once.
    FrameLoop(Scene& scene, State initial, Sink sink);
    // Cancels a quality frame in progress and joins both threads.
    ~FrameLoop();
    FrameLoop(const FrameLoop&) = delete;
    FrameLoop& operator=(const FrameLoop&) = delete;

    // Applies a client message; a bad one is answered with an error message, nothing changes.
    void receive(std::string_view message);
    State state() const;

  private:
    struct Snapshot {
        State state;
        uint64_t version = 0;
        std::optional<int64_t> input;
    };
    void accept(const Update& u);
    void fastLoop();
    void qualityLoop();
    bool qualityDue() const;  // with lock_ held
    void renderQuality(const Snapshot& s, Image& image);
    // A fast frame as JPEG, a quality frame as PNG.
    void sendFrame(const Snapshot& s, bool quality, Method method, const Image& image,
                   const RenderStats& stats, double renderMs);
    void sendError(const std::string& message);

    Scene& scene_;
    Sink sink_;
    mutable std::mutex lock_;
    std::condition_variable wake_;
    State state_;
    uint64_t version_ = 1, fastDone_ = 0, qualityDone_ = 0, qualityRunning_ = 0;
    std::optional<int64_t> input_;
    std::chrono::steady_clock::time_point changedAt_;
    bool refineNow_ = false, stop_ = false;
    std::atomic<bool> cancel_{false};
    std::thread fast_, quality_;
};

// Throws InputError when the settings' methods cannot be made as asked (an OpenCL device
// that does not exist, a method not on that backend).
void checkSettings(const Settings& settings);

}  // namespace fsw::viewer
