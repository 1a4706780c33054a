// The world's checks of an intent (see intent_check.hpp).
#include "intent_check.hpp"

namespace pursuit::runtime {

namespace {
IntentCheck refused(std::string_view reason, std::string detail) {
  return {IntentCheck::Verdict::kRefuse, reason, std::move(detail)};
}
}  // namespace

IntentCheck checkIntent(const protocol::MoveIntentMsg& m, std::uint32_t episode, const world::Game& game,
                        world::Role role) {
  const std::string agent = "agent " + std::to_string(m.agent_id);
  if (m.episode != episode || m.tick != game.tick()) {
    const std::string where = agent + ", tick " + std::to_string(m.tick);
    if (m.episode > episode || (m.episode == episode && m.tick > game.tick()))
      return refused("an intent for a future tick", where);
    if (m.episode < episode || m.tick + 1 < game.tick())  // the last tick's may cross the new state
      return refused("an intent for a past tick", where + " (now " + std::to_string(game.tick()) + ")");
    return {IntentCheck::Verdict::kIgnore, {}, {}};
  }
  const int k = game.indexOf(m.agent_id);
  if (k < 0 || !game.agents()[static_cast<std::size_t>(k)].active)
    return refused("an intent from an agent not on the grid", agent);
  if (m.played && !(m.omega >= 0.1 && m.omega <= 1.0))
    return refused("an intent with omega outside [0.1, 1]", agent + ", omega " + std::to_string(m.omega));
  if (role == world::Role::kEvader && (m.played || m.group != -1))
    return refused("an evader's intent reporting a pursuer's role", "evader " + std::to_string(m.agent_id));
  return {};
}

}  // namespace pursuit::runtime
