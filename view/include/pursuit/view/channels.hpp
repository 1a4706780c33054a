// The channels of a run as the outside tools see it: what a Foxglove client subscribes to on `--serve`
// (foxglove.websocket.v1) and what an MCAP recording holds. One channel per DDS topic, each message the
// IDL's CDR of the sample (cdr.hpp) with the omgidl schema of idl/pursuit.idl; then the derived channels
// that Foxglove's own panels draw without any extension, JSON with a JSON Schema: /viz/grid
// (foxglove.Grid), /viz/scene (foxglove.SceneUpdate), /viz/events (foxglove.Log), /viz/metrics (for the
// Plot panel). The list is fixed: the same ids in every server and every recording.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pursuit/protocol/messages.hpp"
#include "pursuit/view/run_model.hpp"

namespace pursuit::view {

struct Channel {
  std::uint16_t id = 0;         // 1 + its index in channels()
  std::string topic;            // "pursuit/world/state", "/viz/grid"
  std::string encoding;         // "cdr" or "json"
  std::string schema_name;      // "pursuit::WorldState", "foxglove.Grid", "pursuit.Metrics"
  std::string schema_encoding;  // "omgidl" or "jsonschema"
  std::string schema;           // the schema's text: all of idl/pursuit.idl, or a JSON Schema
};

enum class Derived : std::uint8_t { kGrid, kScene, kEvents, kMetrics };
inline constexpr int kDerivedCount = 4;

// Every channel: the 7 topics in protocol::Topic order (ids 1..7), then the derived ones (8..11).
const std::vector<Channel>& channels();
std::uint16_t channelOf(protocol::Topic topic);
std::uint16_t channelOf(Derived derived);
const Channel* findChannel(std::uint16_t id);        // nullptr for an unknown id
const Channel* findChannel(std::string_view topic);  // nullptr for an unknown topic
// The DDS topic of a topic channel (1..7); nullopt for a derived one.
std::optional<protocol::Topic> topicOfChannel(std::uint16_t id);

// The idl/pursuit.idl the executable was built with (the omgidl schema of the topic channels).
std::string_view idlText();

// One message on one channel. Times are the system clock's, in ns since the Unix epoch: when the view took
// the sample (log time) and when it was published (the same unless the source knows better).
struct ChannelMessage {
  std::uint16_t channel = 0;
  std::uint64_t log_time_ns = 0;
  std::uint64_t publish_time_ns = 0;
  std::string data;
};

// The system clock now, in ns since the Unix epoch.
std::uint64_t nowNs();

// Turns the samples a view takes into channel messages: the sample on its topic's channel, and the derived
// channels' messages it causes, every one stamped with the sample's log time (so a /viz/grid message
// belongs to the world state of the same log time). Events are told once each: what is new since the last
// call (captures, an epoch decided or reopened, agents lost, the run refused or over). The grid and the
// scene are at most one per kDerivedPeriod of log time (no panel draws faster), the metrics one per state.
class ChannelFeed {
 public:
  static constexpr std::uint64_t kDerivedPeriodNs = 16'000'000;

  // After `model` took `sample`: appends the messages to `out`.
  void take(const RunModel& model, const protocol::Message& sample, std::uint64_t log_time_ns,
            std::vector<ChannelMessage>& out);
  // A new run: forget what was told.
  void reset();

 private:
  struct Told;  // what the events have told so far (viz.cpp)
  std::shared_ptr<Told> told_;
  std::uint64_t last_drawn_ns_ = 0;  // the last grid and scene
  bool drawn_pending_ = false;       // a state came since, not yet drawn
};

}  // namespace pursuit::view
