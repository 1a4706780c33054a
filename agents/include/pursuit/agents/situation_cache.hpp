// The situations of pursuers in one game (PursuerAgent's slot and guidance), each computed once however
// many agents ask: in process every pursuer that learns from its peers' moves (DESIGN §6) reads the same
// situation of each peer, and the members of a group share one capture-slot assignment. A pure memo: the
// same values as computing them again. Cleared when a game of another tick or digest is asked about.
// Not thread-safe: the thread that drives every agent sharing it.
#pragma once

#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "pursuit/agents/planner.hpp"
#include "pursuit/world/game.hpp"

namespace pursuit::agents {

class SituationCache {
 public:
  // The memo of `game`'s situation of `pursuer` in the group of `evader` with `members`, or null.
  const std::optional<PlannerInput>* situation(const world::Game& game, std::uint32_t pursuer,
                                               std::uint32_t evader,
                                               const std::vector<std::uint32_t>& members);
  void keepSituation(std::uint32_t pursuer, std::uint32_t evader, const std::vector<std::uint32_t>& members,
                     const std::optional<PlannerInput>& input);
  // The memo of the capture-slot assignment (assignCaptureSlots) of `members` around `evader`, or null.
  const std::vector<int>* assignment(const world::Game& game, std::uint32_t evader,
                                     const std::vector<std::uint32_t>& members);
  void keepAssignment(std::uint32_t evader, const std::vector<std::uint32_t>& members,
                      std::vector<int> slots);

 private:
  struct Situation {
    std::vector<std::uint32_t> members;
    std::optional<PlannerInput> input;
  };
  struct Assignment {
    std::vector<std::uint32_t> members;
    std::vector<int> slots;
  };
  void useGame(const world::Game& game);

  std::uint32_t tick_ = 0;
  std::uint64_t digest_ = 0;
  bool any_ = false;
  std::unordered_map<std::uint64_t, Situation> situations_;    // by pursuer << 32 | evader
  std::unordered_map<std::uint32_t, Assignment> assignments_;  // by evader
};

}  // namespace pursuit::agents
