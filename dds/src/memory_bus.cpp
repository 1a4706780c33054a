#include "pursuit/dds/memory_bus.hpp"

#include "pursuit/dds/validate.hpp"

#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <vector>

namespace pursuit::dds {
using namespace protocol;  // NOLINT(google-build-using-namespace): the messages this backend carries
namespace {
// Transient-local topics keep their last sample per key for endpoints that join later.
bool transientLocal(Topic t) { return t != Topic::kIntent && t != Topic::kStatus; }
}  // namespace

struct MemoryBusHub::Shared {
  struct Endpoint {
    TopicSet topics;
    Sender self;  // its number, as the sender of what it publishes
    std::deque<Delivery> queue;
    std::condition_variable ready;
  };
  mutable std::mutex mutex;  // guards everything below
  std::vector<Endpoint*> endpoints;
  std::uint32_t connected = 0;  // endpoints ever connected: the next one's number
  std::map<std::pair<int, std::uint32_t>, Delivery> history;  // (topic, key) → last sample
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
    for (const auto& [key, m] : shared_->history)
      if (topics.has(static_cast<Topic>(key.first))) endpoint_.queue.push_back(m);
    shared_->endpoints.push_back(&endpoint_);
  }
  ~MemoryBus() override {
    std::lock_guard lock(shared_->mutex);
    std::erase(shared_->endpoints, &endpoint_);
  }

  bool publish(const Message& m) override {
    if (checked_ && refusalOf(m)) return false;  // as the DDS backends do (they also log it)
    const Topic t = topicOf(m);
    const Delivery d{m, endpoint_.self};
    std::lock_guard lock(shared_->mutex);
    if (transientLocal(t)) shared_->history[{static_cast<int>(t), keyOf(m)}] = d;
    for (auto* e : shared_->endpoints) {
      if (e == &endpoint_ || !e->topics.has(t)) continue;
      e->queue.push_back(d);
      e->ready.notify_one();
    }
    return true;
  }

  std::optional<Delivery> receive(Clock::time_point deadline) override {
    std::unique_lock lock(shared_->mutex);
    if (endpoint_.queue.empty() && deadline > Clock::now())  // a deadline already past never sleeps
      endpoint_.ready.wait_until(lock, deadline, [&] { return !endpoint_.queue.empty(); });
    if (endpoint_.queue.empty()) return std::nullopt;
    Delivery m = std::move(endpoint_.queue.front());
    endpoint_.queue.pop_front();
    return m;
  }

  std::size_t receiveAll(Clock::time_point deadline, std::vector<Delivery>& out) override {
    std::unique_lock lock(shared_->mutex);
    if (endpoint_.queue.empty() && deadline > Clock::now())
      endpoint_.ready.wait_until(lock, deadline, [&] { return !endpoint_.queue.empty(); });
    const std::size_t n = endpoint_.queue.size();
    for (Delivery& m : endpoint_.queue) out.push_back(std::move(m));
    endpoint_.queue.clear();
    return n;
  }

  std::string vendor() const override { return "memory"; }

 private:
  std::shared_ptr<MemoryBusHub::Shared> shared_;
  bool checked_;
  MemoryBusHub::Shared::Endpoint endpoint_;
};

}  // namespace

MemoryBusHub::MemoryBusHub() : shared_(std::make_shared<Shared>()) {}
MemoryBusHub::~MemoryBusHub() = default;

std::unique_ptr<Bus> MemoryBusHub::connect(TopicSet topics) { return std::make_unique<MemoryBus>(shared_, topics, true); }
std::unique_ptr<Bus> MemoryBusHub::connectUnchecked(TopicSet topics) {
  return std::make_unique<MemoryBus>(shared_, topics, false);
}

std::size_t MemoryBusHub::pending() const {
  std::lock_guard lock(shared_->mutex);
  std::size_t n = 0;
  for (auto* e : shared_->endpoints) n += e->queue.size();
  return n;
}

}  // namespace pursuit::dds
