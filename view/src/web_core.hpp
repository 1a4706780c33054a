// What the web server's files share (internal to pursuit::view): the state every session reaches (Core),
// the base of a session (so the server can close every socket when it stops), the narrow face a WebSocket
// shows to the publisher (Subscriber), and the entry points of the HTTP and WebSocket sessions. Everything
// here runs on the server's one io thread, except Core's two counters, which any thread may read.
#pragma once

#include <atomic>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http/string_body.hpp>
#include <boost/system/error_code.hpp>
#include <cstdint>
#include <memory>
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

// Why `at` could not be listened on, in plain words (web_endpoint.cpp).
std::string describeListenError(const Endpoint& at, const boost::system::error_code& error);

}  // namespace pursuit::view::web
