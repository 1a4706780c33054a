// What the world derives from its scenario and options before the first tick: the roles of the agents,
// the map it publishes, the run's settings as results.json records them. Private to the runtime; pure.
#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include "pursuit/protocol/messages.hpp"
#include "pursuit/runtime/results.hpp"
#include "pursuit/runtime/world_server.hpp"

namespace pursuit::runtime {

std::map<std::uint32_t, world::Role> rolesOf(const world::Scenario& sc);
std::vector<std::uint32_t> evaderIds(const world::Scenario& sc);
// The map with the run's configuration (seed, coalition, scenario description and digest).
protocol::GridMapMsg mapOf(const world::Scenario& sc, const WorldOptions& options,
                           std::uint64_t scenario_digest);
// A RunResult with the run's settings and no episode yet.
RunResult runOf(const world::Scenario& sc, const WorldOptions& options);

}  // namespace pursuit::runtime
