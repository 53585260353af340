// The HTTP and WebSocket server of `fsw view` (Boost.Beast over Boost.Asio, one network
// thread): the page's embedded files, and /ws, where each page gets a FrameLoop. The socket
// needs the per-process token, an Origin equal to the page's own (http:// + Host) and a Host
// that names this server; messages are at most Limits::kMaxMessageBytes (a larger one closes
// the socket with 1009, "message too big").
#pragma once
#include <memory>
#include <string>

#include "scene.hpp"
#include "state.hpp"

namespace fsw::viewer {

struct ServerConfig {
    std::string bind = "127.0.0.1";
    int port = 0;        // 0: a free port
    std::string token;   // empty: 128 random bits, hex
    std::string webDir;  // developers: serve the embedded names from this folder instead
    State initial;       // what a new page starts with
};

class Server {
  public:
    // Listens at once. Throws InputError when the address cannot be bound.
    Server(Scene& scene, ServerConfig config);
    ~Server();
    Server(const Server&) = delete;
    Server& operator=(const Server&) = delete;

    int port() const;
    const std::string& token() const;
    // http://HOST:PORT/?token=TOKEN (HOST: 127.0.0.1 for a wildcard bind).
    std::string url() const;
    // Serves until stop() (from any thread) or, when handleSignals, SIGINT/SIGTERM.
    void run(bool handleSignals);
    void stop();

    struct Impl;  // the network side (server.cpp)

  private:
    std::unique_ptr<Impl> impl_;
};

}  // namespace fsw::viewer
