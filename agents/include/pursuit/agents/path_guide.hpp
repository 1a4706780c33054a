// Where a step towards a target leads (DESIGN §6): the first step of a geodesic shortest path. Far from the
// target the static geodesic field decides (agents are not obstacles there); within kLocalRadius the other
// agents count as obstacles, through a small breadth-first search, so that pursuers route around each other
// and around the evader on their final approach. Not thread-safe (uses the caller's distance cache).
#pragma once

#include <optional>

#include "pursuit/world/game.hpp"
#include "pursuit/world/geodesic.hpp"

namespace pursuit::agents {

using world::Action;
using world::Cell;

inline constexpr int kLocalRadius = 6;

struct Guidance {
  Action first_step = Action::kStay;  // kStay when on the target or when no path exists
  bool on_target = false;
  // Geodesic distance to the target along the path taken: around agents near the target, static beyond.
  int distance = 0;
  unsigned blocked_mask = 0;  // bit k: neighbour k (north, east, south, west) is blocked now
};

Guidance guideTowards(const world::Game& game, Cell self, Cell target, world::GeodesicDistances& distances);

}  // namespace pursuit::agents
