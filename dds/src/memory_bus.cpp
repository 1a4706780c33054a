// The in-memory bus (memory_bus.hpp): publish() delivers into the other endpoints' Inbox, the same queue
// the DDS listeners fill, under the hub's lock so that every endpoint sees one order. Thread-safe.
#include "pursuit/dds/memory_bus.hpp"

#include <algorithm>
#include <array>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "inbox.hpp"
#include "pursuit/dds/qos.hpp"
#include "pursuit/dds/validate.hpp"

namespace pursuit::dds {
using namespace protocol;  // NOLINT(google-build-using-namespace): the messages this backend carries

struct MemoryBusHub::Shared {
  struct Endpoint {
    TopicSet topics;
    Sender self;  // its number, as the sender of what it publishes
    detail::Inbox inbox;
  };
  mutable std::mutex mutex;  // guards everything below (taken before an endpoint's inbox lock)
  std::vector<Endpoint*> endpoints;
  std::array<std::vector<Endpoint*>, kTopicCount> readers;  // the endpoints reading each topic
  std::uint32_t connected = 0;                              // endpoints ever connected: the next one's number
  std::map<std::pair<int, std::uint32_t>, Delivery> history;  // (topic, key) → last sample (qosOf)
};

namespace {

class MemoryBus final : public Bus {
 public:
  MemoryBus(std::shared_ptr<MemoryBusHub::Shared> shared, TopicSet topics, bool checked)
      : shared_(std::move(shared)), checked_(checked) {
    endpoint_.topics = topics;
    std::lock_guard lock(shared_->mutex);
    const std::uint32_t number = ++shared_->connected;  // from 1: an all-zero sender is "unknown"
    for (int b = 0; b < 4; ++b) endpoint_.self.prefix[11 - b] = static_cast<std::uint8_t>(number >> (8 * b));
    std::vector<Delivery> late;  // the transient-local history, before anything published after it
    for (const auto& [key, m] : shared_->history)
      if (topics.has(static_cast<Topic>(key.first))) late.push_back(m);
    endpoint_.inbox.pushAll(late);
    shared_->endpoints.push_back(&endpoint_);
    for (int t = 0; t < kTopicCount; ++t)
      if (topics.has(static_cast<Topic>(t))) shared_->readers[t].push_back(&endpoint_);
  }
  ~MemoryBus() override {
    std::lock_guard lock(shared_->mutex);
    std::erase(shared_->endpoints, &endpoint_);
    for (auto& list : shared_->readers) std::erase(list, &endpoint_);
  }
  MemoryBus(const MemoryBus&) = delete;
  MemoryBus& operator=(const MemoryBus&) = delete;

  Status publish(const Message& m) override {
    const Topic t = topicOf(m);
    if (checked_)  // as the DDS backends do (they also log it)
      if (Status valid = wellFormed(m); !valid)
        return Error{"not publishing on " + std::string(topicName(t)) + ": " + valid.error().message};
    const Delivery d{m, endpoint_.self, checked_};
    std::lock_guard lock(shared_->mutex);
    if (qosOf(t).transient_local) shared_->history.insert_or_assign({static_cast<int>(t), keyOf(m)}, d);
    for (auto* e : shared_->readers[static_cast<int>(t)])
      if (e != &endpoint_) e->inbox.push(d);
    return {};
  }

  std::optional<Delivery> receive(Clock::time_point deadline) override {
    return endpoint_.inbox.pop(deadline);
  }
  std::size_t receiveAll(Clock::time_point deadline, std::vector<Delivery>& out) override {
    return endpoint_.inbox.popAll(deadline, out);
  }
  std::string vendor() const override { return "memory"; }
  // An endpoint may publish on any topic: every other endpoint reading `topic` is matched.
  std::size_t matchedReaders(Topic topic) const override {
    std::lock_guard lock(shared_->mutex);
    const auto& list = shared_->readers[static_cast<int>(topic)];
    return list.size() - static_cast<std::size_t>(std::count(list.begin(), list.end(), &endpoint_));
  }

 private:
  std::shared_ptr<MemoryBusHub::Shared> shared_;
  bool checked_;
  MemoryBusHub::Shared::Endpoint endpoint_;
};

}  // namespace

MemoryBusHub::MemoryBusHub() : shared_(std::make_shared<Shared>()) {}
MemoryBusHub::~MemoryBusHub() = default;

std::unique_ptr<Bus> MemoryBusHub::connect(TopicSet topics) {
  return std::make_unique<MemoryBus>(shared_, topics, true);
}
std::unique_ptr<Bus> MemoryBusHub::connectUnchecked(TopicSet topics) {
  return std::make_unique<MemoryBus>(shared_, topics, false);
}

std::size_t MemoryBusHub::pending() const {
  std::lock_guard lock(shared_->mutex);
  std::size_t n = 0;
  for (auto* e : shared_->endpoints) n += e->inbox.size();
  return n;
}

}  // namespace pursuit::dds
