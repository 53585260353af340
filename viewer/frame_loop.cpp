#include "frame_loop.hpp"

#include "encode.hpp"
#include "fsw/backend.hpp"
#include "fsw/error.hpp"

namespace fsw::viewer {

namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

double msSince(Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

Outgoing textMessage(const json& m, Outgoing::Kind kind = Outgoing::Kind::Text) {
    Outgoing o;
    o.kind = kind;
    o.text = m.dump();
    return o;
}

}  // namespace

void checkSettings(const Settings& s) {
    for (Method m : {s.fast, s.quality}) validateOptions(renderOptions(m, s, false));
    if (s.backend == Backend::OpenCL) resolveOpenCLDevice(s.device);
}

FrameLoop::FrameLoop(Scene& scene, State initial, Sink sink)
    : scene_(scene), sink_(std::move(sink)), state_(std::move(initial)), changedAt_(Clock::now()) {
    fast_ = std::thread([this] { fastLoop(); });
    quality_ = std::thread([this] { qualityLoop(); });
}

FrameLoop::~FrameLoop() {
    {
        std::lock_guard<std::mutex> guard(lock_);
        stop_ = true;
        cancel_ = true;
    }
    wake_.notify_all();
    fast_.join();
    quality_.join();
}

State FrameLoop::state() const {
    std::lock_guard<std::mutex> guard(lock_);
    return state_;
}

void FrameLoop::receive(std::string_view message) {
    try {
        const Update u = applyMessage(state(), message);
        checkSettings(u.state.settings);
        accept(u);
    } catch (const InputError& e) {
        sendError(e.what());
    }
}

void FrameLoop::accept(const Update& u) {
    {
        std::lock_guard<std::mutex> guard(lock_);
        state_ = u.state;
        if (u.input) input_ = u.input;
        if (u.changed) {
            ++version_;
            changedAt_ = Clock::now();
            // The frame in the making shows an older state: stop it.
            if (qualityRunning_ != 0) cancel_ = true;
        }
        refineNow_ = refineNow_ || u.refineNow;
    }
    wake_.notify_all();
}

void FrameLoop::fastLoop() {
    Image image;
    std::unique_lock<std::mutex> guard(lock_);
    for (;;) {
        wake_.wait(guard, [&] { return stop_ || fastDone_ != version_; });
        if (stop_) return;
        const Snapshot s{state_, version_, input_};
        guard.unlock();
        const Method method = s.state.settings.fast;
        try {
            RenderStats stats;
            const Clock::time_point t0 = Clock::now();
            scene_.render(renderOptions(method, s.state.settings, s.state.tfEditing), s.state.tf,
                          cameraView(s.state.camera), image, &stats, nullptr);
            sendFrame(s, false, method, image, stats, msSince(t0));
        } catch (const std::exception& e) {
            sendError(std::string("fast frame (") + methodName(method) + "): " + e.what());
        }
        guard.lock();
        fastDone_ = s.version;
    }
}

bool FrameLoop::qualityDue() const {
    if (refineNow_) return true;
    return state_.settings.refine && qualityDone_ != version_ && Clock::now() >= changedAt_ + kRest;
}

void FrameLoop::qualityLoop() {
    Image image;
    std::unique_lock<std::mutex> guard(lock_);
    {
        // While the first fast frames are looked at: the quality method's preprocessing.
        const State first = state_;
        guard.unlock();
        try {
            scene_.prepare(renderOptions(first.settings.quality, first.settings, false), first.tf);
        } catch (const std::exception&) {
            // Reported by the quality frame that needs it.
        }
        guard.lock();
    }
    for (;;) {
        while (!stop_ && !qualityDue()) {
            if (state_.settings.refine && qualityDone_ != version_)
                wake_.wait_until(guard, changedAt_ + kRest);
            else
                wake_.wait(guard);
        }
        if (stop_) return;
        const Snapshot s{state_, version_, input_};
        refineNow_ = false;
        cancel_ = false;
        qualityRunning_ = s.version;
        guard.unlock();
        renderQuality(s, image);
        guard.lock();
        qualityRunning_ = 0;
    }
}

void FrameLoop::renderQuality(const Snapshot& s, Image& image) {
    const Method method = s.state.settings.quality;
    RenderControl control;
    Clock::time_point lastSent;
    double lastFraction = -1;
    control.progress = [&](double f) {
        // At most one message per 2% or 40 ms, and always the last.
        if (f < 1 && f - lastFraction < 0.02 && msSince(lastSent) < 40) return;
        lastFraction = f;
        lastSent = Clock::now();
        sink_(textMessage({{"type", "progress"}, {"seq", s.version}, {"fraction", f}},
                          Outgoing::Kind::Progress));
    };
    control.cancel = &cancel_;
    bool done = true;
    try {
        RenderStats stats;
        const Clock::time_point t0 = Clock::now();
        scene_.render(renderOptions(method, s.state.settings, false), s.state.tf,
                      cameraView(s.state.camera), image, &stats, &control);
        sendFrame(s, true, method, image, stats, msSince(t0));
    } catch (const Cancelled&) {
        done = false;
        sink_(textMessage({{"type", "cancelled"}, {"seq", s.version}}));
    } catch (const std::exception& e) {
        sendError(std::string("quality frame (") + methodName(method) + "): " + e.what());
    }
    std::lock_guard<std::mutex> guard(lock_);
    if (done) qualityDone_ = s.version;
}

void FrameLoop::sendFrame(const Snapshot& s, bool quality, Method method, const Image& image,
                          const RenderStats& stats, double renderMs) {
    static thread_local FrameEncoder encoder;  // one per loop thread
    const Clock::time_point t0 = Clock::now();
    std::vector<uint8_t> file;
    if (quality)
        encoder.png(image, file);
    else
        encoder.jpeg(image, 85, file);
    const Camera& c = s.state.camera;
    const json header{{"seq", s.version},         {"kind", quality ? "quality" : "fast"},
                      {"format", quality ? "png" : "jpeg"},
                      {"method", methodName(method)}, {"width", image.width()},
                      {"height", image.height()}, {"azimuth", c.azimuth},
                      {"elevation", c.elevation}, {"roll", c.roll},
                      {"zoom", c.zoom},           {"input", s.input ? json(*s.input) : json()},
                      {"renderMs", renderMs},     {"encodeMs", msSince(t0)},
                      {"samples", stats.samples}, {"sampleDistance", stats.sampleDistance}};
    const std::string h = header.dump();
    Outgoing o;
    o.kind = Outgoing::Kind::Frame;
    o.seq = s.version;
    const uint32_t n = uint32_t(h.size());
    o.bytes.reserve(4 + h.size() + file.size());
    for (int i = 0; i < 4; ++i) o.bytes.push_back(uint8_t(n >> (8 * i)));  // little endian
    o.bytes.insert(o.bytes.end(), h.begin(), h.end());
    o.bytes.insert(o.bytes.end(), file.begin(), file.end());
    sink_(std::move(o));
}

void FrameLoop::sendError(const std::string& message) {
    sink_(textMessage({{"type", "error"}, {"message", message}}));
}

}  // namespace fsw::viewer
