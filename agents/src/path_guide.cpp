#include "pursuit/agents/path_guide.hpp"

#include <array>
#include <cstdlib>
#include <vector>

namespace pursuit::agents {
namespace {

// Distances to `target` inside the square of radius kLocalRadius + 2 around it, with agents as obstacles
// (except the cell of `self`, and the target itself, which may be occupied now and free next tick).
struct LocalStep {
  Action first_step;
  int distance;
};

std::optional<LocalStep> localFirstStep(const world::Game& game, Cell self, Cell target) {
  constexpr int kBox = kLocalRadius + 2;
  constexpr int kSide = 2 * kBox + 1;
  std::array<int, kSide * kSide> dist;
  dist.fill(-1);
  auto inBox = [&](Cell c) { return std::abs(c.x - target.x) <= kBox && std::abs(c.y - target.y) <= kBox; };
  auto at = [&](Cell c) -> int& { return dist[(c.y - target.y + kBox) * kSide + (c.x - target.x + kBox)]; };
  std::vector<Cell> queue{target};
  at(target) = 0;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const Cell c = queue[head];
    if (c == self) break;
    for (Cell n : world::neighbours(c)) {
      if (!inBox(n) || at(n) >= 0) continue;
      if (game.grid().isObstacle(n)) continue;
      if (!(n == self) && game.occupied(n)) continue;
      at(n) = at(c) + 1;
      queue.push_back(n);
    }
  }
  if (at(self) < 0) return std::nullopt;
  const auto around = world::neighbours(self);
  for (std::size_t k = 0; k < around.size(); ++k) {
    const Cell n = around[k];
    if (inBox(n) && at(n) >= 0 && at(n) == at(self) - 1 && (n == target || !game.occupied(n)))
      return LocalStep{world::kMoves[k], at(self)};
  }
  return std::nullopt;
}

}  // namespace

Guidance guideTowards(const world::Game& game, Cell self, Cell target, world::GeodesicDistances& distances) {
  Guidance g;
  const auto around = world::neighbours(self);
  for (std::size_t k = 0; k < around.size(); ++k)
    if (game.blocked(around[k])) g.blocked_mask |= 1u << k;
  g.distance = distances.distance(self, target);
  if (self == target) {
    g.on_target = true;
    return g;
  }
  if (g.distance >= world::GeodesicDistances::kUnreachable) return g;
  if (g.distance <= kLocalRadius) {
    if (auto step = localFirstStep(game, self, target)) {
      g.first_step = step->first_step;
      g.distance = step->distance;
      return g;
    }
  }
  // Static field: a neighbour one step closer, a free one first.
  std::optional<Action> any;
  for (std::size_t k = 0; k < around.size(); ++k) {
    if (game.grid().isObstacle(around[k])) continue;
    if (distances.distance(around[k], target) + 1 != g.distance) continue;
    if (!(g.blocked_mask & (1u << k))) {
      g.first_step = world::kMoves[k];
      return g;
    }
    if (!any) any = world::kMoves[k];
  }
  if (any) g.first_step = *any;
  return g;
}

}  // namespace pursuit::agents
