// The viewer's server over loopback, driven by a Beast client: static files, the socket's
// token, Origin and Host checks, frames, bad messages and the message size bound.
#include <gtest/gtest.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <thread>

#include "assets.hpp"
#include "fsw/error.hpp"
#include "fsw/generators.hpp"
#include "server.hpp"

namespace fsw::viewer {
namespace {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = net::ip::tcp;
using nlohmann::json;

class ViewerServer : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        scene_ = new Scene(MarschnerLobbField::standard(41).sample(), "ml");
        ServerConfig config;
        config.initial.tf = TransferFunction::preset("iso-solid");
        config.initial.camera.width = config.initial.camera.height = 64;
        config.initial.settings.refine = false;
        server_ = new Server(*scene_, config);
        thread_ = new std::thread([] { server_->run(false); });
    }
    static void TearDownTestSuite() {
        server_->stop();
        thread_->join();
        delete thread_;
        delete server_;
        delete scene_;
    }

    std::string host() const { return "127.0.0.1:" + std::to_string(server_->port()); }

    // A GET; with `origin` given, an upgrade request to a WebSocket from that origin.
    http::response<http::string_body> get(const std::string& target,
                                          const char* origin = nullptr) {
        tcp::socket socket(io_);
        socket.connect({net::ip::make_address("127.0.0.1"), static_cast<unsigned short>(server_->port())});
        http::request<http::empty_body> req(http::verb::get, target, 11);
        req.set(http::field::host, host());
        if (origin) {
            req.set(http::field::connection, "Upgrade");
            req.set(http::field::upgrade, "websocket");
            req.set(http::field::sec_websocket_version, "13");
            req.set(http::field::sec_websocket_key, "dGhlIHNhbXBsZSBub25jZQ==");
            if (*origin) req.set(http::field::origin, origin);
        }
        http::write(socket, req);
        beast::flat_buffer buffer;
        http::response<http::string_body> res;
        http::read(socket, buffer, res);
        return res;
    }

    // Opens the socket; returns the HTTP status of the upgrade (101 when accepted).
    int open(websocket::stream<tcp::socket>& ws, const std::string& target,
             const std::string& origin) {
        ws.next_layer().connect(
            {net::ip::make_address("127.0.0.1"), static_cast<unsigned short>(server_->port())});
        ws.set_option(websocket::stream_base::decorator([origin](websocket::request_type& r) {
            if (!origin.empty()) r.set(http::field::origin, origin);
        }));
        websocket::response_type res;
        beast::error_code ec;
        ws.handshake(res, host(), target, ec);
        return int(res.result_int());
    }

    std::string good() const { return "/ws?token=" + server_->token(); }
    std::string origin() const { return "http://" + host(); }

    // The next message: a text's JSON, or a frame's header (frame set).
    json next(websocket::stream<tcp::socket>& ws, bool* frame = nullptr) {
        beast::flat_buffer b;
        ws.read(b);
        const std::string data = beast::buffers_to_string(b.data());
        if (frame) *frame = !ws.got_text();
        if (ws.got_text()) return json::parse(data);
        const uint32_t n = uint8_t(data[0]) | uint8_t(data[1]) << 8 | uint8_t(data[2]) << 16 |
                           uint32_t(uint8_t(data[3])) << 24;
        return json::parse(data.substr(4, n));
    }
    json nextFrame(websocket::stream<tcp::socket>& ws) {
        for (;;) {
            bool frame = false;
            json m = next(ws, &frame);
            if (frame) return m;
        }
    }

    net::io_context io_;
    static Scene* scene_;
    static Server* server_;
    static std::thread* thread_;
};

Scene* ViewerServer::scene_ = nullptr;
Server* ViewerServer::server_ = nullptr;
std::thread* ViewerServer::thread_ = nullptr;

TEST_F(ViewerServer, ServesTheEmbeddedPageAndNothingElse) {
    const Asset* index = findAsset("index.html");
    ASSERT_NE(index, nullptr) << "web/index.html is not embedded";
    const auto res = get("/");
    EXPECT_EQ(res.result(), http::status::ok);
    EXPECT_EQ(res.body(), std::string(reinterpret_cast<const char*>(index->data), index->size));
    EXPECT_EQ(res[http::field::content_type], "text/html; charset=utf-8");
    EXPECT_NE(res["Content-Security-Policy"].find("default-src 'self'"), std::string::npos);
    for (const std::string& name : assetNames())
        EXPECT_EQ(get("/" + name).result(), http::status::ok) << name;
    for (const char* bad : {"/../CMakeLists.txt", "/%2e%2e/CMakeLists.txt", "/etc/passwd",
                            "/PROTOCOL.md", "/ws", "//index.html"})
        EXPECT_EQ(get(bad).result(), http::status::not_found) << bad;
    EXPECT_EQ(server_->url(), "http://" + host() + "/?token=" + server_->token());
}

TEST_F(ViewerServer, RefusesASocketWithoutTheTokenOrFromAForeignOrigin) {
    const std::string o = origin();
    EXPECT_EQ(get("/ws", o.c_str()).result(), http::status::forbidden);
    EXPECT_EQ(get("/ws?token=" + std::string(32, '0'), o.c_str()).result(),
              http::status::forbidden);
    EXPECT_EQ(get(good(), "http://evil.example").result(), http::status::forbidden);
    EXPECT_EQ(get(good(), "").result(), http::status::forbidden);  // no Origin at all
    EXPECT_EQ(get(good(), o.c_str()).result(), http::status::switching_protocols);
}

TEST_F(ViewerServer, SendsHelloAndFramesAndAnswersBadMessages) {
    websocket::stream<tcp::socket> ws(io_);
    ASSERT_EQ(open(ws, good(), origin()), 101);
    const json hello = next(ws);
    EXPECT_EQ(hello["type"], "hello");
    EXPECT_EQ(hello["volume"]["dims"], json({41, 41, 41}));
    EXPECT_EQ(hello["histogram"].size(), 256u);
    EXPECT_TRUE(hello["presets"].contains("ct-bone"));
    const json first = nextFrame(ws);
    EXPECT_EQ(first["kind"], "fast");
    EXPECT_EQ(first["width"], 64);

    ws.text(true);
    ws.write(net::buffer(std::string("{not json")));
    bool frame = true;
    json m = next(ws, &frame);
    ASSERT_FALSE(frame);
    EXPECT_EQ(m["type"], "error");
    ws.write(net::buffer(std::string(R"({"type":"view","width":80,"height":72,"input":5})")));
    const json second = nextFrame(ws);
    EXPECT_EQ(second["width"], 80);
    EXPECT_EQ(second["height"], 72);
    EXPECT_EQ(second["input"], 5);
    EXPECT_GT(second["seq"].get<uint64_t>(), first["seq"].get<uint64_t>());
}

TEST_F(ViewerServer, AMessageOverTheBoundClosesTheSocket) {
    websocket::stream<tcp::socket> ws(io_);
    ASSERT_EQ(open(ws, good(), origin()), 101);
    next(ws);  // hello
    ws.text(true);
    ws.write(net::buffer(std::string(Limits::kMaxMessageBytes + 1, ' ')));
    beast::flat_buffer b;
    beast::error_code ec;
    for (int i = 0; i < 100 && !ec; ++i) {
        ws.read(b, ec);
        b.consume(b.size());
    }
    EXPECT_EQ(ec, websocket::error::closed);
    EXPECT_EQ(ws.reason().code, websocket::close_code::too_big);
}

}  // namespace
}  // namespace fsw::viewer

namespace fsw::viewer {
namespace {

TEST(ViewerServerListen, APortInUseOrABadAddressIsBadInput) {
    Scene scene(MarschnerLobbField::standard(9).sample(), "ml9");
    ServerConfig config;
    Server first(scene, config);
    config.port = first.port();
    try {
        Server second(scene, config);
        ADD_FAILURE() << "two servers on port " << config.port;
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("cannot listen"), std::string::npos) << e.what();
    }
    config.port = 0;
    config.bind = "not-an-address";
    EXPECT_THROW(Server(scene, config), InputError);
}

}  // namespace
}  // namespace fsw::viewer
