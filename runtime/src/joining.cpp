#include "pursuit/runtime/joining.hpp"

#include <algorithm>

#include "pursuit/world/scenario_description.hpp"

namespace pursuit::runtime {

Result<RunSettings> settingsFromWorld(const world::Scenario& ours, const protocol::GridMapMsg& map,
                                      std::optional<std::uint64_t> seed, const std::string& coalition,
                                      const std::string& planner) {
  if (map.scenario_digest != world::scenarioDigest(ours)) {
    std::string why = "its scenario (" + ours.source + ") differs from the world's ('" + map.scenario + "'):";
    for (const std::string& line : world::scenarioDifferences(ours, map.scenario_text, "the world's"))
      why += "\n  " + line;
    return Error{why};
  }
  RunSettings s;
  s.coalition = map.coalition.empty() ? ours.coalition.method : map.coalition;
  if (!coalition.empty() && coalition != s.coalition)
    return Error{"--coalition " + coalition + " here, but the world runs " + s.coalition +
                 " (leave --coalition out to take the world's)"};
  s.planner = map.planner.empty() ? ours.planner.kind : map.planner;
  if (!planner.empty() && planner != s.planner)
    return Error{"--planner " + planner + " here, but the world runs " + s.planner +
                 " (leave --planner out to take the world's)"};
  s.seed = seed.value_or(map.seed);
  if (seed && *seed != map.seed)
    s.notes.push_back("--seed " + std::to_string(*seed) + " here, the world's run has seed " +
                      std::to_string(map.seed) + ": playing with " + std::to_string(*seed) +
                      " as told; the run will not reproduce `pursuit sim`");
  return s;
}

IdClaim::IdClaim(const world::Scenario& scenario, world::Role role, std::uint64_t nonce,
                 IdClaimOptions options, Clock::time_point now)
    : role_(role),
      nonce_(nonce),
      options_(options),
      deadline_(now + options.settle),
      next_announcement_(now),
      taken_(options.lease),
      rivals_(options.lease) {
  if (role == world::Role::kPursuer)
    for (const auto& p : scenario.pursuers) ids_.push_back(p.id);
  else
    for (const auto& e : scenario.evaders) ids_.push_back(e.id);
  std::sort(ids_.begin(), ids_.end());
}

void IdClaim::handle(const protocol::AgentStatusMsg& m, Clock::time_point now) {
  if (m.nonce == nonce_) return;
  if (m.stage == protocol::AgentStage::kClaiming) {
    // A claim that arrives after its sender's first heartbeat under its id (the vendors deliver per
    // instance, not in writing order) is stale: that claimer holds an id already.
    if (m.role == static_cast<std::uint8_t>(role_) && !settled_.count(m.nonce)) rivals_.renew(m.nonce, now);
  } else if (std::binary_search(ids_.begin(), ids_.end(), m.agent_id)) {
    taken_.renew(m.agent_id, now);
    settled_.insert(m.nonce);
    rivals_.forget(m.nonce);  // a claimer that took its id no longer ranks among the claimers
  }
}

void IdClaim::handle(const protocol::WorldStateMsg& state) {
  on_grid_.clear();
  for (const protocol::AgentPoseMsg& a : state.agents)
    if (a.role == static_cast<std::uint8_t>(role_)) on_grid_.insert(a.agent_id);
}

void IdClaim::exclude(std::uint32_t id) { excluded_.insert(id); }

std::optional<protocol::AgentStatusMsg> IdClaim::poll(Clock::time_point now) {
  if (id_ || !error_.empty()) return std::nullopt;
  if (now >= deadline_) {
    taken_.expire(now);
    rivals_.expire(now);
    std::vector<std::uint32_t> free;
    for (std::uint32_t id : ids_)
      if (!excluded_.count(id) && !on_grid_.count(id) && !taken_.live(id)) free.push_back(id);
    std::size_t rank = 0;  // claimers of the role with a lower nonce
    for (std::uint64_t nonce : rivals_.liveKeys()) rank += nonce < nonce_;
    if (rank < free.size()) {
      id_ = free[rank];
      return std::nullopt;
    }
    const char* role = role_ == world::Role::kPursuer ? "pursuer" : "evader";
    error_ = "--id auto: no free " + std::string(role) + " id: the scenario has " +
             std::to_string(ids_.size()) + ", " + std::to_string(ids_.size() - free.size()) +
             " are taken and " + std::to_string(rank) + " other claimers come first";
    return std::nullopt;
  }
  if (now < next_announcement_) return std::nullopt;
  next_announcement_ = now + options_.heartbeat;
  protocol::AgentStatusMsg m;
  m.agent_id = protocol::kClaimKey;
  m.role = static_cast<std::uint8_t>(role_);
  m.nonce = nonce_;
  m.stage = protocol::AgentStage::kClaiming;
  return m;
}

}  // namespace pursuit::runtime
