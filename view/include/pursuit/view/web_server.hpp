// The view's HTTP and WebSocket server (Boost.Beast over Asio, on a thread of its own): GET / is the page
// (page.hpp), GET /state.json the latest state, /ws a WebSocket that gets a snapshot, then every frame
// published. publish() never blocks: each connection has a bounded queue, and one that falls kQueueFrames
// behind drops what it has not sent and is sent a fresh snapshot instead, so a slow browser loses frames,
// never memory, and never the picture. Thread-safe.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "pursuit/core/result.hpp"
#include "pursuit/view/channels.hpp"

namespace pursuit::view {

struct Endpoint {
  std::string host = "127.0.0.1";
  std::uint16_t port = 0;
  int fd = -1;  // "fd:N": a listening TCP socket inherited as file descriptor N (socket activation)
  std::string text() const;  // "127.0.0.1:8080"; an IPv6 host in brackets; "fd:3" before it is served
};
// "[HOST:]PORT" (HOST an IPv4 or IPv6 address, or "localhost"; IPv6 in brackets: "[::1]:8080"); the
// error names what is wrong with the text. Port 0 asks the system for a free one. Or "fd:N" (N from 0 to
// 1023): serve on the listening socket inherited as descriptor N, bound by whoever started the process.
Result<Endpoint> parseEndpoint(std::string_view text);

class WebServer {
 public:
  static constexpr std::size_t kQueueFrames = 64;

  // Called on the server's thread; they must lock what they read.
  struct Hooks {
    std::function<std::string()> snapshot;            // a connection's first frame
    std::function<std::string()> state_json;          // GET /state.json
    std::function<void(const std::string&)> control;  // a text message from a page; may be empty
  };

  // Binds and listens before it returns: the error names the address and why (in use, not permitted, not
  // an address of this machine). Serves until destroyed.
  static Result<std::unique_ptr<WebServer>> start(const Endpoint& at, std::string_view page, Hooks hooks);
  virtual ~WebServer() = default;

  virtual Endpoint bound() const = 0;           // the address and the port actually bound
  virtual void publish(std::string frame) = 0;  // to every open WebSocket
  virtual std::size_t connections() const = 0;  // open WebSockets
  virtual std::uint64_t resyncs() const = 0;    // snapshots sent to connections that fell behind
  // The Foxglove WebSocket protocol (a client that offers foxglove.websocket.v1 or foxglove.sdk.v1): the
  // message to every such client subscribed to its channel. Never blocks.
  virtual void publishMessage(const ChannelMessage& message) = 0;
  virtual std::size_t foxgloveClients() const = 0;  // open Foxglove connections
};

}  // namespace pursuit::view
