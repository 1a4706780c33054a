// The HTTP side of the web server: GET / (the page), GET /state.json, an Upgrade to a WebSocket on /ws or
// /, 404 and 405 for the rest, keep-alive. A request is read with limits (its header and its body), so a
// huge or garbage request costs a bounded buffer and is answered 400; an idle connection is closed.
#include <boost/beast/core/bind_handler.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/http/error.hpp>
#include <boost/beast/http/read.hpp>
#include <boost/beast/http/write.hpp>
#include <boost/beast/websocket/rfc6455.hpp>
#include <chrono>
#include <optional>

#include "web_core.hpp"

namespace pursuit::view::web {

namespace {

using namespace std::chrono_literals;
using Response = http::response<http::string_body>;

constexpr std::size_t kHeaderBytes = 8 * 1024;  // a browser's request is well under 2 KiB
constexpr std::size_t kBodyBytes = 4 * 1024;    // GET has no body; the limit bounds what one costs
constexpr std::size_t kBufferBytes = kHeaderBytes + kBodyBytes;
constexpr auto kRequestTimeout = 30s;  // to receive a request, or to send a response
constexpr auto kLingerTimeout = 5s;    // after the last response: the peer's remaining bytes are read away

Response reply(unsigned version, bool keep_alive, http::status status, std::string_view type,
               std::string body) {
  Response response{status, version};
  response.set(http::field::server, "pursuit");
  response.set(http::field::content_type, beast::string_view(type.data(), type.size()));
  response.set(http::field::cache_control, "no-store");
  response.keep_alive(keep_alive);
  response.body() = std::move(body);
  response.prepare_payload();
  return response;
}

std::string_view pathOf(const Request& request) {
  const std::string_view target(request.target().data(), request.target().size());
  return target.substr(0, target.find('?'));
}

Response route(const Core& core, const Request& request) {
  const auto path = pathOf(request);
  const auto answer = [&](http::status status, std::string_view type, std::string body) {
    return reply(request.version(), request.keep_alive(), status, type, std::move(body));
  };
  if (path != "/" && path != "/state.json")
    return answer(http::status::not_found, "text/plain", "not found\n");
  if (request.method() != http::verb::get) {
    auto response = answer(http::status::method_not_allowed, "text/plain", "only GET is served\n");
    response.set(http::field::allow, "GET");
    return response;
  }
  if (path == "/") return answer(http::status::ok, "text/html; charset=utf-8", core.page);
  return answer(http::status::ok, "application/json", core.stateJson());
}

bool isWebSocketPath(std::string_view path) { return path == "/ws" || path == "/"; }

// A request that could not be parsed (as opposed to a connection that failed or timed out).
bool isMalformed(const beast::error_code& error) {
  return error.category() == http::make_error_code(http::error::bad_target).category() &&
         error != http::error::end_of_stream && error != http::error::partial_message;
}

class HttpSession final : public Session {
 public:
  HttpSession(Core& core, tcp::socket socket) : Session(core), stream_(std::move(socket)) {}

  void start() {
    track();
    read();
  }

  void close() override {
    if (!upgraded_) stream_.close();
  }

 private:
  void read() {
    parser_.emplace();
    parser_->header_limit(kHeaderBytes);
    parser_->body_limit(kBodyBytes);
    stream_.expires_after(kRequestTimeout);
    http::async_read(stream_, buffer_, *parser_, beast::bind_front_handler(&HttpSession::onRead, self(this)));
  }

  void onRead(beast::error_code error, std::size_t) {
    if (error == http::error::end_of_stream) return finish();
    if (isMalformed(error))
      return send(reply(11, false, http::status::bad_request, "text/plain", "bad request\n"));
    if (error || core_.stopping) return stream_.close();
    Request request = parser_->release();
    if (beast::websocket::is_upgrade(request) && isWebSocketPath(pathOf(request))) {
      upgraded_ = true;
      stream_.expires_never();
      return acceptWebSocket(core_, std::move(stream_), std::move(request));
    }
    send(route(core_, request));
  }

  void send(Response response) {
    response_ = std::move(response);
    stream_.expires_after(kRequestTimeout);
    http::async_write(stream_, response_, beast::bind_front_handler(&HttpSession::onWrite, self(this)));
  }

  void onWrite(beast::error_code error, std::size_t) {
    if (error || core_.stopping) return stream_.close();
    if (response_.need_eof()) return finish();
    read();
  }

  // No more requests: sends FIN, then reads until the peer closes (or the linger times out), so that
  // bytes the peer sent after its last request do not turn the close into a reset that loses the answer.
  void finish() {
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    linger();
  }

  void linger() {
    stream_.expires_after(kLingerTimeout);
    stream_.async_read_some(net::buffer(discard_), [self = self(this)](beast::error_code error, std::size_t) {
      if (error || self->core_.stopping) return self->stream_.close();
      self->linger();
    });
  }

  beast::tcp_stream stream_;
  beast::flat_buffer buffer_{kBufferBytes};
  std::optional<http::request_parser<http::string_body>> parser_;
  Response response_;
  char discard_[512];
  bool upgraded_ = false;  // stream_ was handed to a WebSocket session
};

}  // namespace

void serveHttp(Core& core, tcp::socket socket) {
  beast::error_code ignored;
  socket.set_option(tcp::no_delay(true), ignored);
  std::make_shared<HttpSession>(core, std::move(socket))->start();
}

}  // namespace pursuit::view::web
