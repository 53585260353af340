// The frame loop of one page: fast frames at once, the quality frame after the rest, its
// cancellation by the next change, bad messages refused without a change.
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <vector>

#include "frame_loop.hpp"
#include "fsw/generators.hpp"

namespace fsw::viewer {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

struct Received {
    json header;  // frames: the header; texts: the message
    bool frame = false;
    std::vector<uint8_t> image;
};

// Collects what the loop sends; waits for a message that satisfies a predicate.
class Collector {
  public:
    Sink sink() {
        return [this](Outgoing o) {
            Received r;
            if (o.kind == Outgoing::Kind::Frame) {
                const uint32_t n = uint32_t(o.bytes[0]) | uint32_t(o.bytes[1]) << 8 |
                                   uint32_t(o.bytes[2]) << 16 | uint32_t(o.bytes[3]) << 24;
                r.frame = true;
                r.header = json::parse(o.bytes.begin() + 4, o.bytes.begin() + 4 + n);
                r.image.assign(o.bytes.begin() + 4 + n, o.bytes.end());
            } else {
                r.header = json::parse(o.text);
            }
            std::lock_guard<std::mutex> g(lock_);
            all_.push_back(std::move(r));
            cv_.notify_all();
        };
    }
    template <typename Pred>
    Received waitFor(Pred pred, std::chrono::seconds timeout = 60s) {
        std::unique_lock<std::mutex> g(lock_);
        std::size_t seen = 0;
        const auto until = std::chrono::steady_clock::now() + timeout;
        for (;;) {
            for (; seen < all_.size(); ++seen)
                if (pred(all_[seen])) return all_[seen];
            if (cv_.wait_until(g, until) == std::cv_status::timeout && seen == all_.size())
                throw std::runtime_error("timed out waiting for a message");
        }
    }
    std::vector<Received> all() {
        std::lock_guard<std::mutex> g(lock_);
        return all_;
    }

  private:
    std::mutex lock_;
    std::condition_variable cv_;
    std::vector<Received> all_;
};

bool isFrame(const Received& r, const char* kind) { return r.frame && r.header["kind"] == kind; }
bool isText(const Received& r, const char* type) { return !r.frame && r.header["type"] == type; }

State smallState() {
    State s;
    s.tf = TransferFunction::preset("iso-solid");
    s.camera.width = s.camera.height = 96;
    return s;
}

Scene& mlScene() {
    static Scene scene(MarschnerLobbField::standard(41).sample(), "ml");
    return scene;
}

TEST(ViewerFrameLoop, FastFrameAtOnceThenTheQualityFrameWithFullProgress) {
    Collector c;
    FrameLoop loop(mlScene(), smallState(), c.sink());
    const Received fast = c.waitFor([](const Received& r) { return isFrame(r, "fast"); });
    EXPECT_EQ(fast.header["format"], "jpeg");
    EXPECT_EQ(fast.header["method"], "classic");
    EXPECT_EQ(fast.header["width"], 96);
    ASSERT_GE(fast.image.size(), 4u);
    EXPECT_EQ(fast.image[0], 0xFF);  // JPEG SOI
    EXPECT_EQ(fast.image[1], 0xD8);
    const Received quality = c.waitFor([](const Received& r) { return isFrame(r, "quality"); });
    EXPECT_EQ(quality.header["format"], "png");
    EXPECT_EQ(quality.header["method"], "fourier");
    EXPECT_EQ(quality.header["seq"], fast.header["seq"]);
    EXPECT_EQ(quality.image[1], 'P');
    EXPECT_GT(quality.header["samples"].get<int64_t>(), 0);
    const Received last = c.waitFor([](const Received& r) {
        return isText(r, "progress") && r.header["fraction"] == 1.0;
    });
    EXPECT_EQ(last.header["seq"], quality.header["seq"]);
}

TEST(ViewerFrameLoop, ABadMessageIsAnsweredAndChangesNothing) {
    Collector c;
    FrameLoop loop(mlScene(), smallState(), c.sink());
    c.waitFor([](const Received& r) { return isFrame(r, "fast"); });
    const State before = loop.state();
    loop.receive(R"({"type":"view","width":100000,"height":100000})");
    loop.receive(R"({"type":"settings","backend":"opencl","device":999})");
    const Received e = c.waitFor([](const Received& r) { return isText(r, "error"); });
    EXPECT_NE(e.header["message"].get<std::string>().find("width"), std::string::npos);
    c.waitFor([](const Received& r) {
        return isText(r, "error") && r.header["message"].get<std::string>().find("device") !=
                                         std::string::npos;
    });
    EXPECT_EQ(loop.state().camera.width, before.camera.width);
    EXPECT_EQ(loop.state().settings.backend, Backend::Cpu);
    loop.receive(R"({"type":"view","azimuth":75,"input":3})");
    const Received next = c.waitFor(
        [](const Received& r) { return isFrame(r, "fast") && r.header["input"] == 3; });
    EXPECT_EQ(next.header["azimuth"], 75.0);
}

TEST(ViewerFrameLoop, AChangeCancelsTheQualityFrameInTheMaking) {
    Collector c;
    State s = smallState();
    s.camera.width = s.camera.height = 256;
    s.settings.step = 0.1;  // a slow quality frame: hundreds of slices at zoom 8
    s.settings.fourierZoom = 8;
    FrameLoop loop(mlScene(), s, c.sink());
    const Received running = c.waitFor([](const Received& r) {
        return isText(r, "progress") && r.header["fraction"] > 0.0 && r.header["fraction"] < 1.0;
    });
    loop.receive(R"({"type":"view","azimuth":10,"input":1})");
    const Received cancelled = c.waitFor([](const Received& r) { return isText(r, "cancelled"); });
    EXPECT_EQ(cancelled.header["seq"], running.header["seq"]);
    c.waitFor([](const Received& r) { return isFrame(r, "fast") && r.header["input"] == 1; });
    loop.receive(R"({"type":"settings","step":1,"fourierZoom":1})");
    const Received quality = c.waitFor([](const Received& r) { return isFrame(r, "quality"); });
    EXPECT_GT(quality.header["seq"].get<uint64_t>(), running.header["seq"].get<uint64_t>());
    for (const Received& r : c.all())  // the cancelled frame never arrives
        if (isFrame(r, "quality")) {
            EXPECT_NE(r.header["seq"], running.header["seq"]);
        }
}

}  // namespace
}  // namespace fsw::viewer
