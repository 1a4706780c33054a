// The world's roster: roles, liveness, losses and the once-only reports (see world_roster.hpp).
#include "world_roster.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

namespace pursuit::runtime {

using dds::Clock;
using world::Role;

WorldRoster::WorldRoster(std::map<std::uint32_t, Role> roles, std::uint64_t scenario_digest, bool use_leases,
                         std::chrono::milliseconds lease)
    : roles_(roles),
      scenario_digest_(scenario_digest),
      use_leases_(use_leases),
      lease_(lease),
      presence_(std::move(roles), scenario_digest, lease) {}

std::string WorldRoster::who(std::uint32_t id) const {
  return (roles_.at(id) == Role::kPursuer ? "pursuer " : "evader ") + std::to_string(id);
}

void WorldRoster::signOfLife(std::uint32_t id, Clock::time_point now) {
  if (!use_leases_) return;
  if (presence_.renew(id, now)) announceBack(id);
}

void WorldRoster::announceBack(std::uint32_t id) const {
  spdlog::warn("world: {} is heard again: it plays again from the start of the next episode", who(id));
}

LostRecord WorldRoster::declareLost(std::uint32_t id, LossReason reason, At at,
                                    std::chrono::milliseconds silent, std::uint64_t new_nonce) {
  presence_.markLost(id, reason == LossReason::kReplaced);
  const std::string episode = std::to_string(at.episode), tick = std::to_string(at.tick);
  const std::string where = at.on_grid
                                ? "it leaves the grid at the end of tick " + tick + " of episode " + episode
                                : "it was off the grid (tick " + tick + " of episode " + episode + ")";
  switch (reason) {
    case LossReason::kReplaced:
      spdlog::warn(
          "world: {} lost: another process (nonce {}) announces itself under its id, the one that played "
          "it was silent for {} ms; {}, and the new process plays from the start of the next episode",
          who(id), new_nonce, silent.count(), where);
      break;
    case LossReason::kLease:
      spdlog::warn("world: {} lost: silent for {} ms (lease {} ms); {}", who(id), silent.count(),
                   lease_.count(), where);
      break;
  }
  const auto silent_ms = static_cast<std::uint64_t>(std::max<std::int64_t>(0, silent.count()));
  return {id, roles_.at(id) == Role::kPursuer ? "pursuer" : "evader", at.episode, at.tick, silent_ms, reason};
}

void WorldRoster::reportOnce(std::uint32_t id, std::uint64_t kind, const std::string& what) {
  if (reported_.insert({id, kind}).second) spdlog::error("world: {}", what);
}

void WorldRoster::onDuplicate(const protocol::AgentStatusMsg& m, bool during_run) {
  // Pursuers settle it themselves (the higher nonce stops); evaders do not read heartbeats, so a run in
  // which two of them played one id is reported as failed.
  const bool pursuer = role(m.agent_id) == Role::kPursuer;
  if (!pursuer && during_run) duplicated_evaders_.insert(m.agent_id);
  reportOnce(
      m.agent_id, m.nonce,
      "two processes play " + who(m.agent_id) + " (nonce " + std::to_string(m.nonce) +
          " and another, heard in turn): agent ids must be unique; " +
          (pursuer ? "the one with the higher nonce stops" : "this run's results are not to be trusted"));
}

bool WorldRoster::joinedThisRun(const protocol::AgentStatusMsg& m, std::uint64_t seed) {
  const std::string name = who(m.agent_id);
  if (m.stage == protocol::AgentStage::kRefused) {
    reportOnce(m.agent_id, 1,
               name + " refused to join: its scenario or flags differ from the world's (its log says how)");
    return false;
  }
  if (m.stage != protocol::AgentStage::kJoined) return false;
  if (m.scenario_digest != scenario_digest_) {
    reportOnce(m.agent_id, 2,
               name + " plays a different scenario (digest " + std::to_string(m.scenario_digest) +
                   ", the world's " + std::to_string(scenario_digest_) + "): not counted");
    return false;
  }
  if (m.seed != seed)
    reportOnce(m.agent_id, 3,
               name + " plays with seed " + std::to_string(m.seed) + ", not the run's " +
                   std::to_string(seed) +
                   " (told so with --seed): this run will not reproduce "
                   "`pursuit sim --seed " +
                   std::to_string(seed) + "`");
  return true;
}

}  // namespace pursuit::runtime
