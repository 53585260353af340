// The listener and the HTTP side of `fsw view`: static files, and the upgrade to /ws.
#include "server.hpp"

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <algorithm>
#include <chrono>
#include <fstream>
#include <iterator>
#include <mutex>
#include <sstream>

#include "access.hpp"
#include "assets.hpp"
#include "fsw/error.hpp"
#include "ws_session.hpp"

namespace fsw::viewer {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = net::ip::tcp;

const char* mimeType(std::string_view name) {
    const auto ends = [&](std::string_view e) {
        return name.size() >= e.size() && name.substr(name.size() - e.size()) == e;
    };
    if (ends(".html")) return "text/html; charset=utf-8";
    if (ends(".js") || ends(".mjs")) return "text/javascript; charset=utf-8";
    if (ends(".css")) return "text/css; charset=utf-8";
    if (ends(".svg")) return "image/svg+xml";
    if (ends(".png")) return "image/png";
    if (ends(".json")) return "application/json";
    return "application/octet-stream";
}

struct Server::Impl {
    Impl(Scene& s, ServerConfig c) : scene(s), config(std::move(c)), acceptor(io) {}

    void listen();
    void acceptNext();
    void track(const std::shared_ptr<WsSession>& s) {
        std::lock_guard<std::mutex> guard(sessionsLock);
        // Pages that have gone leave an expired entry: drop those, so the list holds the
        // pages open now, not every page ever opened.
        sessions.erase(std::remove_if(sessions.begin(), sessions.end(),
                                      [](const std::weak_ptr<WsSession>& w) { return w.expired(); }),
                       sessions.end());
        sessions.push_back(s);
    }
    // The page's file for a request path, from the embedded copies (or --web-dir).
    bool file(std::string_view path, std::string& body, std::string& name) const;

    Scene& scene;
    ServerConfig config;
    AccessRules rules;
    net::io_context io{1};
    tcp::acceptor acceptor;
    std::mutex sessionsLock;
    std::vector<std::weak_ptr<WsSession>> sessions;
};

namespace {

class HttpSession : public std::enable_shared_from_this<HttpSession> {
  public:
    HttpSession(tcp::socket socket, Server::Impl& server)
        : stream_(std::move(socket)), server_(server) {}
    void start() { read(); }

  private:
    using Request = http::request<http::empty_body>;

    void read() {
        parser_.emplace();
        parser_->header_limit(8 * 1024);
        parser_->body_limit(0);
        stream_.expires_after(std::chrono::seconds(30));
        http::async_read(stream_, buffer_, *parser_,
                         beast::bind_front_handler(&HttpSession::onRead, shared_from_this()));
    }

    void onRead(beast::error_code ec, std::size_t) {
        if (ec) return;  // closed, timed out or malformed: the connection ends
        Request request = parser_->release();
        if (beast::websocket::is_upgrade(request)) return upgrade(std::move(request));
        respond(request);
    }

    void upgrade(Request request) {
        const std::string why =
            refusal(server_.rules, request.target(), request[http::field::host],
                    request[http::field::origin]);
        if (!why.empty()) return send(request, http::status::forbidden, why + "\n", "text/plain");
        stream_.expires_never();
        auto ws = std::make_shared<WsSession>(stream_.release_socket(), server_.scene,
                                              server_.config.initial);
        server_.track(ws);
        ws->accept(std::move(request));
    }

    void respond(const Request& request) {
        if (request.method() != http::verb::get && request.method() != http::verb::head)
            return send(request, http::status::method_not_allowed, "GET only\n", "text/plain");
        std::string body, name;
        if (!server_.file(targetPath(request.target()), body, name))
            return send(request, http::status::not_found, "not found\n", "text/plain");
        send(request, http::status::ok, std::move(body), mimeType(name));
    }

    void send(const Request& request, http::status status, std::string body, const char* type) {
        auto r = std::make_shared<http::response<http::string_body>>(status, request.version());
        r->set(http::field::server, "fsw view");
        r->set(http::field::content_type, type);
        r->set(http::field::cache_control, "no-store");
        r->set("X-Content-Type-Options", "nosniff");
        r->set("Referrer-Policy", "no-referrer");
        r->set("Content-Security-Policy",
               "default-src 'self'; img-src 'self' blob: data:; connect-src 'self'");
        r->keep_alive(request.keep_alive() && status == http::status::ok);
        const std::size_t size = body.size();
        if (request.method() != http::verb::head) r->body() = std::move(body);
        r->content_length(size);
        http::async_write(stream_, *r,
                          [self = shared_from_this(), r](beast::error_code ec, std::size_t) {
                              if (ec || !r->keep_alive()) {
                                  beast::error_code ignored;
                                  self->stream_.socket().shutdown(tcp::socket::shutdown_send,
                                                                  ignored);
                                  return;
                              }
                              self->read();
                          });
    }

    beast::tcp_stream stream_;
    beast::flat_buffer buffer_;
    std::optional<http::request_parser<http::empty_body>> parser_;
    Server::Impl& server_;
};

}  // namespace

bool Server::Impl::file(std::string_view path, std::string& body, std::string& name) const {
    name = path == "/" ? "index.html" : std::string(path.substr(path.empty() ? 0 : 1));
    const Asset* asset = findAsset(name);
    if (!asset) return false;  // only the embedded names, never another path
    if (config.webDir.empty()) {
        body.assign(reinterpret_cast<const char*>(asset->data), asset->size);
        return true;
    }
    std::ifstream in(config.webDir + "/" + name, std::ios::binary);
    if (!in) return false;
    body.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    return true;
}

void Server::Impl::listen() {
    beast::error_code ec;
    const net::ip::address address = net::ip::make_address(config.bind, ec);
    if (ec) throw InputError("--bind: '" + config.bind + "' is not an IP address (expected e.g. 127.0.0.1)");
    if (config.port < 0 || config.port > 65535)
        throw InputError("--port: " + std::to_string(config.port) + " (expected 0..65535)");
    const tcp::endpoint endpoint(address, static_cast<unsigned short>(config.port));
    acceptor.open(endpoint.protocol(), ec);
    if (!ec) acceptor.set_option(net::socket_base::reuse_address(true), ec);
    if (!ec) acceptor.bind(endpoint, ec);
    if (!ec) acceptor.listen(net::socket_base::max_listen_connections, ec);
    if (ec)
        throw InputError("--bind " + config.bind + " --port " + std::to_string(config.port) +
                         ": cannot listen (" + ec.message() + ")");
}

void Server::Impl::acceptNext() {
    acceptor.async_accept(net::make_strand(io), [this](beast::error_code ec, tcp::socket socket) {
        if (ec) return;  // the acceptor was closed
        std::make_shared<HttpSession>(std::move(socket), *this)->start();
        acceptNext();
    });
}

Server::Server(Scene& scene, ServerConfig config)
    : impl_(std::make_unique<Impl>(scene, std::move(config))) {
    if (impl_->config.token.empty()) impl_->config.token = randomToken();
    impl_->rules = {impl_->config.token, impl_->config.bind};
    impl_->listen();
}

Server::~Server() = default;

int Server::port() const { return impl_->acceptor.local_endpoint().port(); }
const std::string& Server::token() const { return impl_->config.token; }

std::string Server::url() const {
    const std::string& b = impl_->config.bind;
    std::string host = b == "0.0.0.0" ? "127.0.0.1" : b == "::" ? "[::1]" : b;
    if (host.find(':') != std::string::npos && host.front() != '[') host = "[" + host + "]";
    return "http://" + host + ":" + std::to_string(port()) + "/?token=" + token();
}

void Server::run(bool handleSignals) {
    net::signal_set signals(impl_->io);
    if (handleSignals) {
        signals.add(SIGINT);
        signals.add(SIGTERM);
        signals.async_wait([this](beast::error_code ec, int) {
            if (!ec) impl_->io.stop();
        });
    }
    impl_->acceptNext();
    impl_->io.run();
    // The pages' frame threads post to the network thread: stop them while it still exists.
    std::lock_guard<std::mutex> guard(impl_->sessionsLock);
    for (auto& weak : impl_->sessions)
        if (auto s = weak.lock()) s->stopFrames();
    impl_->sessions.clear();
}

void Server::stop() {
    net::post(impl_->io, [this] { impl_->io.stop(); });
}

}  // namespace fsw::viewer
