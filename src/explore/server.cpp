// HTTP and WebSocket on one port with Boost.Beast: one io_context on the thread that calls
// run(); frames come from the GL thread (frame_loop.cpp) through posted handlers.
#include "voxbench/explore/server.hpp"

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <chrono>
#include <cstdio>
#include <deque>
#include <random>
#include <set>

#include "frame_loop.hpp"

namespace voxbench::explore {

// The embedded page and script (assets/, embedded at build time by embed_assets.cmake).
namespace assets {
extern const char* const kIndexHtml;
extern const char* const kExploreJs;
}  // namespace assets

namespace {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = net::ip::tcp;
using Clock = std::chrono::steady_clock;

constexpr std::size_t kMaxControlMessages = 64;  // text messages waiting for a slow tab

// The value of `key` in the query of `target` ("/ws?token=abc"), or "".
std::string queryValue(std::string_view target, std::string_view key) {
  const std::size_t q = target.find('?');
  if (q == std::string_view::npos) return "";
  std::string_view query = target.substr(q + 1);
  while (!query.empty()) {
    const std::size_t amp = query.find('&');
    const std::string_view pair = query.substr(0, amp);
    const std::size_t eq = pair.find('=');
    if (eq != std::string_view::npos && pair.substr(0, eq) == key) return std::string(pair.substr(eq + 1));
    if (amp == std::string_view::npos) break;
    query.remove_prefix(amp + 1);
  }
  return "";
}

std::string_view pathOf(std::string_view target) {
  return target.substr(0, target.find('?'));
}

// Compares without an early exit (the token is a secret).
bool sameSecret(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

// An open connection (HTTP or WebSocket), closed at once when the server stops.
class Connection {
 public:
  virtual ~Connection() = default;
  virtual void kill() = 0;
};

}  // namespace

struct Server::Impl {
  ServerOptions options;
  net::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  net::signal_set signals{ioc};
  std::unique_ptr<detail::FrameLoop> loop;
  int boundPort = 0;
  int openTabs = 0;
  bool stopping = false;
  std::set<std::shared_ptr<Connection>> connections;  // keeps sessions alive while open

  void accept();
  void shutdown();
};

namespace {

using Impl = Server::Impl;

class WsSession final : public Connection, public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(Impl& server, tcp::socket socket) : server_(server), ws_(std::move(socket)) {}

  void start(http::request<http::string_body> req, bool overCap) {
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.set_option(websocket::stream_base::decorator(
        [](websocket::response_type& res) { res.set(http::field::server, "voxbench explore"); }));
    ws_.read_message_max(kMaxMessageBytes);
    ws_.auto_fragment(false);
    overCap_ = overCap;
    ws_.async_accept(req, [self = shared_from_this()](beast::error_code ec) { self->onAccept(ec); });
  }

  void close(websocket::close_code code, const std::string& reason) {
    if (closing_) return;
    closing_ = true;
    releaseTab();  // the tab's place and GL state are freed now, not after the peer's reply
    ws_.async_close(websocket::close_reason(code, reason),
                    [self = shared_from_this()](beast::error_code) { self->finish(); });
  }

  void kill() override {
    beast::error_code ec;
    ws_.next_layer().socket().close(ec);
  }

 private:
  void onAccept(beast::error_code ec) {
    if (ec) return finish();
    if (overCap_) {
      const std::string msg =
          "{\"t\":\"error\",\"fatal\":true,\"message\":\"" + std::to_string(server_.options.maxTabs) +
          " tabs are open, the most this explorer serves (--max-tabs): close one and reload\"}";
      queueText(std::make_shared<const std::string>(msg));
      closeAfterWrite_ = true;
      return;
    }
    ++server_.openTabs;
    counted_ = true;
    std::weak_ptr<WsSession> weak = shared_from_this();
    net::io_context& ioc = server_.ioc;
    tab_ = server_.loop->openTab([weak, &ioc](detail::Outgoing out) {
      net::post(ioc, [weak, out = std::move(out)]() mutable {
        if (auto self = weak.lock()) self->deliver(std::move(out));
      });
    });
    tabOpen_ = true;
    tokens_ = server_.options.maxMessagesPerSecond;
    lastRefill_ = Clock::now();
    read();
  }

  void read() {
    ws_.async_read(buffer_,
                   [self = shared_from_this()](beast::error_code ec, std::size_t) { self->onRead(ec); });
  }

  void onRead(beast::error_code ec) {
    if (ec == websocket::error::message_too_big) {
      // Beast has failed the connection; say why in the log of the server.
      return finish();
    }
    if (ec) return finish();
    if (!ws_.got_text()) {
      buffer_.consume(buffer_.size());
      return close(websocket::close_code::unknown_data, "expected JSON text messages");
    }
    // A token bucket: a second's worth of messages as a burst, refilled at the rate.
    const auto now = Clock::now();
    const double rate = server_.options.maxMessagesPerSecond;
    tokens_ = std::min(rate, tokens_ + rate * std::chrono::duration<double>(now - lastRefill_).count());
    lastRefill_ = now;
    if (tokens_ < 1.0) {
      buffer_.consume(buffer_.size());
      return close(websocket::close_code::policy_error,
                   "more than " + std::to_string(static_cast<int>(rate)) + " messages a second");
    }
    tokens_ -= 1.0;
    const std::string text = beast::buffers_to_string(buffer_.data());
    buffer_.consume(buffer_.size());
    auto event = parseClientMessage(text);
    if (!event) {
      std::string reason = "malformed message: " + event.error().message;
      if (reason.size() > 120) reason.resize(120);  // a close reason holds at most 123 bytes
      return close(websocket::close_code::policy_error, reason);
    }
    server_.loop->push(tab_, *event);
    read();
  }

  // Frames: the newest replaces one not yet sent; text messages queue (bounded).
  void deliver(detail::Outgoing out) {
    if (closing_) return;
    if (out.binary) {
      frame_ = std::move(out.data);
    } else {
      if (texts_.size() >= kMaxControlMessages)
        return close(websocket::close_code::policy_error, "not reading");
      texts_.push_back(std::move(out.data));
    }
    write();
  }

  void queueText(std::shared_ptr<const std::string> text) {
    texts_.push_back(std::move(text));
    write();
  }

  void write() {
    if (writing_ || closing_) return;
    std::shared_ptr<const std::string> next;
    bool binary = false;
    if (!texts_.empty()) {
      next = std::move(texts_.front());
      texts_.pop_front();
    } else if (frame_) {
      next = std::move(frame_);
      frame_.reset();
      binary = true;
    } else {
      if (closeAfterWrite_) close(websocket::close_code::try_again_later, "too many tabs open");
      return;
    }
    writing_ = true;
    ws_.binary(binary);
    ws_.async_write(net::buffer(*next), [self = shared_from_this(), next](beast::error_code ec, std::size_t) {
      self->writing_ = false;
      if (ec) return self->finish();
      self->write();
    });
  }

  void releaseTab() {
    if (tabOpen_) server_.loop->closeTab(tab_);
    tabOpen_ = false;
    if (counted_) --server_.openTabs;
    counted_ = false;
  }

  void finish() {
    if (finished_) return;
    finished_ = true;
    releaseTab();
    server_.connections.erase(shared_from_this());
  }

  Impl& server_;
  websocket::stream<beast::tcp_stream> ws_;
  beast::flat_buffer buffer_;
  int tab_ = 0;
  bool tabOpen_ = false, counted_ = false, overCap_ = false, closeAfterWrite_ = false;
  bool writing_ = false, closing_ = false, finished_ = false;
  std::shared_ptr<const std::string> frame_;
  std::deque<std::shared_ptr<const std::string>> texts_;
  double tokens_ = 0;
  Clock::time_point lastRefill_{};
};

class HttpSession final : public Connection, public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(Impl& server, tcp::socket socket) : server_(server), stream_(std::move(socket)) {}

  void start() { read(); }

  void kill() override {
    beast::error_code ec;
    stream_.socket().close(ec);
  }

 private:
  void read() {
    parser_.emplace();
    parser_->header_limit(8 * 1024);
    parser_->body_limit(1024);
    stream_.expires_after(std::chrono::seconds(30));
    http::async_read(stream_, buffer_, *parser_,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) { self->onRead(ec); });
  }

  void respond(http::status status, std::string body, const char* type, bool keepAlive) {
    auto res = std::make_shared<http::response<http::string_body>>(status, 11);
    res->set(http::field::server, "voxbench explore");
    res->set(http::field::content_type, type);
    res->set(http::field::cache_control, "no-store");
    res->set("X-Content-Type-Options", "nosniff");
    res->set("Referrer-Policy", "no-referrer");
    res->set("Content-Security-Policy",
             "default-src 'none'; script-src 'self'; style-src 'unsafe-inline'; img-src 'self' blob:; "
             "connect-src 'self'");
    res->keep_alive(keepAlive);
    res->body() = std::move(body);
    res->prepare_payload();
    http::async_write(stream_, *res, [self = shared_from_this(), res](beast::error_code ec, std::size_t) {
      if (ec || !res->keep_alive()) return self->finish(true);
      self->read();
    });
  }

  void onRead(beast::error_code ec) {
    if (ec) return finish(true);  // closed, timed out, or not HTTP: drop the connection
    http::request<http::string_body> req = parser_->release();
    const std::string target(req.target());
    const bool keep = req.keep_alive();
    if (req.method() != http::verb::get) {
      return respond(http::status::method_not_allowed, "only GET\n", "text/plain", false);
    }
    if (!server_.options.token.empty() && !sameSecret(queryValue(target, "token"), server_.options.token)) {
      return respond(http::status::forbidden,
                     "missing or wrong token: open the URL that voxbench explore printed\n", "text/plain",
                     false);
    }
    const std::string_view path = pathOf(target);
    if (path == "/ws") {
      if (!websocket::is_upgrade(req)) {
        return respond(http::status::bad_request, "a WebSocket upgrade is expected here\n", "text/plain",
                       false);
      }
      const std::string origin(req[http::field::origin]);
      const std::string host(req[http::field::host]);
      if (!origin.empty() && origin != "http://" + host) {
        return respond(http::status::forbidden, "WebSocket from a foreign origin refused\n", "text/plain",
                       false);
      }
      stream_.expires_never();
      auto ws = std::make_shared<WsSession>(server_, stream_.release_socket());
      server_.connections.insert(ws);
      ws->start(std::move(req), server_.openTabs >= server_.options.maxTabs);
      return finish(false);
    }
    if (path == "/" || path == "/index.html") {
      std::string page = assets::kIndexHtml;
      const std::size_t at = page.find("%TOKEN%");
      if (at != std::string::npos) page.replace(at, 7, server_.options.token);  // hex digits: no escaping
      return respond(http::status::ok, std::move(page), "text/html; charset=utf-8", keep);
    }
    if (path == "/explore.js") {
      return respond(http::status::ok, assets::kExploreJs, "text/javascript; charset=utf-8", keep);
    }
    return respond(http::status::not_found, "not found\n", "text/plain", keep);
  }

  void finish(bool closeSocket) {
    if (closeSocket) {
      beast::error_code ec;
      stream_.socket().shutdown(tcp::socket::shutdown_both, ec);
      stream_.socket().close(ec);
    }
    server_.connections.erase(shared_from_this());
  }

  Impl& server_;
  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
};

}  // namespace

void Server::Impl::accept() {
  acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (stopping) return;
    if (!ec) {
      auto s = std::make_shared<HttpSession>(*this, std::move(socket));
      connections.insert(s);
      s->start();
    }
    accept();
  });
}

void Server::Impl::shutdown() {
  if (stopping) return;
  stopping = true;
  beast::error_code ec;
  acceptor.close(ec);
  signals.cancel(ec);
  loop->stop();
  for (const auto& c : std::set<std::shared_ptr<Connection>>(connections)) c->kill();
}

std::string makeToken() {
  std::random_device rd;
  std::string out;
  static constexpr char kHex[] = "0123456789abcdef";
  for (int i = 0; i < 8; ++i) {
    const unsigned v = rd();
    for (int k = 0; k < 4; ++k) out += kHex[(v >> (4 * k)) & 0xf];
  }
  return out;
}

core::Result<std::unique_ptr<Server>> Server::create(const ServerOptions& options, Dataset dataset,
                                                     const octomap::OcTree& tree) {
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  beast::error_code ec;
  const auto address = net::ip::make_address(options.bind, ec);
  if (ec) return core::Error{"--bind " + options.bind + " is not an IP address"};
  const tcp::endpoint endpoint(address, static_cast<unsigned short>(options.port));
  impl->acceptor.open(endpoint.protocol(), ec);
  if (!ec) impl->acceptor.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) impl->acceptor.bind(endpoint, ec);
  if (!ec) impl->acceptor.listen(net::socket_base::max_listen_connections, ec);
  if (ec) {
    return core::Error{
        "cannot listen on " + options.bind + ":" + std::to_string(options.port) + ": " + ec.message() +
        (ec == net::error::address_in_use ? " (another program uses the port: choose one with --port)" : "")};
  }
  impl->boundPort = impl->acceptor.local_endpoint().port();
  auto loop = detail::FrameLoop::start(options, std::move(dataset), tree);
  if (!loop) return core::Error{"cannot make the explorer's GL context: " + loop.error().message};
  impl->loop = std::move(loop.value());
  return std::unique_ptr<Server>(new Server(std::move(impl)));
}

Server::Server(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Server::~Server() {
  impl_->loop.reset();
}

int Server::port() const noexcept {
  return impl_->boundPort;
}

std::string Server::url() const {
  const std::string host = impl_->options.bind == "0.0.0.0" ? "127.0.0.1" : impl_->options.bind;
  std::string url = "http://" + host + ":" + std::to_string(impl_->boundPort) + "/";
  if (!impl_->options.token.empty()) url += "?token=" + impl_->options.token;
  return url;
}

std::string Server::glDescription() const {
  return impl_->loop->glDescription();
}

void Server::run() {
  Impl& i = *impl_;
  if (i.options.handleSignals) {
    i.signals.add(SIGINT);
    i.signals.add(SIGTERM);
    i.signals.async_wait([&i](beast::error_code ec, int) {
      if (!ec) i.shutdown();
    });
  }
  i.accept();
  i.ioc.run();
}

void Server::stop() {
  Impl* i = impl_.get();
  net::post(i->ioc, [i] { i->shutdown(); });
}

}  // namespace voxbench::explore
