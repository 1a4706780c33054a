// The agents of the run as the world knows them: each id's role, who is live (WorldPresence, with leases),
// the losses (DESIGN §7) with their log lines, and what the world reports once about an agent (a shared
// id, a refusal, another scenario or seed). Private to the runtime; owned by the world's thread.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "pursuit/runtime/results.hpp"
#include "world_presence.hpp"

namespace pursuit::runtime {

class WorldRoster {
 public:
  // `roles`: every agent of the scenario. Without leases every agent is live and present.
  WorldRoster(std::map<std::uint32_t, world::Role> roles, std::uint64_t scenario_digest, bool use_leases,
              std::chrono::milliseconds lease);

  bool inScenario(std::uint32_t id) const { return roles_.count(id) > 0; }
  world::Role role(std::uint32_t id) const { return roles_.at(id); }  // `id` in the scenario
  bool isPursuer(std::uint32_t id) const { return inScenario(id) && role(id) == world::Role::kPursuer; }
  std::size_t size() const { return roles_.size(); }
  std::string who(std::uint32_t id) const;  // "pursuer 3", "evader 7"
  bool leases() const { return use_leases_; }
  bool live(std::uint32_t id) const { return !use_leases_ || !presence_.lost(id); }
  WorldPresence& presence() { return presence_; }
  const WorldPresence& presence() const { return presence_; }

  // Any message of an agent that joined renews its presence; a lost one is back for the next episode.
  void signOfLife(std::uint32_t id, dds::Clock::time_point now);
  void announceBack(std::uint32_t id) const;

  // Where the world stood when it lost an agent.
  struct At {
    std::uint32_t episode = 0, tick = 0;
    bool on_grid = false;  // it leaves the grid at the end of the tick; else it was off it
  };
  // Declares `id` lost (logged as a warning) and returns its record. `new_nonce`: the replacing process.
  LostRecord declareLost(std::uint32_t id, LossReason reason, At at, std::chrono::milliseconds silent,
                         std::uint64_t new_nonce = 0);

  // Two processes heartbeat under m.agent_id: reported once per nonce; an evader's during the run is
  // recorded (they do not settle it themselves).
  void onDuplicate(const protocol::AgentStatusMsg& m, bool during_run);
  // Whether a heartbeat says its agent joined this run; reports once why not, or that its seed differs.
  bool joinedThisRun(const protocol::AgentStatusMsg& m, std::uint64_t seed);
  const std::set<std::uint32_t>& duplicatedEvaders() const { return duplicated_evaders_; }

 private:
  void reportOnce(std::uint32_t id, std::uint64_t kind, const std::string& what);  // logs `what` as an error

  std::map<std::uint32_t, world::Role> roles_;
  std::uint64_t scenario_digest_;
  bool use_leases_;
  std::chrono::milliseconds lease_;
  WorldPresence presence_;
  std::set<std::uint32_t> duplicated_evaders_;                  // two processes played them during the run
  std::set<std::pair<std::uint32_t, std::uint64_t>> reported_;  // (agent, what) already logged once
};

}  // namespace pursuit::runtime
