// The intents of the awaited tick (see tick_intents.hpp).
#include "tick_intents.hpp"

namespace pursuit::runtime {

TickIntents::Added TickIntents::add(const protocol::MoveIntentMsg& m) {
  auto [it, fresh] = intents_.emplace(m.agent_id, m);
  if (fresh) return Added::kFresh;
  return it->second.action == m.action ? Added::kRepeated : Added::kConflicting;
}

bool TickIntents::complete(const world::Game& game, const WorldRoster& roster) const {
  for (const world::Agent& a : game.agents())
    if (a.active && roster.live(a.id) && !intents_.count(a.id)) return false;
  return true;
}

TickIntents::Moves TickIntents::moves(const world::Game& game, const WorldRoster& roster) const {
  Moves out{std::vector<world::Action>(game.agents().size(), world::Action::kStay), 0};
  for (std::size_t k = 0; k < game.agents().size(); ++k) {
    const world::Agent& a = game.agents()[k];
    if (!a.active) continue;
    auto it = intents_.find(a.id);
    if (it != intents_.end())
      out.actions[k] = static_cast<world::Action>(it->second.action);
    else if (roster.live(a.id))
      ++out.missing;  // a lost agent's stay is not a missed deadline
  }
  return out;
}

std::optional<std::map<std::uint32_t, std::vector<std::uint32_t>>> TickIntents::fullTickGroups(
    const world::Game& game, const WorldRoster& roster) const {
  std::map<std::uint32_t, std::vector<std::uint32_t>> members;
  bool any = false;
  for (const world::Agent& a : game.agents()) {
    if (!a.active || a.role != world::Role::kPursuer || !roster.live(a.id)) continue;
    auto in = intents_.find(a.id);
    if (in == intents_.end()) return std::nullopt;  // not a full tick
    if (in->second.group >= 0) members[static_cast<std::uint32_t>(in->second.group)].push_back(a.id);
    any = true;
  }
  if (!any) return std::nullopt;  // no pursuer left on the grid: what was played stays recorded
  return members;
}

}  // namespace pursuit::runtime
