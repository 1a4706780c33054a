// The bus: the one narrow interface between the agents and a DDS vendor (DESIGN §7). Implemented in memory
// (memory_bus.hpp) and once per vendor (dds_bus.hpp). Topics, type names and QoS are those of DESIGN §7.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pursuit/core/result.hpp"
#include "pursuit/protocol/messages.hpp"

namespace pursuit::dds {

using Clock = std::chrono::steady_clock;

// Which topics an endpoint reads; bit i is Topic i.
struct TopicSet {
  std::uint32_t bits = 0;
  TopicSet& add(protocol::Topic t) {
    bits |= 1u << static_cast<int>(t);
    return *this;
  }
  bool has(protocol::Topic t) const { return (bits >> static_cast<int>(t)) & 1u; }
};

// Who wrote a sample: its DDS participant, by the GUID prefix of the writer (the same bytes on both vendors'
// wire, so a Fast DDS reader and a Cyclone one name a writer alike). On the in-memory bus, the endpoint's
// number. Nothing in a sample's contents can forge it; only a vendor's security plugins authenticate it.
struct Sender {
  std::array<std::uint8_t, 12> prefix{};
  friend bool operator==(const Sender&, const Sender&) = default;
  friend auto operator<=>(const Sender&, const Sender&) = default;
  bool known() const { return *this != Sender{}; }
  std::string text() const;  // "01.0f.3a.…" (twelve bytes in hex), as the vendors' tools print it
};

// A sample's contents, immutable and shared by every reader it is delivered to (the in-memory bus hands the
// same copy to all its endpoints, so that a world state of 4,096 agents is not copied once per agent).
// Converts to the message it holds; `*` for std::get and std::visit.
class SharedMessage {
 public:
  SharedMessage(protocol::Message m)  // NOLINT(google-explicit-constructor): a Delivery of a message
      : p_(std::make_shared<const protocol::Message>(std::move(m))) {}
  operator const protocol::Message&() const { return *p_; }  // NOLINT(google-explicit-constructor)
  const protocol::Message& operator*() const { return *p_; }
  const protocol::Message* operator->() const { return p_.get(); }
  // The shared owner, for a reader that keeps a part of the message (std::shared_ptr's aliasing form).
  const std::shared_ptr<const protocol::Message>& shared() const { return p_; }

 private:
  std::shared_ptr<const protocol::Message> p_;
};

// A received sample and who wrote it.
struct Delivery {
  SharedMessage message;
  Sender sender;
  // The bus that carried it checked it against the IDL already (wellFormed: the in-memory bus's checked
  // endpoints do when publishing), so that a reader need not check it again. False from DDS.
  bool well_formed = false;
};

class Bus {
 public:
  virtual ~Bus() = default;
  // Publishes on the message's topic. Thread-safe. An Error naming the topic and the reason when the
  // transport refused (logged by the DDS backends) or the message breaks the IDL's bounds or enums
  // (wellFormed, logged by the DDS backends): nothing is cut to fit.
  virtual Status publish(const protocol::Message& message) = 0;
  // The next message on a subscribed topic, in arrival order, with its writer; waits until `deadline`, then
  // nullopt. Own messages are not delivered back. Samples are delivered as decoded, unvalidated: the reader
  // decides what it trusts (wellFormed, and who may write what). Called from the owner's loop only; vendor
  // threads merely enqueue.
  virtual std::optional<Delivery> receive(Clock::time_point deadline) = 0;
  // Every pending message, appended to `out` in arrival order: waits until `deadline` for the first one,
  // then takes all that are queued, under one lock. Returns how many were appended. Same rules as receive().
  virtual std::size_t receiveAll(Clock::time_point deadline, std::vector<Delivery>& out) = 0;
  // "memory", "fastdds 2.9.1", "cyclonedds 0.10.2", ...
  virtual std::string vendor() const = 0;
  // Waits (at most `timeout` in all) until the reliable samples written so far are acknowledged by the
  // readers that match them, so that a process can exit without losing its last messages.
  virtual void flush(std::chrono::milliseconds /*timeout*/) {}
  // How many readers of other participants (other endpoints, in memory) match this one's writer of
  // `topic` now, as discovery has found them; 0 when it does not write `topic`. Thread-safe.
  virtual std::size_t matchedReaders(protocol::Topic topic) const = 0;
};

}  // namespace pursuit::dds
