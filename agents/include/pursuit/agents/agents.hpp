// Pursuer and evader behaviour (DESIGN §4, §6), the same in every runtime: given the world state of a tick,
// an agent chooses its intent; after the tick it updates its skills and learning. Each agent object is used
// by one thread (its own loop, or the simulator's).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "pursuit/agents/planner.hpp"
#include "pursuit/agents/situation_cache.hpp"
#include "pursuit/coordinator/coalition.hpp"
#include "pursuit/world/evader_policy.hpp"
#include "pursuit/world/game.hpp"

namespace pursuit::agents {

inline constexpr std::int64_t kNoGroup = -1;

// The counters behind ω_i; they persist across episodes.
struct SkillCounters {
  std::uint32_t tasks_achieved = 0;  // ts
  std::uint32_t tasks_affected = 0;  // ta
};

class PursuerAgent {
 public:
  PursuerAgent(std::uint32_t id, const world::PlannerSettings& planner, std::uint64_t run_seed);

  std::uint32_t id() const { return id_; }
  const SkillCounters& skills() const { return skills_; }
  double processingDegree() const;  // ω_i
  std::int64_t evader() const { return evader_; }
  const std::vector<std::uint32_t>& group() const { return members_; }
  Planner& planner() { return *planner_; }

  void startEpisode(std::uint32_t episode);
  // The committed role: pursue `evader` with `members` (sorted, including this agent), or kNoGroup; and
  // the whole coalition, whose other members' moves the planner learns from (`planner.experience: peers`).
  void setRole(std::int64_t evader, std::vector<std::uint32_t> members,
               std::vector<coordinator::Group> coalition = {});
  // The intent for the tick whose state is `game`. Without a role: stay.
  world::Action decide(const world::Game& game, world::GeodesicDistances& distances);
  // After the tick: ta, ts (DESIGN §4) and the planner's reward; then the peers' moves of that tick, in
  // ascending evader and pursuer id, for the planner to learn from. Returns the reward (0 without a role).
  double observe(const world::Game& after, const world::TickReport& report,
                 world::GeodesicDistances& distances);
  // The role ended with no successor state (capture of its evader, end of the episode).
  void endRole();

  // In process: one memo of the situations for every pursuer (situation_cache.hpp); it must outlive this.
  void shareSituations(SituationCache* cache) { situations_ = cache; }

 private:
  // What a pursuer of `group` sees in `game` (its slot, guidance, spare or not); nullopt when its evader
  // or itself is off the grid or the evader has no free neighbour. The same for this agent and its peers.
  std::optional<PlannerInput> situationOf(const world::Game& game, std::uint32_t pursuer,
                                          const coordinator::Group& group,
                                          world::GeodesicDistances& distances);
  std::optional<PlannerInput> computeSituation(const world::Game& game, std::uint32_t pursuer,
                                               const coordinator::Group& group,
                                               world::GeodesicDistances& distances);
  // Eq. (8)'s reward for going from `from` to `to` with `slot` as target (the static geodesic distance).
  double rewardOf(Cell from, Cell to, Cell slot, bool refused, bool captured,
                  world::GeodesicDistances& distances) const;
  void learnFromPeers(const world::Game& after, const world::TickReport& report,
                      world::GeodesicDistances& distances);

  struct PeerSituation {
    std::uint32_t id;
    std::size_t group;  // in coalition_
    PlannerInput input;
  };

  std::uint32_t id_;
  world::PlannerSettings settings_;
  std::unique_ptr<Planner> planner_;
  world::Rng rng_;
  SkillCounters skills_;
  std::int64_t evader_ = kNoGroup;
  std::vector<std::uint32_t> members_;
  std::vector<coordinator::Group> coalition_;
  std::vector<PeerSituation> peers_;  // this tick's, when learning from peers
  SituationCache* situations_ = nullptr;
  std::optional<world::Cell> target_;  // this tick's capture slot
  world::Cell before_;
  int distance_before_ = 0;
};

class EvaderAgent {
 public:
  EvaderAgent(std::uint32_t id, world::EvaderPolicy policy, std::uint64_t run_seed);
  std::uint32_t id() const { return id_; }
  world::Action decide(const world::Game& game, world::GeodesicDistances& distances);

 private:
  std::uint32_t id_;
  world::EvaderPolicy policy_;
  world::Rng rng_;
};

}  // namespace pursuit::agents
