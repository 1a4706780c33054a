// The intents the world holds for the tick it awaits (DESIGN §3, §7): at most one per agent, and what they
// say together — whether every live agent on the grid answered, the actions of the tick (stay for a
// missing one), the groups of a full tick. Private to the runtime; owned by the world's thread.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "pursuit/world/game.hpp"
#include "world_roster.hpp"

namespace pursuit::runtime {

class TickIntents {
 public:
  enum class Added { kFresh, kRepeated, kConflicting };  // kConflicting: a second one with another action
  Added add(const protocol::MoveIntentMsg& m);
  void erase(std::uint32_t id) { intents_.erase(id); }
  void clear() { intents_.clear(); }
  const std::map<std::uint32_t, protocol::MoveIntentMsg>& all() const { return intents_; }

  // Every agent on the grid that the roster holds live has answered.
  bool complete(const world::Game& game, const WorldRoster& roster) const;
  struct Moves {
    std::vector<world::Action> actions;  // in game.agents() order: each intent's, stay for the others
    std::uint64_t missing = 0;           // live agents on the grid without an intent
  };
  Moves moves(const world::Game& game, const WorldRoster& roster) const;
  // Evader → its pursuers, when every live pursuer on the grid answered and some is on it; else nullopt.
  std::optional<std::map<std::uint32_t, std::vector<std::uint32_t>>> fullTickGroups(
      const world::Game& game, const WorldRoster& roster) const;

 private:
  std::map<std::uint32_t, protocol::MoveIntentMsg> intents_;  // by agent
};

}  // namespace pursuit::runtime
