// What the web server's tests share: deadlines, waiting on a condition, one asynchronous operation run to
// its end, and a WebSocket client on a real socket. Every client operation has a deadline (its stream's
// timeout).
#pragma once

#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <fstream>
#include <functional>
#include <optional>
#include <string>
#include <thread>

namespace pursuit::view::test {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = net::ip::tcp;
using namespace std::chrono_literals;

inline constexpr auto kDeadline = 10s;
inline bool waitFor(const std::function<bool()>& condition, std::chrono::milliseconds limit = kDeadline) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (!condition()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(1ms);
  }
  return true;
}

// Starts an operation on `io` with a handler that records its error, and runs `io` until it completes
// (the stream's expiry bounds it).
template <class Initiate>
beast::error_code await(net::io_context& io, Initiate&& initiate) {
  beast::error_code result = net::error::would_block;
  initiate([&result](beast::error_code error, auto&&...) { result = error; });
  io.restart();
  io.run();
  return result;
}

inline beast::error_code connect(net::io_context& io, beast::tcp_stream& stream, std::uint16_t port) {
  stream.expires_after(kDeadline);
  const tcp::endpoint at(net::ip::make_address("127.0.0.1"), port);
  return await(io, [&](auto handler) { stream.async_connect(at, std::move(handler)); });
}

class WsClient {
 public:
  explicit WsClient(std::uint16_t port, std::string target = "/ws", std::string subprotocols = "") {
    EXPECT_FALSE(connect(io_, beast::get_lowest_layer(ws_), port));
    if (!subprotocols.empty())
      ws_.set_option(websocket::stream_base::decorator([subprotocols](websocket::request_type& request) {
        request.set(http::field::sec_websocket_protocol, subprotocols);
      }));
    beast::get_lowest_layer(ws_).expires_after(kDeadline);
    EXPECT_FALSE(await(io_, [&](auto handler) {
      ws_.async_handshake(handshake_, "127.0.0.1", target, std::move(handler));
    }));
  }

  // The next message, or nothing when the connection ends (error() says how) or the deadline passes.
  std::optional<std::string> read() {
    buffer_.clear();
    beast::get_lowest_layer(ws_).expires_after(kDeadline);
    error_ = await(io_, [&](auto handler) { ws_.async_read(buffer_, std::move(handler)); });
    if (error_) return std::nullopt;
    return beast::buffers_to_string(buffer_.data());
  }

  beast::error_code write(const std::string& text, bool binary = false) {
    ws_.binary(binary);
    beast::get_lowest_layer(ws_).expires_after(kDeadline);
    return await(io_, [&](auto handler) { ws_.async_write(net::buffer(text), std::move(handler)); });
  }

  bool gotBinary() const { return ws_.got_binary(); }  // the message read last was binary
  const websocket::response_type& handshake() const { return handshake_; }
  beast::error_code error() const { return error_; }
  websocket::close_reason reason() const { return ws_.reason(); }
  tcp::socket& socket() { return beast::get_lowest_layer(ws_).socket(); }

 private:
  net::io_context io_;
  websocket::stream<beast::tcp_stream> ws_{io_};
  websocket::response_type handshake_;
  beast::flat_buffer buffer_;
  beast::error_code error_;
};

inline long peakResidentKiB() {  // VmHWM, the peak resident set since clear_refs was last written 5
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::stol(line.substr(6));
  return 0;
}

// AddressSanitizer keeps freed memory in quarantine (256 MiB by default): there the peak measures that.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kFreedMemoryIsReused = false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kFreedMemoryIsReused = false;
#else
constexpr bool kFreedMemoryIsReused = true;
#endif
#else
constexpr bool kFreedMemoryIsReused = true;
#endif

}  // namespace pursuit::view::test
