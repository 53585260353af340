// Client messages of fsw view: each field checked, a bad message refused whole.
#include <gtest/gtest.h>

#include <string>

#include "fsw/error.hpp"
#include "fsw/renderer.hpp"
#include "state.hpp"

namespace fsw::viewer {
namespace {

std::string points(int n) {
    std::string s = "[";
    for (int i = 0; i < n; ++i) {
        if (i) s += ",";
        s += "{\"x\":" + std::to_string(double(i) / (n - 1)) + ",\"rgb\":[1,1,1],\"alpha\":0.5}";
    }
    return s + "]";
}

TEST(ViewerState, ViewMessageSetsTheGivenFieldsOnly) {
    State s;
    const Update u = applyMessage(s, R"({"type":"view","azimuth":-45.5,"width":640,"input":7})");
    EXPECT_TRUE(u.changed);
    EXPECT_EQ(u.state.camera.azimuth, -45.5);
    EXPECT_EQ(u.state.camera.width, 640);
    EXPECT_EQ(u.state.camera.height, s.camera.height);
    EXPECT_EQ(u.state.camera.elevation, s.camera.elevation);
    ASSERT_TRUE(u.input.has_value());
    EXPECT_EQ(*u.input, 7);
}

TEST(ViewerState, BadMessagesAreRefusedNamingTheField) {
    const State s;
    const std::pair<const char*, const char*> cases[] = {
        {"{not json", "not JSON"},
        {"[1,2]", "JSON object"},
        {R"({"azimuth":3})", "JSON object"},
        {R"({"type":"fly"})", "message type"},
        {R"({"type":"view","azimuth":"nan"})", "azimuth"},
        {R"({"type":"view","azimuth":1e400})", "not JSON"},
        {R"({"type":"view","elevation":null})", "elevation"},
        {R"({"type":"view","width":100000,"height":100000})", "width"},
        {R"({"type":"view","height":15})", "height"},
        {R"({"type":"view","width":512.5})", "integer"},
        {R"({"type":"view","zoom":0})", "zoom"},
        {R"({"type":"view","pan":1})", "unknown field"},
        {R"({"type":"tf"})", "either points or preset"},
        {R"({"type":"tf","preset":"no-such"})", "no-such"},
        {R"({"type":"tf","points":[{"x":0.5}]})", "points"},
        {R"({"type":"tf","points":[{"x":0.9,"rgb":[1,1,1],"alpha":1},{"x":0.1,"rgb":[1,1,1],"alpha":1}]})",
         "sorted"},
        {R"({"type":"settings","fast":"fourier"})", "fast"},
        {R"({"type":"settings","step":0})", "step"},
        {R"({"type":"settings","fourierZoom":0.5})", "fourierZoom"},
        {R"({"type":"settings","shading":"yes"})", "shading"},
        {R"({"type":"refine","now":true})", "unknown field"},
    };
    for (const auto& [message, word] : cases) {
        try {
            applyMessage(s, message);
            ADD_FAILURE() << "accepted: " << message;
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(word), std::string::npos)
                << message << " -> " << e.what();
        }
    }
}

// Found by the viewer_message fuzz harness
// (tests/fuzz/regressions/viewer_message/invalid-utf8-in-refusal-cut-value): a refusal quoted a
// value cut after 40 bytes, inside a character, and the server's {"type":"error"} reply
// (nlohmann::json::dump) threw on the invalid UTF-8; so did the JSON parser's report of bytes
// that are not UTF-8. Every refusal is valid UTF-8 now.
TEST(ViewerState, RefusalsAreValidUtf8TheServerCanSendBack) {
    const State s;
    std::string euros;
    for (int i = 0; i < 30; ++i) euros += "\u20ac";  // 3 bytes each in UTF-8
    const std::string cases[] = {
        R"({"type":"settings","window":")" + euros + R"("})",
        R"({"type":")" + euros + R"("})",
        R"({"type":"view","azimuth":")" + euros + R"("})",
        "{\"type\":\"view\",\"azimuth\":\"\xff\xfe\"}",
        "{\"type\":\xff}",
        "{\"type\":\"tf\",\"preset\":\"\xe2\x82\"}",
    };
    for (const std::string& message : cases) {
        try {
            applyMessage(s, message);
            ADD_FAILURE() << "accepted: " << message;
        } catch (const InputError& e) {
            const nlohmann::json reply = {{"type", "error"}, {"message", e.what()}};
            EXPECT_NO_THROW((void)reply.dump()) << message << " -> " << e.what();
        }
    }
    // The cut value ends before the character it would have split.
    try {
        applyMessage(s, cases[0]);
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("window is \"\xe2\x82\xac"), std::string::npos)
            << e.what();
        EXPECT_EQ(std::string(e.what()).find('?'), std::string::npos) << e.what();
    }
}

TEST(ViewerState, TransferFunctionPointsAreBounded) {
    const State s;
    const Update ok = applyMessage(s, "{\"type\":\"tf\",\"editing\":true,\"points\":" +
                                          points(Limits::kMaxPoints) + "}");
    EXPECT_EQ(ok.state.tf.points().size(), std::size_t(Limits::kMaxPoints));
    EXPECT_TRUE(ok.state.tfEditing);
    EXPECT_THROW(applyMessage(s, "{\"type\":\"tf\",\"points\":" + points(300) + "}"), InputError);
    EXPECT_THROW(applyMessage(s, std::string(Limits::kMaxMessageBytes + 1, ' ')), InputError);
}

TEST(ViewerState, RefineChangesNothingButAsksForTheQualityFrame) {
    const Update u = applyMessage(State{}, R"({"type":"refine"})");
    EXPECT_FALSE(u.changed);
    EXPECT_TRUE(u.refineNow);
}

TEST(ViewerState, SettingsBecomeOptionsTheLibraryAccepts) {
    State s;
    s = applyMessage(s, R"({"type":"settings","fast":"preintegrated","quality":"spatial",
                           "step":0.25,"fourierZoom":2,"window":"hann","classify":"preintegrated",
                           "shading":false})").state;
    const RenderOptions fast = renderOptions(s.settings.fast, s.settings, true);
    EXPECT_EQ(fast.method, Method::Preintegrated);
    EXPECT_EQ(fast.preintegrated.integration, PreintegrationMethod::Fast);
    EXPECT_NO_THROW(validateOptions(fast));
    EXPECT_EQ(renderOptions(s.settings.fast, s.settings, false).preintegrated.integration,
              PreintegrationMethod::Exact);
    const RenderOptions quality = renderOptions(s.settings.quality, s.settings, false);
    EXPECT_EQ(quality.fourier.step, 0.25);
    EXPECT_EQ(quality.fourier.window, SpectralWindow::Rectangular);  // spatial: no spectrum
    EXPECT_EQ(renderOptions(Method::Fourier, s.settings, false).fourier.window,
              SpectralWindow::Hann);
    EXPECT_FALSE(quality.shading.enabled);
    EXPECT_NO_THROW(validateOptions(quality));
    EXPECT_NO_THROW(validateOptions(renderOptions(Method::Classic, s.settings, false)));
}

TEST(ViewerState, StateRoundTripsThroughItsJson) {
    State s;
    s.tf = TransferFunction::preset("ct-bone");
    const nlohmann::json j = toJson(s);
    const Update u = applyMessage(State{}, nlohmann::json{{"type", "tf"},
                                                          {"points", j["tf"]["points"]}}
                                               .dump());
    EXPECT_EQ(u.state.tf.points(), s.tf.points());
    EXPECT_EQ(j["settings"]["quality"], "fourier");
    EXPECT_EQ(j["view"]["width"], 512);
}

}  // namespace
}  // namespace fsw::viewer
