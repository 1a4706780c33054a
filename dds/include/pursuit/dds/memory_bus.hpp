// The in-memory bus: every endpoint of one MemoryBusHub sees what the others publish, at once and in
// order, with the transient-local history (last sample per key) of DESIGN §7 for endpoints that join late.
// For the simulator and the protocol tests; thread-safe.
#pragma once

#include <memory>

#include "pursuit/dds/bus.hpp"

namespace pursuit::dds {

class MemoryBusHub {
 public:
  MemoryBusHub();
  ~MemoryBusHub();
  MemoryBusHub(const MemoryBusHub&) = delete;
  MemoryBusHub& operator=(const MemoryBusHub&) = delete;

  // A new endpoint reading `topics`; it first receives the history of the transient-local topics.
  std::unique_ptr<Bus> connect(TopicSet topics);
  // The same, but its publish() does not check samples against the IDL (wellFormed): a hostile
  // participant for the tests, which on DDS can write anything its own type support lets it.
  std::unique_ptr<Bus> connectUnchecked(TopicSet topics);
  // Messages waiting in all endpoints' queues.
  std::size_t pending() const;

  struct Shared;  // defined in memory_bus.cpp

 private:
  std::shared_ptr<Shared> shared_;
};

}  // namespace pursuit::dds
