// The parts of an AgentNode (DESIGN §5, §7): what every agent has (AgentCore: the scenario, the bus, the
// distances, the refusals, the intents it writes) and what its role adds behind one interface (AgentRole:
// an evader decides alone; a pursuer agrees on its epoch's coalition with its peers, whose leases it keeps).
// Private to the runtime; used by the thread that drives the node.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <string_view>
#include <utility>
#include <vector>

#include "pursuit/runtime/agent_node.hpp"

namespace pursuit::runtime {

// What an agent reports with its intent on the tick its previous intent played (DESIGN §7, results.json).
struct WorldReport {
  bool played = false;
  double omega = 0;
  double reward = 0;
};

struct AgentCore {
  AgentCore(const world::Scenario& scenario, std::uint32_t id, AgentNodeOptions options, dds::Bus& bus);

  const world::Scenario& scenario;
  std::uint32_t id;
  AgentNodeOptions options;
  dds::Bus& bus;
  // Every agent of the scenario, and each evader's pursuers needed for a capture (Ψ), ascending id: flat,
  // since every agent of a process holds them (1,250 agents in process: 1,250 tables).
  std::vector<std::pair<std::uint32_t, world::Role>> roles;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> required;
  std::unique_ptr<world::GeodesicDistances> own_distances;
  world::GeodesicDistances* distances = nullptr;  // the shared cache, or own_distances
  std::unique_ptr<GameCache> own_games;
  GameCache* games = nullptr;  // the shared cache, or own_games
  RefusalLog refusals;
  dds::Sender from;                                 // the writer of the sample being handled
  std::shared_ptr<const protocol::Message> sample;  // the sample being handled, shared with its other readers
  dds::Clock::time_point now{};                     // when it was received
  std::uint32_t episode = 0;
  bool acted = false;  // an intent was sent for the last state answered
  dds::Clock::time_point
      last_peer_write{};                // the last sample the pursuers read (coalition topics, heartbeat)
  dds::Clock::time_point last_write{};  // the last sample of any kind (the world reads intents too)

  bool isPursuer(std::uint32_t agent) const;
  bool isAgent(std::uint32_t agent) const;               // of the scenario
  std::uint32_t requiredOf(std::uint32_t evader) const;  // Ψ of an evader of the scenario
  void refuse(std::string_view reason, std::string_view detail) {
    refusals.refuse(from, reason, detail, now);
  }
  const world::Game& gameOf(const protocol::WorldStateMsg& m) { return games->gameOf(scenario, m); }
  // Writes this agent's intent for `tick` of the current episode (`group`: the evader it pursues, or -1).
  void sendIntent(std::uint32_t tick, world::Action action, std::int64_t group, const WorldReport& report,
                  dds::Clock::time_point now);
  static std::uint64_t ms(dds::Clock::time_point t);  // the agreement's clock, in milliseconds
};

// What the role adds to the common intake of world states (AgentNode). The defaults are an evader's: it
// learns nothing, reads no peer and keeps no agreement.
class AgentRole {
 public:
  virtual ~AgentRole() = default;
  virtual void startEpisode(std::uint32_t /*episode*/) {}
  // The report on the intent of the previous tick, from state `m`; `follows`: it answers that intent.
  virtual WorldReport observe(const protocol::WorldStateMsg& /*m*/, const world::Game& /*game*/,
                              bool /*follows*/) {
    return {};
  }
  virtual void endRole() {}  // the episode or the run is over for this agent
  // Answers `m`, a state of a running episode with this agent on the grid (now, or once it may).
  virtual void answer(const protocol::WorldStateMsg& m, const world::Game& game, const WorldReport& report,
                      dds::Clock::time_point now) = 0;
  // A well-formed heartbeat of another process or coalition message, from the run's participants.
  virtual void onPeer(const dds::SharedMessage& /*message*/, dds::Clock::time_point /*now*/) {}
  virtual void tick(dds::Clock::time_point /*now*/) {}  // leases and agreement deadlines
  virtual std::int64_t group() const { return -1; }     // the evader pursued, for the intents
  virtual const coordinator::Agreement* agreement() const { return nullptr; }
  // The pursuers whose lease holds, as of the last tick (for the heartbeats and AgentNode::hears).
  virtual const std::set<std::uint32_t>& livePeers() const;
};

std::unique_ptr<AgentRole> makeEvaderRole(AgentCore& core, const world::EvaderSpec& evader);
std::unique_ptr<AgentRole> makePursuerRole(AgentCore& core);  // plays the scenario's planner

}  // namespace pursuit::runtime
