// One page's WebSocket: reads its messages into a FrameLoop and writes what the loop sends,
// texts in order, progress and frames newest-only (a frame not yet written is replaced by a
// newer one, so nothing queues up behind a slow page).
#pragma once
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "frame_loop.hpp"

namespace fsw::viewer {

class WsSession : public std::enable_shared_from_this<WsSession> {
  public:
    WsSession(boost::asio::ip::tcp::socket socket, Scene& scene, const State& initial);
    ~WsSession();
    void accept(boost::beast::http::request<boost::beast::http::empty_body> request);
    // Stops the frames (joins the loop's threads); the network thread calls it before the
    // server goes away.
    void stopFrames();

  private:
    void onAccept(boost::beast::error_code ec);
    void read();
    void onRead(boost::beast::error_code ec, std::size_t bytes);
    void enqueue(Outgoing message);
    void writeNext();
    void onWrite(boost::beast::error_code ec, std::size_t bytes);
    void sendText(const std::string& json);
    Sink sink();

    boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
    boost::beast::flat_buffer buffer_;
    Scene& scene_;
    State initial_;
    std::unique_ptr<FrameLoop> loop_;
    std::deque<std::string> texts_;
    std::optional<std::string> progress_;
    std::optional<std::vector<uint8_t>> frame_;
    uint64_t frameSeq_ = 0;
    std::vector<uint8_t> writing_;  // the message being written
    bool busy_ = false, closed_ = false;
};

// The "hello" message: the volume, histogram, presets, devices, state and limits.
std::string helloMessage(const Scene& scene, const State& state);

}  // namespace fsw::viewer
