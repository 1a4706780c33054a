// What the web server's files share (internal to pursuit::view): the state every session reaches (Core),
// the base of a session (so the server can close every socket when it stops), the narrow faces a WebSocket
// shows to the publisher (Subscriber for the page's, FoxgloveSink for a Foxglove client's), and the entry
// points of the HTTP and WebSocket sessions. Everything here runs on the server's one io thread, except
// Core's counters, which any thread may read, and its latched messages, guarded by their mutex.
#pragma once

#include <atomic>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http/string_body.hpp>
#include <boost/beast/websocket/stream_fwd.hpp>
#include <boost/system/error_code.hpp>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "pursuit/view/web_server.hpp"

namespace pursuit::view::web {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = net::ip::tcp;

using Frame = std::shared_ptr<const std::string>;  // one text message, shared by every connection's queue
using Request = http::request<http::string_body>;

// An open WebSocket as the publisher sees it. Neither call removes the subscriber from Core::subscribers
// before it returns (a failure shows in a completion handler), so the publisher may iterate the set.
class Subscriber {
 public:
  virtual void send(const Frame& frame) = 0;  // queue it, or resync when the queue is full
  virtual void resync() = 0;                  // drop what is queued; send a fresh snapshot next
 protected:
  ~Subscriber() = default;
};

// A channel message as the Foxglove sessions share it: the server numbers every message it is given
// (seq, from 1), so that a subscription that began with a latched message skips the older ones queued.
struct Stamped {
  std::uint16_t channel = 0;
  std::uint64_t log_time_ns = 0;
  std::uint64_t seq = 0;
  std::string data;
};
using Message = std::shared_ptr<const Stamped>;

// An open Foxglove connection as the publisher sees it (web_foxglove.cpp). Like Subscriber, neither call
// removes the sink from Core::foxglove before it returns.
class FoxgloveSink {
 public:
  virtual void deliver(const Message& message) = 0;  // to its subscription of that channel, if any
  virtual void lost(std::uint64_t count) = 0;        // the server dropped messages before they reached it
 protected:
  ~FoxgloveSink() = default;
};

class Session;

struct Core {
  Core(std::string page_text, WebServer::Hooks server_hooks)
      : page(std::move(page_text)), hooks(std::move(server_hooks)) {}

  std::string snapshot() const { return hooks.snapshot ? hooks.snapshot() : "{}"; }
  std::string stateJson() const { return hooks.state_json ? hooks.state_json() : "{}"; }

  const std::string page;
  const WebServer::Hooks hooks;
  std::atomic<std::size_t> connections{0};  // open WebSockets; written on the io thread, read anywhere
  std::atomic<std::uint64_t> resyncs{0};    // idem
  bool stopping = false;                    // the server is closing: no new session starts
  std::unordered_map<Session*, std::weak_ptr<Session>> sessions;  // every live session, to close them all
  std::unordered_set<Subscriber*> subscribers;                    // the open WebSockets

  // The Foxglove side: the open connections, and each channel's latest message (by channel id), which a
  // new subscription is sent first. The server writes `latched` from the feeding thread.
  std::atomic<std::size_t> foxglove_clients{0};  // written on the io thread, read anywhere
  std::unordered_set<FoxgloveSink*> foxglove;
  std::string session_id;  // set before the io thread starts: tells a client the server restarted
  std::mutex latched_mutex;
  std::vector<Message> latched;  // guarded by latched_mutex
  Message latchedOf(std::uint16_t channel) {
    std::lock_guard lock(latched_mutex);
    return channel < latched.size() ? latched[channel] : nullptr;
  }
};

// A connection's owner: kept alive by the handlers of its pending operations, listed in Core::sessions
// from start to destruction.
class Session : public std::enable_shared_from_this<Session> {
 public:
  explicit Session(Core& core) : core_(core) {}
  virtual ~Session() { core_.sessions.erase(this); }
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  virtual void close() = 0;  // closes the socket now; pending operations end with operation_aborted

 protected:
  void track() { core_.sessions[this] = weak_from_this(); }
  template <class Derived>
  std::shared_ptr<Derived> self(Derived*) {
    return std::static_pointer_cast<Derived>(shared_from_this());
  }
  Core& core_;
};

// Closes every session's socket (the server is stopping).
inline void closeAll(Core& core) {
  std::vector<std::shared_ptr<Session>> live;
  for (auto& [raw, weak] : core.sessions)
    if (auto session = weak.lock()) live.push_back(std::move(session));
  for (auto& session : live) session->close();
}

// A connection just accepted: serves HTTP requests on it until it closes or upgrades (web_http.cpp).
void serveHttp(Core& core, tcp::socket socket);

// An HTTP Upgrade request for a WebSocket (web_socket.cpp): answers it and, once open, sends the snapshot
// and then every frame published. The one place that decides the handshake's answer.
void acceptWebSocket(Core& core, beast::tcp_stream stream, Request request);

// The WebSocket options every session shares: the timeouts, the Server field, and the subprotocol chosen
// (none when empty) set in the handshake's response (web_socket.cpp).
void configureWebSocket(beast::websocket::stream<beast::tcp_stream>& ws, std::string subprotocol);

// A WebSocket whose request offered a Foxglove subprotocol (web_foxglove.cpp): answers it with
// `subprotocol`, then speaks the Foxglove WebSocket protocol.
void acceptFoxglove(Core& core, beast::websocket::stream<beast::tcp_stream> ws, Request request);

// Why `at` could not be listened on, in plain words (web_endpoint.cpp).
std::string describeListenError(const Endpoint& at, const boost::system::error_code& error);

}  // namespace pursuit::view::web
