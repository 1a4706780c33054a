// The world's roles, map and run settings from its scenario (see world_setup.hpp).
#include "world_setup.hpp"

#include "pursuit/world/scenario_description.hpp"

namespace pursuit::runtime {

std::map<std::uint32_t, world::Role> rolesOf(const world::Scenario& sc) {
  std::map<std::uint32_t, world::Role> roles;
  for (const auto& p : sc.pursuers) roles[p.id] = world::Role::kPursuer;
  for (const auto& e : sc.evaders) roles[e.id] = world::Role::kEvader;
  return roles;
}

std::vector<std::uint32_t> evaderIds(const world::Scenario& sc) {
  std::vector<std::uint32_t> ids;
  for (const auto& e : sc.evaders) ids.push_back(e.id);
  return ids;
}

protocol::GridMapMsg mapOf(const world::Scenario& sc, const WorldOptions& options,
                           std::uint64_t scenario_digest) {
  protocol::GridMapMsg map;
  map.width = static_cast<std::uint16_t>(sc.grid.width());
  map.height = static_cast<std::uint16_t>(sc.grid.height());
  map.cells = sc.grid.cells();
  map.scenario = sc.name.substr(0, 64);
  map.run_id = options.run_id;
  map.seed = options.seed;
  map.coalition = options.coalition;
  map.planner = sc.planner.kind;
  map.scenario_text = world::scenarioText(sc);
  map.scenario_digest = scenario_digest;
  return map;
}

RunResult runOf(const world::Scenario& sc, const WorldOptions& options) {
  RunResult run;
  run.scenario = sc.name;
  run.scenario_digest = world::scenarioDigest(sc);
  run.grid = {sc.grid.width(), sc.grid.height(), sc.grid.cells()};
  run.seed = options.seed;
  run.coalition = options.coalition;
  run.planner = sc.planner.kind;
  run.spawn = options.random_spawn ? "random" : "scenario";
  run.max_ticks = sc.episodes.max_ticks;
  return run;
}

}  // namespace pursuit::runtime
