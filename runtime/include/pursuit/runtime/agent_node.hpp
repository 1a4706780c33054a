// One agent over a Bus (DESIGN §1, §5, §7): reads the map and the world state, answers every state with
// its intent; a pursuer first agrees on the epoch's coalition with its peers (coordinator::Agreement) and
// sends intents only once it has committed. Keeps the peers' leases while an agreement is open (any
// message renews one) and heartbeats only after silence.
// The same object runs in an agent process and, many at once, in `pursuit sim`. One thread drives it.
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "pursuit/agents/situation_cache.hpp"
#include "pursuit/coordinator/agreement.hpp"
#include "pursuit/dds/bus.hpp"
#include "pursuit/runtime/liveness.hpp"
#include "pursuit/runtime/refusal_log.hpp"
#include "pursuit/world/game.hpp"
#include "pursuit/world/geodesic.hpp"
#include "pursuit/world/scenario.hpp"

namespace pursuit::runtime {

// The game of the last world state, built once however many agents read it (one per process; in process
// one for all). Not thread-safe.
class GameCache {
 public:
  const world::Game& gameOf(const world::Scenario& scenario, const protocol::WorldStateMsg& state);
  // The pursuers on the grid in the last game (ascending id), and a number that changes whenever that set
  // differs from the one of the game before: a reader that saw this number has seen this set.
  const std::vector<std::uint32_t>& pursuersOnGrid() const { return pursuers_; }
  std::uint64_t pursuersVersion() const { return version_; }

 private:
  std::uint32_t episode_ = 0, tick_ = 0;
  std::uint64_t digest_ = 0;
  std::unique_ptr<world::Game> game_;
  std::vector<std::uint32_t> pursuers_, scratch_;
  std::uint64_t version_ = 0;
};

struct AgentNodeOptions {
  std::string coalition = "yamam";  // yamam (the exact TSD optimum) or agr
  std::uint64_t seed = 1;
  bool heartbeats = true;  // false in process: every pursuer is live, nobody sends AgentStatus
  std::chrono::milliseconds heartbeat = kDefaultHeartbeat;
  std::chrono::milliseconds lease = kDefaultLease;
  // Round 0's deadline (then doubled per round, DESIGN §5). Leases find the lost; DDS repairs what is lost on
  // the wire: the deadline only ends a round stuck for another reason, and must outlast a slow but healthy
  // one (50 pursuers on 2 cores: 0.2-0.8 s, the first epoch after start-up up to 3 s).
  std::chrono::milliseconds round_timeout{2000};
  std::size_t distance_fields = 64;  // cache bound of the agent's own distance fields
  std::uint64_t nonce = 0;  // this process's, in every heartbeat (tells two processes of one id apart)
  std::uint64_t scenario_digest = 0;             // world::scenarioDigest of the scenario, in every heartbeat
  world::GeodesicDistances* shared = nullptr;    // in process: one precomputed cache for every agent
  GameCache* games = nullptr;                    // in process: one for every agent
  coordinator::EpochCache* epochs = nullptr;     // in process: one for every pursuer (epoch_cache.hpp)
  agents::SituationCache* situations = nullptr;  // in process: one for every pursuer (situation_cache.hpp)
};

class AgentNode {
 public:
  // `id` must be an agent of `scenario`.
  AgentNode(const world::Scenario& scenario, std::uint32_t id, AgentNodeOptions options, dds::Bus& bus);
  ~AgentNode();

  // A sample and its writer. The world topics are read only from the run's world: the participant that
  // wrote the first map (or state) this node read; a map or state from any other participant is refused
  // (a second world on the domain, or a forgery), as is any malformed sample (dds::wellFormed).
  void handle(const dds::Delivery& delivery, dds::Clock::time_point now);
  // The same for a message without a known writer (tests and in-process callers: an all-zero sender).
  void handle(const protocol::Message& message, dds::Clock::time_point now) {
    handle(dds::Delivery{message, {}}, now);
  }
  void tick(dds::Clock::time_point now);  // heartbeats, leases, agreement deadlines
  bool finished() const;                  // the world announced the end of the run
  bool failed() const;                    // the map on the wire is not the scenario's, or the id is taken
  const std::string& failure() const;     // why, when failed()
  // failed() because another process holds this id (the lower nonce keeps it), before this agent saw any
  // world state: an agent that took the id with `--id auto` claims another one.
  bool yieldedIdBeforeStart() const;
  std::uint64_t rejectedMessages() const;  // refused samples, all reasons
  const RefusalLog& refusals() const;
  void flushRefusals();  // logs the refusals counted since their last line (at the end of the run)
  // The participant this node takes for the run's world (nullopt before the first map or state).
  std::optional<dds::Sender> world() const;
  // True when `d` is a map or state of the run's world (or the first one): a sign that the world lives.
  bool fromRunsWorld(const dds::Delivery& d) const;
  // Where this pursuer's agreement stands (kIdle for an evader), and for which task epoch.
  coordinator::AgreementPhase agreementPhase() const;
  std::uint32_t agreementEpoch() const;
  std::uint32_t agreementRound() const;
  bool hears(std::uint32_t peer) const;  // a pursuer heard within its lease (or granted one by a new epoch)
  std::uint64_t heartbeatsSent() const;  // AgentStatus samples written (only after silence, DESIGN §5)

 private:
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace pursuit::runtime
