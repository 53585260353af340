#include "ws_session.hpp"

#include <boost/asio/post.hpp>

#include "fsw/backend.hpp"
#include "fsw/version.hpp"

namespace fsw::viewer {

namespace beast = boost::beast;
namespace websocket = beast::websocket;
using nlohmann::json;

namespace {

constexpr std::size_t kMaxQueuedTexts = 256;

json devicesJson() {
    json list = json::array();
    try {
        for (const DeviceInfo& d : listOpenCLDevices())
            list.push_back({{"index", d.index}, {"name", d.name}, {"type", d.type},
                            {"platform", d.platform}});
    } catch (const std::exception&) {
        // No usable OpenCL: the page offers the CPU only.
    }
    return list;
}

}  // namespace

std::string helloMessage(const Scene& scene, const State& state) {
    const Volume& v = scene.volume();
    json presets = json::object();
    for (const std::string& name : TransferFunction::presetNames())
        presets[name] = toJson(TransferFunction::preset(name)).at("points");
    return json{{"type", "hello"},
                {"version", FSW_VERSION_STRING},
                {"volume",
                 {{"name", scene.name()},
                  {"dims", {v.dims()[0], v.dims()[1], v.dims()[2]}},
                  {"spacing", {v.spacing()[0], v.spacing()[1], v.spacing()[2]}},
                  {"scalar", scalarName(v.type())},
                  {"range", {v.rangeMin(), v.rangeMax()}}}},
                {"histogram", scene.histogram()},
                {"presets", presets},
                {"methods",
                 {{"fast", {"classic", "preintegrated"}},
                  {"quality", {"fourier", "spatial", "classic", "preintegrated"}}}},
                {"devices", devicesJson()},
                {"state", toJson(state)},
                {"limits",
                 {{"minSize", Limits::kMinSize}, {"maxSize", Limits::kMaxSize},
                  {"maxPoints", Limits::kMaxPoints}, {"maxMessage", Limits::kMaxMessageBytes}}}}
        .dump();
}

WsSession::WsSession(boost::asio::ip::tcp::socket socket, Scene& scene, const State& initial)
    : ws_(std::move(socket)), scene_(scene), initial_(initial) {}

WsSession::~WsSession() { stopFrames(); }

void WsSession::stopFrames() { loop_.reset(); }

void WsSession::accept(beast::http::request<beast::http::empty_body> request) {
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.read_message_max(Limits::kMaxMessageBytes);
    ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& r) {
        r.set(beast::http::field::server, "fsw view");
    }));
    ws_.async_accept(request, beast::bind_front_handler(&WsSession::onAccept, shared_from_this()));
}

Sink WsSession::sink() {
    // The loop's threads hand each message to the network thread; a message for a page that
    // has gone is dropped there.
    return [executor = ws_.get_executor(), self = weak_from_this()](Outgoing message) {
        boost::asio::post(executor, [self, m = std::move(message)]() mutable {
            if (auto s = self.lock()) s->enqueue(std::move(m));
        });
    };
}

void WsSession::onAccept(beast::error_code ec) {
    if (ec) return;
    sendText(helloMessage(scene_, initial_));
    loop_ = std::make_unique<FrameLoop>(scene_, initial_, sink());
    read();
}

void WsSession::read() {
    ws_.async_read(buffer_, beast::bind_front_handler(&WsSession::onRead, shared_from_this()));
}

void WsSession::onRead(beast::error_code ec, std::size_t) {
    if (ec) {  // closed, timed out, or a message over the limit (closed with 1009)
        closed_ = true;
        stopFrames();
        return;
    }
    if (!ws_.got_text()) {
        sendText(json{{"type", "error"},
                      {"message", "binary messages are not accepted (expected JSON text)"}}
                     .dump());
    } else if (loop_) {
        loop_->receive(beast::buffers_to_string(buffer_.data()));
    }
    buffer_.consume(buffer_.size());
    read();
}

void WsSession::sendText(const std::string& text) {
    Outgoing o;
    o.text = text;
    enqueue(std::move(o));
}

void WsSession::enqueue(Outgoing m) {
    if (closed_) return;
    switch (m.kind) {
        case Outgoing::Kind::Text:
            if (texts_.size() < kMaxQueuedTexts) texts_.push_back(std::move(m.text));
            break;
        case Outgoing::Kind::Progress:
            progress_ = std::move(m.text);
            break;
        case Outgoing::Kind::Frame:
            if (!frame_ || m.seq >= frameSeq_) {
                frame_ = std::move(m.bytes);
                frameSeq_ = m.seq;
            }
            break;
    }
    if (!busy_) writeNext();
}

void WsSession::writeNext() {
    bool text = true;
    if (!texts_.empty()) {
        writing_.assign(texts_.front().begin(), texts_.front().end());
        texts_.pop_front();
    } else if (progress_) {
        writing_.assign(progress_->begin(), progress_->end());
        progress_.reset();
    } else if (frame_) {
        writing_ = std::move(*frame_);
        frame_.reset();
        text = false;
    } else {
        return;
    }
    busy_ = true;
    ws_.text(text);
    ws_.async_write(boost::asio::buffer(writing_),
                    beast::bind_front_handler(&WsSession::onWrite, shared_from_this()));
}

void WsSession::onWrite(beast::error_code ec, std::size_t) {
    busy_ = false;
    if (ec) {
        closed_ = true;
        return;
    }
    writeNext();
}

}  // namespace fsw::viewer
