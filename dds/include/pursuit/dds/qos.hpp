// The QoS of DESIGN §7, once for every bus: which topic is reliable, transient-local, how deep its writers
// and readers keep it, and how often reliable writers heartbeat. Each backend translates it into its
// vendor's QoS; the memory bus keeps the transient-local history by it. Constant; any thread.
#pragma once

#include <chrono>

#include "pursuit/protocol/messages.hpp"

namespace pursuit::dds {

// Readers keep a few samples per key, so that a second writer of the same key (a stale or a hostile one)
// cannot push an agent's own sample out before the listener takes it.
inline constexpr int kReaderDepth = 16;
// The world's topics (map, state: one instance each, and any participant may write them) keep more: a
// flood of a stranger's states must outrun the listener by this many samples to push the world's out.
inline constexpr int kWorldReaderDepth = 256;
// Reliable writers heartbeat this often (unless a vendor profile sets its own period), so that late
// readers get the history at once and a lost sample is repaired soon.
inline constexpr std::chrono::milliseconds kHeartbeatPeriod{50};

struct TopicQos {
  bool reliable = true;             // else best effort
  bool transient_local = false;     // the last sample per key, for readers that join later; else volatile
  int writer_depth = 1;             // keep-last, per key
  int reader_depth = kReaderDepth;  // keep-last, per key
};

// Every topic reliable except the heartbeat (status); transient-local for map, state and the coalition
// topics; writers keep the last sample per key.
constexpr TopicQos qosOf(protocol::Topic t) {
  using protocol::Topic;
  const bool world = t == Topic::kMap || t == Topic::kState;
  return TopicQos{t != Topic::kStatus, t != Topic::kIntent && t != Topic::kStatus, 1,
                  world ? kWorldReaderDepth : kReaderDepth};
}

}  // namespace pursuit::dds
