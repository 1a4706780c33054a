#include "pursuit/runtime/spawn.hpp"

#include <algorithm>

#include "pursuit/world/rng.hpp"

namespace pursuit::runtime {
namespace {
constexpr std::uint64_t kSpawnStream = 0x5350415700000000ULL;  // seeds of the random-spawn draws
}  // namespace

std::vector<world::Agent> spawnAgents(const world::Scenario& s, bool random, std::uint64_t seed,
                                      std::uint32_t episode) {
  std::vector<world::Agent> agents;
  for (const auto& p : s.pursuers) agents.push_back(world::Agent{p.id, world::Role::kPursuer, p.start, true});
  for (const auto& e : s.evaders) agents.push_back(world::Agent{e.id, world::Role::kEvader, e.start, true});
  std::sort(agents.begin(), agents.end(),
            [](const world::Agent& a, const world::Agent& b) { return a.id < b.id; });
  if (!random) return agents;
  world::Rng rng(world::deriveSeed(seed, kSpawnStream + episode));
  std::vector<int> free_cells;
  for (int i = 0; i < s.grid.cellCount(); ++i)
    if (!s.grid.isObstacle(s.grid.cellAt(i))) free_cells.push_back(i);
  for (world::Agent& a : agents) {  // distinct cells, drawn in ascending agent id
    const std::uint32_t k = rng.below(static_cast<std::uint32_t>(free_cells.size()));
    a.pos = s.grid.cellAt(free_cells[k]);
    free_cells[k] = free_cells.back();
    free_cells.pop_back();
  }
  return agents;
}

std::vector<world::Agent> spawnAgents(const world::Scenario& s, bool random, std::uint64_t seed,
                                      std::uint32_t episode, const std::set<std::uint32_t>& absent) {
  std::vector<world::Agent> agents = spawnAgents(s, random, seed, episode);
  for (world::Agent& a : agents)
    if (absent.count(a.id)) a.active = false;
  return agents;
}

}  // namespace pursuit::runtime
