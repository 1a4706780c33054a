// One WebSocket of the web server: the snapshot first, then every frame published, one write at a time
// from a queue bounded at WebServer::kQueueFrames. A frame that finds the queue full drops what is queued
// and the connection is sent a fresh snapshot instead (counted in Core::resyncs); frames that arrive while
// that snapshot is still to be taken are covered by it and dropped. A text message of at most
// kControlBytes goes to hooks.control; a longer one, or a binary one, closes the connection as a policy
// violation. The handshake's answer is decided here: a request that offers a Foxglove subprotocol is
// answered with it and served by web_foxglove.cpp instead.
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core/bind_handler.hpp>
#include <boost/beast/core/buffers_to_string.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <deque>
#include <optional>
#include <string_view>

#include "web_core.hpp"

namespace pursuit::view::web {

namespace {

using namespace std::chrono_literals;
namespace websocket = beast::websocket;

constexpr std::size_t kControlBytes = 4 * 1024;  // the longest message a page may send
constexpr auto kRefuseTimeout = 5s;              // for the closing handshake of a refused connection

// The handshake (and the closing handshake) must end within 10 s; a peer silent for 60 s is pinged at
// 30 s and dropped at 60 s, so one that vanished without a FIN does not hold its socket for ever.
websocket::stream_base::timeout timeouts() {
  websocket::stream_base::timeout timeout{};
  timeout.handshake_timeout = 10s;
  timeout.idle_timeout = 60s;
  timeout.keep_alive_pings = true;
  return timeout;
}

// The Foxglove subprotocols this server speaks: the SDK's name, and the one Lichtblick and older Foxglove
// releases know. The same protocol under both names.
constexpr std::string_view kFoxgloveSubprotocols[] = {"foxglove.sdk.v1", "foxglove.websocket.v1"};

// The first subprotocol the request offers (every Sec-WebSocket-Protocol field, comma-separated lists)
// that is one of kFoxgloveSubprotocols; nullopt when it offers none of them.
std::optional<std::string> foxgloveSubprotocol(const Request& request) {
  const auto trim = [](std::string_view text) {
    const auto first = text.find_first_not_of(" \t");
    if (first == std::string_view::npos) return std::string_view{};
    return text.substr(first, text.find_last_not_of(" \t") - first + 1);
  };
  for (auto it = request.find(http::field::sec_websocket_protocol);
       it != request.end() && it->name() == http::field::sec_websocket_protocol; ++it) {
    std::string_view list(it->value().data(), it->value().size());
    while (!list.empty()) {
      const auto comma = list.find(',');
      const std::string_view offered = trim(list.substr(0, comma));
      for (std::string_view known : kFoxgloveSubprotocols)
        if (offered == known) return std::string(known);
      list = comma == std::string_view::npos ? std::string_view{} : list.substr(comma + 1);
    }
  }
  return std::nullopt;
}

class WebSocketSession final : public Session, public Subscriber {
 public:
  WebSocketSession(Core& core, websocket::stream<beast::tcp_stream> ws)
      : Session(core), ws_(std::move(ws)), refuse_deadline_(ws_.get_executor()) {}
  ~WebSocketSession() override { unsubscribe(); }

  void accept(Request request);
  void send(const Frame& frame) override;
  void resync() override;
  void close() override;

 private:
  void onAccept(beast::error_code error);
  void read();
  void onRead(beast::error_code error, std::size_t);
  void writeNext();
  void onWrite(const Frame&, beast::error_code error, std::size_t);
  void refuse();  // closes with the policy-violation code
  void unsubscribe();

  websocket::stream<beast::tcp_stream> ws_;
  net::steady_timer refuse_deadline_;
  Request request_;  // the Upgrade request, until the handshake ends
  beast::flat_buffer message_;
  std::deque<Frame> queue_;
  bool snapshot_due_ = false;  // the next write is a fresh snapshot
  bool writing_ = false;
  bool subscribed_ = false;  // in Core::subscribers, counted in Core::connections
  bool closing_ = false;     // no more writes or reads
};

// The handshake's answer for the page: no subprotocol (acceptWebSocket chose none).
void WebSocketSession::accept(Request request) {
  track();
  ws_.read_message_max(0);  // no limit of Beast's own: read() closes past kControlBytes itself
  ws_.auto_fragment(false);
  ws_.text(true);
  request_ = std::move(request);
  ws_.async_accept(request_, beast::bind_front_handler(&WebSocketSession::onAccept, self(this)));
}

void WebSocketSession::onAccept(beast::error_code error) {
  request_ = {};
  if (error || core_.stopping) return close();
  subscribed_ = true;
  core_.subscribers.insert(this);
  ++core_.connections;
  snapshot_due_ = true;
  writeNext();
  read();
}

void WebSocketSession::send(const Frame& frame) {
  if (closing_ || snapshot_due_) return;
  if (queue_.size() >= WebServer::kQueueFrames) return resync();
  queue_.push_back(frame);
  writeNext();
}

void WebSocketSession::resync() {
  if (closing_) return;
  queue_.clear();
  if (!snapshot_due_) {
    snapshot_due_ = true;
    ++core_.resyncs;
  }
  writeNext();
}

void WebSocketSession::writeNext() {
  if (closing_ || writing_) return;
  Frame frame;
  if (snapshot_due_) {
    snapshot_due_ = false;
    frame = std::make_shared<const std::string>(core_.snapshot());
  } else if (!queue_.empty()) {
    frame = std::move(queue_.front());
    queue_.pop_front();
  } else {
    return;
  }
  writing_ = true;
  ws_.async_write(net::buffer(*frame),
                  beast::bind_front_handler(&WebSocketSession::onWrite, self(this), frame));
}

void WebSocketSession::onWrite(const Frame&, beast::error_code error, std::size_t) {
  writing_ = false;
  if (error) return close();
  writeNext();
}

void WebSocketSession::read() {
  ws_.async_read_some(message_, kControlBytes,
                      beast::bind_front_handler(&WebSocketSession::onRead, self(this)));
}

void WebSocketSession::onRead(beast::error_code error, std::size_t) {
  if (error || closing_) return close();  // includes a close from the peer, answered by Beast
  if (ws_.got_binary() || message_.size() > kControlBytes) return refuse();
  if (ws_.is_message_done()) {
    const std::string text = beast::buffers_to_string(message_.data());
    message_.consume(message_.size());
    if (core_.hooks.control) core_.hooks.control(text);
  }
  read();
}

// Beast waits for a write in progress, sends the close frame and waits for the peer's, then closes the
// socket; a peer that reads nothing holds that up, so the socket is closed after kRefuseTimeout regardless.
void WebSocketSession::refuse() {
  unsubscribe();
  closing_ = true;
  queue_.clear();
  ws_.async_close(websocket::close_code::policy_error,
                  [self = self(this)](beast::error_code) { self->close(); });
  refuse_deadline_.expires_after(kRefuseTimeout);
  refuse_deadline_.async_wait([self = self(this)](beast::error_code error) {
    if (error != net::error::operation_aborted) self->close();
  });
}

void WebSocketSession::close() {
  unsubscribe();
  closing_ = true;
  queue_.clear();
  refuse_deadline_.cancel();
  beast::get_lowest_layer(ws_).close();
}

void WebSocketSession::unsubscribe() {
  if (!subscribed_) return;
  subscribed_ = false;
  core_.subscribers.erase(this);
  --core_.connections;
}

}  // namespace

void configureWebSocket(websocket::stream<beast::tcp_stream>& ws, std::string subprotocol) {
  ws.set_option(timeouts());
  ws.set_option(websocket::stream_base::decorator(
      [subprotocol = std::move(subprotocol)](websocket::response_type& response) {
        response.set(http::field::server, "pursuit");
        if (!subprotocol.empty()) response.set(http::field::sec_websocket_protocol, subprotocol);
      }));
}

void acceptWebSocket(Core& core, beast::tcp_stream stream, Request request) {
  websocket::stream<beast::tcp_stream> ws(std::move(stream));
  if (auto subprotocol = foxgloveSubprotocol(request)) {
    configureWebSocket(ws, std::move(*subprotocol));
    return acceptFoxglove(core, std::move(ws), std::move(request));
  }
  configureWebSocket(ws, {});
  std::make_shared<WebSocketSession>(core, std::move(ws))->accept(std::move(request));
}

}  // namespace pursuit::view::web
