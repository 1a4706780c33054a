// Who the world hears (DESIGN §5, §7): what each agent says of itself in its heartbeats, the processes
// (nonces) heard under each id, the last sign of life of each agent that joined the run, and which agents
// are lost. The world's start check and its lost-agent rule read it. Private to the runtime; owned by the
// world's thread.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "pursuit/dds/bus.hpp"
#include "pursuit/world/game.hpp"

namespace pursuit::runtime {

class WorldPresence {
 public:
  WorldPresence(std::map<std::uint32_t, world::Role> roles, std::uint64_t scenario_digest,
                std::chrono::milliseconds lease);

  // What a heartbeat means for the run. The caller has checked its id, stage and nonce.
  struct News {
    bool duplicate =
        false;              // two processes alternate under its id: each was heard since the other last spoke
    bool joined = false;    // joined the run with the world's scenario: a sign of life
    bool replaced = false;  // another process than the one playing this episode announces itself under the id
    bool back = false;      // a lost agent is heard again (once per loss)
  };
  News onHeartbeat(const protocol::AgentStatusMsg& m, dds::Clock::time_point now);
  // Any other message of agent `id` (intent, advert, proposal, commit): a sign of life once it joined.
  // True when it is the first since the agent was lost.
  bool renew(std::uint32_t id, dds::Clock::time_point now);

  // Agents that joined, are not lost and have been silent for longer than the lease, with how long.
  std::vector<std::pair<std::uint32_t, std::chrono::milliseconds>> overdue(dds::Clock::time_point now) const;
  // How long since the last message of agent `id` (heartbeat or other); 0 if never heard.
  std::chrono::milliseconds silentFor(std::uint32_t id, dds::Clock::time_point now) const;
  // Declares `id` lost; `heard_since`: a message of it came after (a new process that replaced it).
  void markLost(std::uint32_t id, bool heard_since);
  bool lost(std::uint32_t id) const;
  bool anyJoined() const;  // some agent joined the run (and now waits for its first state)
  // At an episode start: the agents left off the grid, those lost and not heard within the lease since.
  // Every other one is no longer lost and plays the episode with the process heard last under its id.
  std::set<std::uint32_t> beginEpisode(dds::Clock::time_point now);

  // Two processes played `id` within the last lease.
  bool duplicated(std::uint32_t id, dds::Clock::time_point now) const;
  // Why the run cannot start yet: one line per agent that the world does not hear, that does not hear the
  // world, that refused or plays another scenario, that shares its id, and per pursuer that does not hear
  // every other pursuer. Empty when every view of the first epoch will be full.
  std::vector<std::string> startProblems(dds::Clock::time_point now) const;

 private:
  struct Process {
    std::uint64_t order = 0;  // of its last heartbeat among all heartbeats heard
    dds::Clock::time_point heard{};
  };
  struct Agent {
    world::Role role = world::Role::kPursuer;
    // What the agent said of itself in its last heartbeat, joined or not.
    std::uint64_t nonce = 0;
    protocol::AgentStage stage = protocol::AgentStage::kWaitingForWorld;
    std::uint64_t scenario_digest = 0;
    std::vector<std::uint32_t> heard;            // pursuers it hears
    std::optional<dds::Clock::time_point> seen;  // its last message of any kind
    std::optional<dds::Clock::time_point> life;  // once joined: its last joined heartbeat or other message
    std::map<std::uint64_t, Process> processes;  // by nonce, the most recent few
    dds::Clock::time_point duplicate_until{};
    bool joined = false;  // a joined heartbeat with the world's scenario came: its messages are signs of life
    std::uint64_t playing = 0;  // nonce of the process that plays the current episode (0: none yet)
    bool lost = false;
    bool back = false;  // heard again since it was lost
  };

  std::map<std::uint32_t, Agent> agents_;  // every agent of the scenario
  std::uint64_t scenario_digest_;
  std::chrono::milliseconds lease_;
  std::uint64_t heartbeats_ = 0;  // heard so far: orders the processes of one id
};

}  // namespace pursuit::runtime
