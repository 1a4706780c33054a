// Start cells of an episode: the scenario's, or seeded random free cells (the same in every runtime).
#pragma once

#include <vector>

#include "pursuit/world/game.hpp"
#include "pursuit/world/scenario.hpp"

namespace pursuit::runtime {

// Every agent of the scenario, in ascending id; `random` draws distinct free cells from the stream of
// (seed, episode).
std::vector<world::Agent> spawnAgents(const world::Scenario& s, bool random, std::uint64_t seed, std::uint32_t episode);

}  // namespace pursuit::runtime
