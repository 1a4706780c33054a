// The bus: the one narrow interface between the agents and a DDS vendor (DESIGN §7). Implemented in memory
// (memory_bus.hpp) and once per vendor (dds_bus.hpp). Topics, type names and QoS are those of DESIGN §7.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "pursuit/dds/messages.hpp"

namespace pursuit::dds {

using Clock = std::chrono::steady_clock;

// Which topics an endpoint reads; bit i is Topic i.
struct TopicSet {
  std::uint32_t bits = 0;
  TopicSet& add(Topic t) {
    bits |= 1u << static_cast<int>(t);
    return *this;
  }
  bool has(Topic t) const { return (bits >> static_cast<int>(t)) & 1u; }
};

class Bus {
 public:
  virtual ~Bus() = default;
  // Publishes on the message's topic. Thread-safe. False when the transport refused (logged by the backend).
  virtual bool publish(const Message& message) = 0;
  // The next message on a subscribed topic, in arrival order; waits until `deadline`, then nullopt. Own
  // messages are not delivered back. Called from the owner's loop only; vendor threads merely enqueue.
  virtual std::optional<Message> receive(Clock::time_point deadline) = 0;
  // Every pending message, appended to `out` in arrival order: waits until `deadline` for the first one,
  // then takes all that are queued, under one lock. Returns how many were appended. Same rules as receive().
  virtual std::size_t receiveAll(Clock::time_point deadline, std::vector<Message>& out) = 0;
  // "memory", "fastdds 2.9.1", "cyclonedds 0.10.2", ...
  virtual std::string vendor() const = 0;
  // Waits (at most `timeout`) until the reliable samples written so far are acknowledged by the readers
  // that match them, so that a process can exit without losing its last messages.
  virtual void flush(std::chrono::milliseconds /*timeout*/) {}
};

}  // namespace pursuit::dds
