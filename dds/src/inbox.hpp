// Internal to dds/: the receiving end of every bus, between the threads that deliver (vendor listeners,
// the memory bus's publishers: push) and the owner's loop (pop). Unbounded: on DDS the reader's keep-last
// depth (qos.hpp) applies before the listener takes a sample; the memory bus delivers at once.
#pragma once

#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>
#include <vector>

#include "pursuit/dds/bus.hpp"

namespace pursuit::dds::detail {

class Inbox {
 public:
  // From any thread (vendor listeners): only enqueue and wake.
  void push(Delivery m) {
    {
      std::lock_guard lock(mutex_);
      queue_.push_back(std::move(m));
    }
    ready_.notify_one();
  }
  // From any thread: several messages under one lock and one wake-up (a listener's whole take).
  void pushAll(std::vector<Delivery>& batch) {
    if (batch.empty()) return;
    {
      std::lock_guard lock(mutex_);
      for (Delivery& m : batch) queue_.push_back(std::move(m));
    }
    batch.clear();
    ready_.notify_one();
  }
  // From the owner's loop.
  std::optional<Delivery> pop(Clock::time_point deadline) {
    std::unique_lock lock(mutex_);
    if (queue_.empty() && ahead(deadline)) ready_.wait_until(lock, deadline, [&] { return !queue_.empty(); });
    if (queue_.empty()) return std::nullopt;
    Delivery m = std::move(queue_.front());
    queue_.pop_front();
    return m;
  }
  // From the owner's loop: everything queued, once the first message came or the deadline passed.
  std::size_t popAll(Clock::time_point deadline, std::vector<Delivery>& out) {
    std::unique_lock lock(mutex_);
    if (queue_.empty() && ahead(deadline)) ready_.wait_until(lock, deadline, [&] { return !queue_.empty(); });
    const std::size_t n = queue_.size();
    for (Delivery& m : queue_) out.push_back(std::move(m));
    queue_.clear();
    return n;
  }
  // From any thread: how many messages are queued.
  std::size_t size() const {
    std::lock_guard lock(mutex_);
    return queue_.size();
  }

 private:
  // A deadline not yet reached; the zero time point (the simulator's "now") without reading the clock.
  static bool ahead(Clock::time_point deadline) {
    return deadline != Clock::time_point{} && deadline > Clock::now();
  }
  mutable std::mutex mutex_;  // guards queue_
  std::condition_variable ready_;
  std::deque<Delivery> queue_;
};

}  // namespace pursuit::dds::detail
