#include "pursuit/agents/situation_cache.hpp"

namespace pursuit::agents {

void SituationCache::useGame(const world::Game& game) {
  if (any_ && game.tick() == tick_ && game.digest() == digest_) return;
  situations_.clear();
  assignments_.clear();
  tick_ = game.tick();
  digest_ = game.digest();
  any_ = true;
}

const std::optional<PlannerInput>* SituationCache::situation(const world::Game& game, std::uint32_t pursuer,
                                                             std::uint32_t evader,
                                                             const std::vector<std::uint32_t>& members) {
  useGame(game);
  auto it = situations_.find(std::uint64_t{pursuer} << 32 | evader);
  return it != situations_.end() && it->second.members == members ? &it->second.input : nullptr;
}

void SituationCache::keepSituation(std::uint32_t pursuer, std::uint32_t evader,
                                   const std::vector<std::uint32_t>& members,
                                   const std::optional<PlannerInput>& input) {
  situations_.insert_or_assign(std::uint64_t{pursuer} << 32 | evader, Situation{members, input});
}

const std::vector<int>* SituationCache::assignment(const world::Game& game, std::uint32_t evader,
                                                   const std::vector<std::uint32_t>& members) {
  useGame(game);
  auto it = assignments_.find(evader);
  return it != assignments_.end() && it->second.members == members ? &it->second.slots : nullptr;
}

void SituationCache::keepAssignment(std::uint32_t evader, const std::vector<std::uint32_t>& members,
                                    std::vector<int> slots) {
  assignments_.insert_or_assign(evader, Assignment{members, std::move(slots)});
}

}  // namespace pursuit::agents
