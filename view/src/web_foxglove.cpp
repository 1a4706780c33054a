// One Foxglove WebSocket of the web server (a request that offered foxglove.sdk.v1 or
// foxglove.websocket.v1): serverInfo and advertise first, then the client's subscriptions, each begun with
// its channel's latest message (latched: a client that comes late still gets the map) and continued with
// every newer one as a binary Message Data frame. One write at a time, from a queue bounded in messages and
// bytes: a client that does not read loses its oldest messages (counted; told once in a status warning),
// never the server's memory. Wrong speech is answered with a status error naming what was wrong, and the
// session goes on; a binary message (this server has no clientPublish capability) or an oversize one is
// answered so, then the connection is closed as a policy violation.
#include "web_foxglove.hpp"

#include <algorithm>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core/bind_handler.hpp>
#include <boost/beast/core/buffers_to_string.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <deque>
#include <optional>
#include <unordered_map>

#include "web_core.hpp"

namespace pursuit::view::web {

namespace {

using namespace std::chrono_literals;
namespace websocket = beast::websocket;

constexpr std::size_t kRequestBytes = 64 * 1024;                      // the longest client message read
constexpr std::size_t kQueueMessages = 16 * WebServer::kQueueFrames;  // data frames queued per connection
constexpr std::size_t kQueueBytes = 16 * 1024 * 1024;  // their bytes (one bigger message is queued alone)
constexpr std::size_t kQueueTexts = 32;                // the server's own texts queued, past the bound
constexpr auto kRefuseTimeout = 5s;                    // for the closing handshake of a refused client

// One frame to send: a Message Data frame of `message`, or the text `text`.
struct Outgoing {
  Message message;
  foxglove::DataHeader header{};
  std::string text;
};

class FoxgloveSession final : public Session, public FoxgloveSink {
 public:
  FoxgloveSession(Core& core, websocket::stream<beast::tcp_stream> ws)
      : Session(core),
        ws_(std::move(ws)),
        refuse_deadline_(ws_.get_executor()),
        by_channel_(channels().size() + 1) {}
  ~FoxgloveSession() override { leave(); }

  void accept(Request request);
  void deliver(const Message& message) override;
  void lost(std::uint64_t count) override;
  void close() override;

 private:
  struct Subscription {
    std::uint32_t id = 0;
    std::uint64_t after_seq = 0;  // the latched message it began with: older ones are not sent
  };

  void onAccept(beast::error_code error);
  void read();
  void onRead(beast::error_code error, std::size_t);
  void onText(std::string_view text);
  void subscribe(const foxglove::Subscribe& request);
  void unsubscribe(std::uint32_t id);
  void queueData(std::uint32_t subscription, const Message& message);
  void queueText(std::string text);
  void error(std::string_view what) { queueText(foxglove::status(foxglove::Level::kError, what)); }
  void dropped(std::uint64_t count);
  void writeNext();
  void onWrite(beast::error_code error, std::size_t);
  void refuse(std::string_view why);
  void leave();

  websocket::stream<beast::tcp_stream> ws_;
  net::steady_timer refuse_deadline_;
  Request request_;  // the Upgrade request, until the handshake ends
  beast::flat_buffer message_;
  std::deque<Outgoing> queue_;
  std::size_t queued_data_ = 0, queued_bytes_ = 0, queued_texts_ = 0;
  std::optional<Outgoing> writing_;                      // the frame being written: its buffers live here
  std::vector<std::optional<Subscription>> by_channel_;  // by channel id
  std::unordered_map<std::uint32_t, std::uint16_t> channel_of_;  // subscription id → channel id
  std::uint64_t dropped_ = 0;
  bool joined_ = false;       // in Core::foxglove, counted in Core::foxglove_clients
  bool closing_ = false;      // no more reads, nothing more queued
  bool close_after_ = false;  // refused: close once what is queued is written
};

void FoxgloveSession::accept(Request request) {
  track();
  ws_.read_message_max(0);  // no limit of Beast's own: onRead refuses past kRequestBytes itself
  ws_.auto_fragment(false);
  request_ = std::move(request);
  ws_.async_accept(request_, beast::bind_front_handler(&FoxgloveSession::onAccept, self(this)));
}

void FoxgloveSession::onAccept(beast::error_code error) {
  request_ = {};
  if (error || core_.stopping) return close();
  joined_ = true;
  core_.foxglove.insert(this);
  ++core_.foxglove_clients;
  queueText(foxglove::serverInfo(core_.session_id));
  queueText(foxglove::advertise());
  read();
}

void FoxgloveSession::read() {
  ws_.async_read_some(message_, kRequestBytes,
                      beast::bind_front_handler(&FoxgloveSession::onRead, self(this)));
}

void FoxgloveSession::onRead(beast::error_code error, std::size_t) {
  if (error) return close();  // includes a close from the peer, answered by Beast
  if (closing_) return;
  if (ws_.got_binary())
    return refuse("a binary message: this server has no clientPublish capability, clients publish nothing");
  if (message_.size() > kRequestBytes)
    return refuse("a message of more than " + std::to_string(kRequestBytes) + " bytes");
  if (ws_.is_message_done()) {
    const std::string text = beast::buffers_to_string(message_.data());
    message_.consume(message_.size());
    onText(text);
  }
  read();
}

void FoxgloveSession::onText(std::string_view text) {
  const foxglove::ClientText request = foxglove::parseClientText(text);
  for (const std::string& wrong : request.errors) error(wrong);
  for (const foxglove::Subscribe& s : request.subscribe) subscribe(s);
  for (std::uint32_t id : request.unsubscribe) unsubscribe(id);
}

void FoxgloveSession::subscribe(const foxglove::Subscribe& request) {
  const std::string id = std::to_string(request.id);
  if (channel_of_.count(request.id) != 0)
    return error("subscribe: subscription id " + id + " is already in use");
  if (request.channel > UINT16_MAX || findChannel(static_cast<std::uint16_t>(request.channel)) == nullptr)
    return error("subscribe: no channel " + std::to_string(request.channel) + " (the channels are 1 to " +
                 std::to_string(channels().size()) + ")");
  const auto channel = static_cast<std::uint16_t>(request.channel);
  if (const auto& held = by_channel_[channel])
    return error("subscribe: channel " + std::to_string(channel) + " is already subscribed as subscription " +
                 std::to_string(held->id));
  const Message latched = core_.latchedOf(channel);
  by_channel_[channel] = Subscription{request.id, latched ? latched->seq : 0};
  channel_of_[request.id] = channel;
  if (latched) queueData(request.id, latched);
}

void FoxgloveSession::unsubscribe(std::uint32_t id) {
  const auto it = channel_of_.find(id);
  if (it == channel_of_.end()) return error("unsubscribe: no subscription " + std::to_string(id));
  by_channel_[it->second].reset();
  channel_of_.erase(it);
}

void FoxgloveSession::deliver(const Message& message) {
  if (closing_ || message->channel >= by_channel_.size()) return;
  const auto& subscription = by_channel_[message->channel];
  if (subscription && message->seq > subscription->after_seq) queueData(subscription->id, message);
}

void FoxgloveSession::lost(std::uint64_t count) { dropped(count); }

// A full queue drops its oldest data frame for the new one: a client that falls behind still gets the
// latest of every channel it reads, the run's end included.
void FoxgloveSession::queueData(std::uint32_t subscription, const Message& message) {
  const std::size_t bytes = message->data.size();
  while (queued_data_ > 0 && (queued_data_ >= kQueueMessages || queued_bytes_ + bytes > kQueueBytes)) {
    const auto oldest =
        std::find_if(queue_.begin(), queue_.end(), [](const Outgoing& o) { return o.message; });
    queued_bytes_ -= oldest->message->data.size();
    --queued_data_;
    queue_.erase(oldest);
    dropped(1);
  }
  queue_.push_back({message, foxglove::dataHeader(subscription, message->log_time_ns), {}});
  ++queued_data_;
  queued_bytes_ += bytes;
  writeNext();
}

void FoxgloveSession::queueText(std::string text) {
  if (closing_ || queued_texts_ >= kQueueTexts) return;
  queue_.push_back({nullptr, {}, std::move(text)});
  ++queued_texts_;
  writeNext();
}

// The first loss is told in a status warning; later ones only counted.
void FoxgloveSession::dropped(std::uint64_t count) {
  if (closing_) return;
  if (dropped_ == 0)
    queueText(foxglove::status(foxglove::Level::kWarning,
                               "this client reads slower than the run: messages are dropped for it"));
  dropped_ += count;
}

void FoxgloveSession::writeNext() {
  if (writing_) return;
  if (queue_.empty()) {
    if (close_after_) {
      close_after_ = false;
      ws_.async_close(websocket::close_code::policy_error,
                      [self = self(this)](beast::error_code) { self->close(); });
    }
    return;
  }
  writing_ = std::move(queue_.front());
  queue_.pop_front();
  auto handler = beast::bind_front_handler(&FoxgloveSession::onWrite, self(this));
  if (!writing_->message) {
    --queued_texts_;
    ws_.text(true);
    return ws_.async_write(net::buffer(writing_->text), std::move(handler));
  }
  --queued_data_;
  queued_bytes_ -= writing_->message->data.size();
  ws_.binary(true);
  const std::array<net::const_buffer, 2> frame{net::buffer(writing_->header),
                                               net::buffer(writing_->message->data)};
  ws_.async_write(frame, std::move(handler));
}

void FoxgloveSession::onWrite(beast::error_code error, std::size_t) {
  writing_.reset();
  if (error) return close();
  writeNext();
}

// What is queued is dropped for the status error, then Beast sends the close frame once it is written; a
// peer that reads nothing holds that up, so the socket is closed after kRefuseTimeout regardless.
void FoxgloveSession::refuse(std::string_view why) {
  leave();
  queue_.clear();
  queued_data_ = queued_bytes_ = queued_texts_ = 0;
  error(why);
  closing_ = close_after_ = true;
  writeNext();
  refuse_deadline_.expires_after(kRefuseTimeout);
  refuse_deadline_.async_wait([self = self(this)](beast::error_code error) {
    if (error != net::error::operation_aborted) self->close();
  });
}

void FoxgloveSession::close() {
  leave();
  closing_ = true;
  close_after_ = false;
  queue_.clear();
  refuse_deadline_.cancel();
  beast::get_lowest_layer(ws_).close();
}

void FoxgloveSession::leave() {
  if (!joined_) return;
  joined_ = false;
  core_.foxglove.erase(this);
  --core_.foxglove_clients;
}

}  // namespace

void acceptFoxglove(Core& core, websocket::stream<beast::tcp_stream> ws, Request request) {
  std::make_shared<FoxgloveSession>(core, std::move(ws))->accept(std::move(request));
}

}  // namespace pursuit::view::web
