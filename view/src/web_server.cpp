// The web server itself: the listening socket, the io thread that runs every session, and the inbox through
// which publish() hands frames from any thread to that thread without blocking. The inbox is drained one
// frame per turn of the io loop, so the writes a frame starts finish before the next frame is queued behind
// them: only a connection that really falls behind fills its queue. The inbox is bounded too (kInboxFrames):
// if the io thread itself falls that far behind, what it holds is dropped and every connection is resynced.
// The Foxglove messages take the same way through an inbox of their own (kInboxMessages, whose overflow is
// told to every Foxglove connection as messages lost); each channel's latest is latched on the feeding
// thread, so that a subscription begins with it even when nobody was connected to be sent it.
#include "pursuit/view/web_server.hpp"

#include <sys/socket.h>
#include <unistd.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <chrono>
#include <cstdio>
#include <deque>
#include <exception>
#include <future>
#include <mutex>
#include <thread>

#include "web_core.hpp"

namespace pursuit::view {

namespace web {
namespace {

using namespace std::chrono_literals;

constexpr std::size_t kInboxFrames = 4 * WebServer::kQueueFrames;
constexpr std::size_t kInboxMessages = 64 * WebServer::kQueueFrames;
constexpr std::size_t kInboxBytes = 64 * 1024 * 1024;  // of the messages' data
constexpr auto kAcceptRetry = 100ms;                   // after a failed accept (out of descriptors, say)
constexpr auto kStopGrace = 1s;  // for the sessions to end once closed; then the io loop is stopped

class Server final : public WebServer {
 public:
  Server(std::string page, Hooks hooks) : core_(std::move(page), std::move(hooks)) {
    core_.session_id = std::to_string(nowNs()) + "-" + std::to_string(::getpid());
    core_.latched.resize(channels().size() + 1);
  }
  ~Server() override;

  Status listen(const Endpoint& at);
  Status adopt(int fd);
  void run();

  Endpoint bound() const override { return bound_; }
  void publish(std::string frame) override;
  std::size_t connections() const override { return core_.connections.load(); }
  std::uint64_t resyncs() const override { return core_.resyncs.load(); }
  void publishMessage(const ChannelMessage& message) override;
  std::size_t foxgloveClients() const override { return core_.foxglove_clients.load(); }

 private:
  void accept();
  void onAccept(beast::error_code error, tcp::socket socket);
  void drainOne();
  void drainMessage();
  void shutdown();

  Core core_;  // outlives the io context, whose destruction may end sessions
  net::io_context io_{1};
  tcp::acceptor acceptor_{io_};
  net::steady_timer accept_retry_{io_};
  net::executor_work_guard<net::io_context::executor_type> work_{io_.get_executor()};
  Endpoint bound_;  // set before the io thread starts, constant after

  std::mutex inbox_mutex_;
  std::deque<Frame> inbox_;        // guarded by inbox_mutex_
  bool drain_posted_ = false;      // guarded by inbox_mutex_: a drainOne() is queued on the io thread
  bool inbox_overflowed_ = false;  // guarded by inbox_mutex_: frames were dropped; resync everyone

  // The Foxglove inbox, guarded by core_.latched_mutex (with the latched messages it numbers).
  std::deque<Message> messages_;
  std::size_t messages_bytes_ = 0;
  std::uint64_t next_seq_ = 0;
  bool message_drain_posted_ = false;
  std::uint64_t messages_lost_ = 0;  // dropped since the last drain: told to every Foxglove connection

  std::thread thread_;
  std::future<void> stopped_;  // ready when the io loop has returned
};

Server::~Server() {
  if (!thread_.joinable()) return;
  net::post(io_, [this] { shutdown(); });
  if (stopped_.wait_for(kStopGrace) != std::future_status::ready) io_.stop();
  thread_.join();
}

// Runs on the io thread: no new connection, every socket closed; the loop returns once their handlers
// have run (each ends with operation_aborted and starts nothing).
void Server::shutdown() {
  core_.stopping = true;
  beast::error_code ignored;
  acceptor_.close(ignored);
  accept_retry_.cancel();
  closeAll(core_);
  work_.reset();
}

// The listening socket the process inherited as descriptor `fd` (socket activation), taken over.
Status Server::adopt(int fd) {
  const std::string named = "--serve fd:" + std::to_string(fd);
  int listening = 0;
  socklen_t size = sizeof listening;
  sockaddr_storage address{};
  socklen_t address_size = sizeof address;
  if (::getsockopt(fd, SOL_SOCKET, SO_ACCEPTCONN, &listening, &size) != 0 || listening == 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &address_size) != 0 ||
      (address.ss_family != AF_INET && address.ss_family != AF_INET6))
    return Error{named + ": descriptor " + std::to_string(fd) +
                 " is not a listening TCP socket (the process that starts the view must pass one)"};
  beast::error_code error;
  acceptor_.assign(address.ss_family == AF_INET ? tcp::v4() : tcp::v6(), fd, error);
  const tcp::endpoint local = error ? tcp::endpoint{} : acceptor_.local_endpoint(error);
  if (error) return Error{named + ": " + error.message()};
  bound_ = Endpoint{local.address().to_string(), local.port()};
  accept();
  return {};
}

Status Server::listen(const Endpoint& at) {
  if (at.fd >= 0) return adopt(at.fd);
  beast::error_code error;
  const auto address = net::ip::make_address(at.host == "localhost" ? "127.0.0.1" : at.host, error);
  if (error) return Error{"'" + at.host + "' is not an IPv4 or IPv6 address"};
  const tcp::endpoint endpoint(address, at.port);
  const Endpoint shown{address.to_string(), at.port};
  acceptor_.open(endpoint.protocol(), error);
  if (!error) acceptor_.set_option(net::socket_base::reuse_address(true), error);
  if (!error) acceptor_.bind(endpoint, error);
  if (!error) acceptor_.listen(net::socket_base::max_listen_connections, error);
  if (error) return Error{describeListenError(shown, error)};
  bound_ = Endpoint{shown.host, acceptor_.local_endpoint(error).port()};
  accept();
  return {};
}

// The io thread. A hook that throws loses the handler it ran in (and that connection), not the server.
void Server::run() {
  std::promise<void> stopped;
  stopped_ = stopped.get_future();
  thread_ = std::thread([this, stopped = std::move(stopped)]() mutable {
    for (;;) {
      try {
        io_.run();
        break;
      } catch (const std::exception& e) {
        std::fprintf(stderr, "pursuit: web server: %s\n", e.what());
      }
    }
    stopped.set_value();
  });
}

void Server::accept() {
  acceptor_.async_accept(
      io_, [this](beast::error_code error, tcp::socket socket) { onAccept(error, std::move(socket)); });
}

void Server::onAccept(beast::error_code error, tcp::socket socket) {
  if (core_.stopping || error == net::error::operation_aborted) return;
  if (error) {
    accept_retry_.expires_after(kAcceptRetry);
    accept_retry_.async_wait([this](beast::error_code wait_error) {
      if (!wait_error && !core_.stopping) accept();
    });
    return;
  }
  serveHttp(core_, std::move(socket));
  accept();
}

void Server::publish(std::string text) {
  auto frame = std::make_shared<const std::string>(std::move(text));
  bool post = false;
  {
    std::lock_guard lock(inbox_mutex_);
    if (inbox_.size() >= kInboxFrames) {
      inbox_.clear();
      inbox_overflowed_ = true;
    } else {
      inbox_.push_back(std::move(frame));
    }
    post = !std::exchange(drain_posted_, true);
  }
  if (post) net::post(io_, [this] { drainOne(); });
}

void Server::drainOne() {
  Frame frame;
  bool overflowed = false;
  bool more = false;
  {
    std::lock_guard lock(inbox_mutex_);
    overflowed = std::exchange(inbox_overflowed_, false);
    if (!inbox_.empty()) {
      frame = std::move(inbox_.front());
      inbox_.pop_front();
    }
    more = drain_posted_ = !inbox_.empty();
  }
  if (overflowed)
    for (auto* subscriber : core_.subscribers) subscriber->resync();
  if (frame)
    for (auto* subscriber : core_.subscribers) subscriber->send(frame);
  if (more) net::post(io_, [this] { drainOne(); });
}

// On the feeding thread: latched, and queued for the io thread only when a Foxglove client is open (one
// that connects later begins with the latched message).
void Server::publishMessage(const ChannelMessage& message) {
  if (message.channel >= core_.latched.size()) return;
  auto stamped = std::make_shared<Stamped>();
  stamped->channel = message.channel;
  stamped->log_time_ns = message.log_time_ns;
  stamped->data = message.data;
  bool post = false;
  {
    std::lock_guard lock(core_.latched_mutex);
    stamped->seq = ++next_seq_;
    core_.latched[message.channel] = stamped;
    if (core_.foxglove_clients.load() == 0) return;
    if (messages_.size() >= kInboxMessages || messages_bytes_ + stamped->data.size() > kInboxBytes) {
      messages_lost_ += messages_.size();
      messages_.clear();
      messages_bytes_ = 0;
    }
    messages_bytes_ += stamped->data.size();
    messages_.push_back(std::move(stamped));
    post = !std::exchange(message_drain_posted_, true);
  }
  if (post) net::post(io_, [this] { drainMessage(); });
}

void Server::drainMessage() {
  Message message;
  std::uint64_t lost = 0;
  bool more = false;
  {
    std::lock_guard lock(core_.latched_mutex);
    lost = std::exchange(messages_lost_, 0);
    if (!messages_.empty()) {
      message = std::move(messages_.front());
      messages_.pop_front();
      messages_bytes_ -= message->data.size();
    }
    more = message_drain_posted_ = !messages_.empty();
  }
  if (lost > 0)
    for (auto* sink : core_.foxglove) sink->lost(lost);
  if (message)
    for (auto* sink : core_.foxglove) sink->deliver(message);
  if (more) net::post(io_, [this] { drainMessage(); });
}

}  // namespace
}  // namespace web

Result<std::unique_ptr<WebServer>> WebServer::start(const Endpoint& at, std::string_view page, Hooks hooks) {
  auto server = std::make_unique<web::Server>(std::string(page), std::move(hooks));
  if (auto listening = server->listen(at); !listening) return listening.error();
  server->run();
  return std::unique_ptr<WebServer>(std::move(server));
}

}  // namespace pursuit::view
