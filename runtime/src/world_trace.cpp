// The world's trace lines, from the game (see world_trace.hpp).
#include "world_trace.hpp"

#include <ostream>

#include "episode_metrics.hpp"
#include "pursuit/runtime/trace.hpp"

namespace pursuit::runtime {

std::int32_t groupOf(const std::map<std::uint32_t, std::int32_t>& groups, std::uint32_t id) {
  auto g = groups.find(id);
  return g == groups.end() ? -1 : g->second;
}

void TraceWriter::write(const world::Game& game, std::uint32_t episode, std::uint32_t task_epoch,
                        const std::map<std::uint32_t, std::int32_t>& groups, double omega, double reward) {
  if (!out_) return;
  TraceTick t{episode, game.tick(), task_epoch, omega, reward, 0.0, {}};
  double utility = 0;
  int evaders = 0;
  for (const world::Agent& a : game.agents()) {
    if (!a.active) continue;
    t.agents.push_back({a.id, static_cast<int>(a.role), a.pos.x, a.pos.y, groupOf(groups, a.id)});
    if (a.role != world::Role::kEvader) continue;
    utility += evaderUtility(game, a.pos);
    ++evaders;
  }
  t.evader_utility = evaders > 0 ? utility / evaders : 0.0;
  writeTraceLine(*out_, t);
  if (flush_) out_->flush();
}

}  // namespace pursuit::runtime
