// The canonical description of a scenario (DESIGN §7, one run, one configuration): one "key: value" line
// per setting that changes the game, in a fixed order, so that processes started on several machines with
// their own copies of a scenario can tell whether they play the same one and, when not, name the
// difference. The name, the source file, the seed, the coalition method and the planner are not part of
// it: the world announces the run's seed, method and planner on their own (so that one scenario file
// serves the paper's pairing, YAMAM with Q-learning against AGR with `shortest`). Pure functions; any thread.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pursuit/world/scenario.hpp"

namespace pursuit::world {

// "grid: 80x80", "grid.cells: <digest>", "pursuer 0: 2,3", "evader 100: 15,15 required 4 policy flee:0.8",
// "coalition.solver: exact", "planner.alpha: 0.1", ... Doubles print exactly (shortest round trip).
std::vector<std::string> describeScenario(const Scenario& scenario);
// The lines joined by '\n' (what GridMap.scenario_text carries).
std::string scenarioText(const Scenario& scenario);
// 64-bit FNV-1a of scenarioText().
std::uint64_t scenarioDigest(const Scenario& scenario);
std::uint64_t scenarioDigest(const std::string& text);
// The settings in which `theirs` (another process's description text) differs from `ours`, one line per
// key: "planner.alpha: 0.2 here, 0.1 in the world's" (up to `limit` lines, then "... and N more").
std::vector<std::string> scenarioDifferences(const Scenario& ours, const std::string& theirs,
                                             const std::string& their_name, std::size_t limit = 5);

}  // namespace pursuit::world
