// How an agent process gets into a run (DESIGN §7, one run, one configuration): it takes a free id of its
// role when started with `--id auto` (IdClaim), then the run's seed and coalition method from the world's
// map, and refuses to join when its own copy of the scenario differs (settingsFromWorld). One thread.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "pursuit/core/result.hpp"
#include "pursuit/protocol/messages.hpp"
#include "pursuit/runtime/liveness.hpp"
#include "pursuit/world/game.hpp"
#include "pursuit/world/scenario.hpp"

namespace pursuit::runtime {

using Clock = std::chrono::steady_clock;

// What the agent plays with; `notes` are warnings for its log (a --seed that differs from the world's).
struct RunSettings {
  std::uint64_t seed = 0;
  std::string coalition;
  std::string planner;
  std::vector<std::string> notes;
};

// The run's settings from the world's map: the world's seed unless `seed` is given, the world's coalition
// method and planner (a `coalition` or `planner` flag that differs is an error), or an error that names
// every difference between `ours` and the world's scenario.
Result<RunSettings> settingsFromWorld(const world::Scenario& ours, const protocol::GridMapMsg& map,
                                      std::optional<std::uint64_t> seed, const std::string& coalition,
                                      const std::string& planner = {});

struct IdClaimOptions {
  std::chrono::milliseconds settle{2000};                   // how long claimers listen before they take an id
  std::chrono::milliseconds heartbeat = kDefaultHeartbeat;  // claim announcements
  std::chrono::milliseconds lease = kDefaultLease;  // an id or claimer not heard from for longer is gone
};

// `--id auto`: a free id of `role` in the scenario, without a central allocator. A claimer announces
// itself (AgentStatus, stage claiming, key kClaimKey, its random nonce) and listens for `settle`. Ids heard
// from agents that already have one are taken; the claimers of the same role, sorted by nonce, take the
// free ids in ascending order (the k-th lowest nonce the k-th free id); so are the ids on the grid in the
// latest world state. Every claimer that heard the same
// announcements computes the same assignment; a collision left over (claimers that never heard each
// other) is settled later by AgentNode: the lower nonce keeps the id; the other process, before the run
// starts, claims again with that id excluded (exclude()), and stops once the run has started.
class IdClaim {
 public:
  IdClaim(const world::Scenario& scenario, world::Role role, std::uint64_t nonce, IdClaimOptions options,
          Clock::time_point now);

  void handle(const protocol::AgentStatusMsg& status, Clock::time_point now);
  // The agents on the grid in the latest world state hold their ids: during a run, agents send no status
  // (their intents and the world's states are their liveness), so this is how a claimer that joins a
  // running world (a restarted container) learns them.
  void handle(const protocol::WorldStateMsg& state);
  // `id` is not to be taken whatever is heard: this process gave it up to another one that holds it.
  void exclude(std::uint32_t id);
  // The announcement to publish now, if one is due; decides once `settle` has passed.
  std::optional<protocol::AgentStatusMsg> poll(Clock::time_point now);
  std::optional<std::uint32_t> id() const { return id_; }
  const std::string& error() const { return error_; }  // every id of the role taken

 private:
  std::vector<std::uint32_t> ids_;  // of the role, ascending
  world::Role role_;
  std::uint64_t nonce_;
  IdClaimOptions options_;
  Clock::time_point deadline_, next_announcement_;
  LeaseTable<std::uint32_t> taken_;   // ids heard from agents that hold them
  LeaseTable<std::uint64_t> rivals_;  // nonces of other claimers of the role
  std::set<std::uint64_t> settled_;   // nonces heard under an id: no longer claimers
  std::set<std::uint32_t> excluded_;  // given up by this process: taken for good
  std::set<std::uint32_t> on_grid_;   // of the role, in the latest world state
  std::optional<std::uint32_t> id_;
  std::string error_;
};

}  // namespace pursuit::runtime
