// Which intents the world takes (DESIGN §7): one for the current tick, from an agent on the grid, with a
// plausible report; the last tick's is ignored (it may cross the new state); any other is refused with a
// reason (the fixed phrase RefusalLog counts) and a detail. Private to the runtime; pure.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "pursuit/protocol/messages.hpp"
#include "pursuit/world/game.hpp"

namespace pursuit::runtime {

struct IntentCheck {
  enum class Verdict { kTake, kIgnore, kRefuse } verdict = Verdict::kTake;
  std::string_view reason;  // when refused
  std::string detail;
};

// For an intent of agent m.agent_id (of the scenario, live, with role `role`) while `game` awaits the
// intents of its current tick in episode `episode`.
IntentCheck checkIntent(const protocol::MoveIntentMsg& m, std::uint32_t episode, const world::Game& game,
                        world::Role role);

}  // namespace pursuit::runtime
