// Scenarios (DESIGN §8): the grid, the agents and every setting of a run, loaded from YAML and validated
// in one place. Errors name the file, the key and the bad value. Pure functions; any thread.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "pursuit/core/result.hpp"
#include "pursuit/world/evader_policy.hpp"
#include "pursuit/world/grid.hpp"

namespace pursuit::world {

// The largest grid is the largest map the wire carries (idl/pursuit.idl GridMap, protocol::bounds::kMapCells
// and kMapSide): at most 1048576 cells, each side at most 32768 cells (AgentPose.x and y are int16).
inline constexpr int kMaxGridCells = 1048576;
inline constexpr int kMaxGridSide = 32768;
inline constexpr int kMaxAgents = 4096;  // WorldState.agents bound on the wire

struct PursuerSpec {
  std::uint32_t id = 0;
  Cell start;
};

struct EvaderSpec {
  std::uint32_t id = 0;
  Cell start;
  std::uint32_t required = 4;  // Ψ: pursuers its capture task needs
  EvaderPolicy policy;
};

struct CoalitionSettings {
  std::string method = "yamam";  // yamam | agr
  std::string solver = "exact";  // exact | enumerate (the yamam optimum either way)
  double weight_omega = 1.0;     // η1
  double weight_dist = 1.0;      // η2
  double weight_tying = 1.0;     // η3
  double tying_step = 0.1;       // Y1 of eq. (3)
  double tying_first = 0.3;      // Y2 of eq. (3)
};

struct PlannerSettings {
  std::string kind = "qlearning";  // qlearning | shortest | greedy
  double alpha = 0.1;              // learning rate of eq. (8)
  double gamma = 0.9;              // discount of eq. (8)
  double epsilon_start = 0.2;      // exploration in the first episode
  double epsilon_end = 0.01;       // floor of the exploration
  double epsilon_decay = 0.8;      // factor per episode
  double initial_q = 10.0;         // start value of every (state, action) when `start` is flat
  // "shortest": each (state, action) starts at its value under the shortest-path policy and the rewards
  // below (DESIGN §6), so that learning starts from the baseline; "flat": initial_q everywhere.
  std::string start = "shortest";
  // "peers": a pursuer also learns from every other pursuer's moves, read from the world state (DESIGN §6,
  // no message, the same in every runtime); "own": from its own moves only.
  std::string experience = "peers";
  double reward_tick = -0.01;
  double reward_refused = -0.5;
  double reward_capture = 5.0;
};

struct EpisodeSettings {
  std::uint32_t max_ticks = 1000;
  std::uint32_t life = 300;  // ticks before a task's coalition is formed anew
};

struct Scenario {
  std::string name;
  std::string source;  // the file it came from, for messages
  std::uint64_t seed = 1;
  Grid grid{1, 1};
  std::vector<PursuerSpec> pursuers;  // ascending id
  std::vector<EvaderSpec> evaders;    // ascending id
  CoalitionSettings coalition;
  PlannerSettings planner;
  EpisodeSettings episodes;
};

Result<Scenario> loadScenarioFile(const std::string& path);
// `source` names the text in error messages.
Result<Scenario> parseScenario(std::string_view yaml, const std::string& source);

}  // namespace pursuit::world
