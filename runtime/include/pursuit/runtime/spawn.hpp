// Start cells of an episode: the scenario's, or seeded random free cells (the same in every runtime).
#pragma once

#include <set>
#include <vector>

#include "pursuit/world/game.hpp"
#include "pursuit/world/scenario.hpp"

namespace pursuit::runtime {

// Every agent of the scenario, in ascending id; `random` draws distinct free cells from the stream of
// (seed, episode).
std::vector<world::Agent> spawnAgents(const world::Scenario& s, bool random, std::uint64_t seed,
                                      std::uint32_t episode);
// The same with the agents of `absent` off the grid (active = false): lost agents miss the episode (DESIGN
// §7). The others take the cells they would have had with everyone present (the draws do not depend on
// who is absent).
std::vector<world::Agent> spawnAgents(const world::Scenario& s, bool random, std::uint64_t seed,
                                      std::uint32_t episode, const std::set<std::uint32_t>& absent);

}  // namespace pursuit::runtime
