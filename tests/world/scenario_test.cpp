// Scenario loading and validation (DESIGN §8): valid inputs, defaults, and one error per kind of mistake.
#include "pursuit/world/scenario.hpp"

#include <gtest/gtest.h>

#include <string>

#include "pursuit/world/geodesic.hpp"

namespace {
namespace w = pursuit::world;

const std::string kSource = "inline-test.yaml";

// A small valid scenario; the tests below change one piece of it.
const std::string kGrid = "grid: {width: 5, height: 4}\n";
const std::string kAgents =
    "pursuers:\n"
    "  - {id: 0, x: 0, y: 0}\n"
    "  - {id: 1, x: 1, y: 0}\n"
    "evaders:\n"
    "  - {id: 7, x: 4, y: 3}\n";

w::Scenario parseOk(const std::string& yaml) {
  auto result = w::parseScenario(yaml, kSource);
  EXPECT_TRUE(result.ok()) << (result.ok() ? "" : result.error().message);
  return result.ok() ? std::move(result).value() : w::Scenario{};
}

// The error message for `yaml`, which must be rejected and name the source and `key`.
void expectError(const std::string& yaml, const std::string& key, const std::string& detail = "") {
  const auto result = w::parseScenario(yaml, kSource);
  ASSERT_FALSE(result.ok()) << "accepted:\n" << yaml;
  const std::string& message = result.error().message;
  EXPECT_NE(message.find(kSource), std::string::npos) << message;
  EXPECT_NE(message.find(key), std::string::npos) << "expected key '" << key << "' in: " << message;
  if (!detail.empty()) {
    EXPECT_NE(message.find(detail), std::string::npos) << message;
  }
}

// ---- valid scenarios -----------------------------------------------------------------------------

TEST(ScenarioParse, MinimalScenarioWithDefaults) {
  const w::Scenario s = parseOk(kGrid + kAgents);
  EXPECT_EQ(s.source, kSource);
  EXPECT_EQ(s.name, "scenario");
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.grid.width(), 5);
  EXPECT_EQ(s.grid.height(), 4);
  EXPECT_EQ(s.grid.obstacleCount(), 0);
  ASSERT_EQ(s.pursuers.size(), 2u);
  EXPECT_EQ(s.pursuers[1].id, 1u);
  EXPECT_EQ(s.pursuers[1].start.x, 1);
  EXPECT_EQ(s.pursuers[1].start.y, 0);
  ASSERT_EQ(s.evaders.size(), 1u);
  EXPECT_EQ(s.evaders[0].id, 7u);
  EXPECT_EQ(s.evaders[0].start.x, 4);
  EXPECT_EQ(s.evaders[0].start.y, 3);
  EXPECT_EQ(s.evaders[0].required, 4u);
  EXPECT_EQ(s.evaders[0].policy.kind, w::EvaderPolicy::Kind::kFlee);
  EXPECT_DOUBLE_EQ(s.evaders[0].policy.flee_probability, 1.0);
  EXPECT_EQ(s.episodes.life, 300u);
  EXPECT_EQ(s.episodes.max_ticks, 1000u);
  EXPECT_EQ(s.coalition.method, "yamam");
  EXPECT_EQ(s.coalition.solver, "exact");
  EXPECT_EQ(s.planner.kind, "qlearning");
  EXPECT_DOUBLE_EQ(s.planner.alpha, 0.1);
  EXPECT_DOUBLE_EQ(s.planner.gamma, 0.9);
  EXPECT_DOUBLE_EQ(s.planner.epsilon_start, 0.2);
  EXPECT_DOUBLE_EQ(s.planner.epsilon_end, 0.01);
  EXPECT_EQ(s.planner.experience, "peers");
}

TEST(ScenarioParse, SettingsAreRead) {
  const w::Scenario s = parseOk("name: small\nseed: 42\n" + kGrid +
                                "pursuers:\n  - {id: 3, x: 2, y: 2}\n  - {id: 1, x: 0, y: 0}\n"
                                "evaders:\n  - {id: 9, x: 4, y: 3, required: 2, policy: random}\n"
                                "coalition: {method: agr, solver: enumerate, weights: {omega: 2, dist: 0, "
                                "tying: 1}, tying: {y1: 0.2}}\n"
                                "planner: {kind: greedy, alpha: 0.5, experience: own, epsilon: {start: 0.3, "
                                "end: 0.1, decay: 0.5}, rewards: {capture: 7}}\n"
                                "episodes: {max_ticks: 50, life: 20}\n");
  EXPECT_EQ(s.name, "small");
  EXPECT_EQ(s.seed, 42u);
  ASSERT_EQ(s.pursuers.size(), 2u);
  EXPECT_EQ(s.pursuers[0].id, 1u);  // sorted by id
  EXPECT_EQ(s.pursuers[1].id, 3u);
  EXPECT_EQ(s.evaders[0].required, 2u);
  EXPECT_EQ(s.evaders[0].policy.kind, w::EvaderPolicy::Kind::kRandom);
  EXPECT_EQ(s.coalition.method, "agr");
  EXPECT_EQ(s.coalition.solver, "enumerate");
  EXPECT_DOUBLE_EQ(s.coalition.weight_omega, 2.0);
  EXPECT_DOUBLE_EQ(s.coalition.weight_dist, 0.0);
  EXPECT_DOUBLE_EQ(s.coalition.tying_step, 0.2);
  EXPECT_DOUBLE_EQ(s.coalition.tying_first, 0.3);  // untouched default
  EXPECT_EQ(s.planner.kind, "greedy");
  EXPECT_DOUBLE_EQ(s.planner.alpha, 0.5);
  EXPECT_DOUBLE_EQ(s.planner.epsilon_decay, 0.5);
  EXPECT_EQ(s.planner.experience, "own");
  EXPECT_DOUBLE_EQ(s.planner.reward_capture, 7.0);
  EXPECT_DOUBLE_EQ(s.planner.reward_refused, -0.5);  // untouched default
  EXPECT_EQ(s.episodes.max_ticks, 50u);
  EXPECT_EQ(s.episodes.life, 20u);
}

TEST(ScenarioParse, AsciiMap) {
  const w::Scenario s = parseOk(
      "grid:\n  width: 5\n  height: 4\n  map: |\n    ..#..\n    .....\n    ##...\n    .....\n" + kAgents);
  EXPECT_EQ(s.grid.obstacleCount(), 3);
  EXPECT_TRUE(s.grid.isObstacle({2, 0}));
  EXPECT_TRUE(s.grid.isObstacle({0, 2}));
  EXPECT_TRUE(s.grid.isObstacle({1, 2}));
  EXPECT_FALSE(s.grid.isObstacle({2, 2}));
}

TEST(ScenarioParse, ObstacleRectangles) {
  const w::Scenario s =
      parseOk("grid: {width: 5, height: 4, obstacles: [{x: 2, y: 1, w: 3, h: 2}]}\n" + kAgents);
  EXPECT_EQ(s.grid.obstacleCount(), 6);  // x 2..4, y 1..2
  EXPECT_TRUE(s.grid.isObstacle({2, 1}));
  EXPECT_TRUE(s.grid.isObstacle({4, 2}));
  EXPECT_FALSE(s.grid.isObstacle({1, 1}));
  EXPECT_FALSE(s.grid.isObstacle({2, 3}));
}

// ---- bad scenarios ----------------------------------------------------------------------------------

TEST(ScenarioErrors, NotYaml) {
  expectError("grid: {width: 5, height: [4\n", "", "not valid YAML");
  expectError("just a string\n", "", "mapping");
}

TEST(ScenarioErrors, Grid) {
  expectError(kAgents, "'grid'", "missing");
  expectError("grid: {width: 0, height: 4}\n" + kAgents, "grid.width", "out of range");
  expectError("grid: {height: 4}\n" + kAgents, "grid.width", "missing");
  expectError("grid: {width: five, height: 4}\n" + kAgents, "grid.width", "integer");
  expectError("grid: {width: 2000, height: 2000}\n" + kAgents, "'grid'", "cells");
  // The largest map the wire carries: 1048576 cells, sides of at most 32768 (int16 positions).
  expectError("grid: {width: 1024, height: 1025}\n" + kAgents, "'grid'",
              "1024x1025 has more than 1048576 cells, the largest map the wire carries");
  expectError("grid: {width: 32769, height: 1}\n" + kAgents, "grid.width",
              "'32769' is out of range [1, 32768]");
  expectError("grid: {width: 8, height: 32769}\n" + kAgents, "grid.height", "'32769' is out of range");
  EXPECT_TRUE(w::parseScenario("grid: {width: 256, height: 256}\n" + kAgents, kSource).ok());
  EXPECT_TRUE(w::parseScenario("grid: {width: 1024, height: 1024}\n" + kAgents, kSource).ok());
  EXPECT_TRUE(w::parseScenario("grid: {width: 32768, height: 32}\n" + kAgents, kSource).ok());
}

// The largest grid as an ASCII map of 1024 rows (about 1 MB of YAML, as bench/scale_scenario.py writes).
TEST(ScenarioLoad, AMapOf1024RowsLoadsWhole) {
  std::string yaml = "grid:\n  width: 1024\n  height: 1024\n  map: |\n";
  int obstacles = 0;
  for (int y = 0; y < 1024; ++y) {
    yaml += "    ";
    for (int x = 0; x < 1024; ++x) {
      const bool wall = (x * 7 + y * 13) % 11 == 0 && x + y > 4;
      obstacles += wall;
      yaml += wall ? '#' : '.';
    }
    yaml += '\n';
  }
  const w::Scenario s = parseOk(yaml + kAgents);
  ASSERT_EQ(s.grid.width(), 1024);
  ASSERT_EQ(s.grid.height(), 1024);
  int seen = 0;
  for (auto c : s.grid.cells()) seen += c != 0;
  EXPECT_EQ(seen, obstacles);
  EXPECT_TRUE(s.grid.isObstacle({1023 - 2, 1}) == ((1021 * 7 + 13) % 11 == 0));
}

TEST(ScenarioErrors, Map) {
  const std::string head = "grid:\n  width: 5\n  height: 4\n  map: |\n";
  expectError(head + "    .....\n    ....\n    .....\n    .....\n" + kAgents, "grid.map row 1",
              "has 4 cells");
  expectError(head + "    ..x..\n    .....\n    .....\n    .....\n" + kAgents, "grid.map row 0", "'x'");
  expectError(head + "    .....\n    .....\n    .....\n    .....\n    .....\n" + kAgents, "grid.map",
              "more than 4");
  expectError(head + "    .....\n    .....\n" + kAgents, "grid.map", "has 2 rows");
}

TEST(ScenarioErrors, RectangleOutsideTheGrid) {
  expectError("grid: {width: 5, height: 4, obstacles: [{x: 3, y: 0, w: 3, h: 1}]}\n" + kAgents,
              "grid.obstacles[0].w");
  expectError(
      "grid: {width: 5, height: 4, obstacles: [{x: 0, y: 0, w: 1, h: 1}, {x: 0, y: 4, w: 1, h: 1}]}\n" +
          kAgents,
      "grid.obstacles[1].y");
  expectError("grid: {width: 5, height: 4, obstacles: [{x: 0, y: 0, w: 1}]}\n" + kAgents,
              "grid.obstacles[0].h", "missing");
}

TEST(ScenarioErrors, AgentIdsAndCells) {
  expectError(kGrid + "pursuers:\n  - {id: 3, x: 0, y: 0}\nevaders:\n  - {id: 3, x: 4, y: 3}\n",
              "evaders[0].id", "used by another agent");
  expectError(
      kGrid + "pursuers:\n  - {id: 0, x: 0, y: 0}\n  - {x: 1, y: 0}\nevaders:\n  - {id: 7, x: 4, y: 3}\n",
      "pursuers[1].id", "missing");
  expectError("grid: {width: 5, height: 4, obstacles: [{x: 0, y: 0, w: 1, h: 1}]}\n" + kAgents, "pursuers[0]",
              "obstacle");
  expectError(kGrid + "pursuers:\n  - {id: 0, x: 4, y: 3}\nevaders:\n  - {id: 7, x: 4, y: 3}\n", "evaders[0]",
              "taken by another agent");
  expectError(kGrid + "pursuers:\n  - {id: 0, x: 5, y: 0}\nevaders:\n  - {id: 7, x: 4, y: 3}\n",
              "pursuers[0].x", "out of range");
  expectError(kGrid + "pursuers:\n  - {id: 0, x: 0, y: 4}\nevaders:\n  - {id: 7, x: 4, y: 3}\n",
              "pursuers[0].y", "out of range");
  expectError(kGrid + "pursuers:\n  - {id: 0, x: -1, y: 0}\nevaders:\n  - {id: 7, x: 4, y: 3}\n",
              "pursuers[0].x", "out of range");
  expectError(kGrid + "pursuers:\n  - {id: 0, x: 0}\nevaders:\n  - {id: 7, x: 4, y: 3}\n", "pursuers[0].y",
              "missing");
}

TEST(ScenarioErrors, AgentLists) {
  expectError(kGrid + "pursuers: []\nevaders:\n  - {id: 7, x: 4, y: 3}\n", "'pursuers'", "non-empty");
  expectError(kGrid + "pursuers:\n  - {id: 0, x: 0, y: 0}\n", "'evaders'", "missing");
  expectError(kGrid + "pursuers:\n  - {id: 0, x: 0, y: 0, required: 2}\nevaders:\n  - {id: 7, x: 4, y: 3}\n",
              "pursuers[0].required", "unknown key");
}

TEST(ScenarioErrors, EvaderSettings) {
  expectError(kGrid + "pursuers:\n  - {id: 0, x: 0, y: 0}\nevaders:\n  - {id: 7, x: 4, y: 3, required: 0}\n",
              "evaders[0].required", "out of range");
  expectError(kGrid + "pursuers:\n  - {id: 0, x: 0, y: 0}\nevaders:\n  - {id: 7, x: 4, y: 3, policy: run}\n",
              "evaders[0].policy", "'run'");
  expectError(
      kGrid + "pursuers:\n  - {id: 0, x: 0, y: 0}\nevaders:\n  - {id: 7, x: 4, y: 3, policy: \"flee:1.5\"}\n",
      "evaders[0].policy", "flee:1.5");
}

TEST(ScenarioErrors, UnknownKeys) {
  expectError(kGrid + "pursuer:\n  - {id: 0, x: 0, y: 0}\n" + kAgents, "'pursuer'", "unknown key");
  expectError(kGrid + kAgents + "episodes: {max_tick: 5}\n", "episodes.max_tick", "unknown key");
  expectError("grid: {width: 5, height: 4, depth: 2}\n" + kAgents, "grid.depth", "unknown key");
}

TEST(ScenarioErrors, Settings) {
  expectError(kGrid + kAgents + "coalition: {method: greedy}\n", "coalition.method", "'greedy'");
  expectError(kGrid + kAgents + "coalition: {solver: fast}\n", "coalition.solver", "'fast'");
  expectError(kGrid + kAgents + "coalition: {weights: {omega: 0, dist: 0, tying: 0}}\n", "coalition.weights",
              "positive");
  expectError(kGrid + kAgents + "planner: {kind: astar}\n", "planner.kind", "'astar'");
  expectError(kGrid + kAgents + "planner: {alpha: 1.5}\n", "planner.alpha", "out of range");
  expectError(kGrid + kAgents + "planner: {experience: all}\n", "planner.experience", "'all'");
  expectError(kGrid + kAgents + "planner: {epsilon: {start: 0.1, end: 0.2}}\n", "planner.epsilon.end",
              "larger than");
  expectError(kGrid + kAgents + "episodes: {max_ticks: 0}\n", "episodes.max_ticks", "out of range");
  expectError(kGrid + kAgents + "episodes: {life: 0}\n", "episodes.life", "out of range");
  expectError(kGrid + kAgents + "seed: -3\n", "'seed'", "out of range");
}

// ---- files ------------------------------------------------------------------------------------------

TEST(ScenarioFile, MissingFileNamesThePath) {
  const std::string path = "/nonexistent-dir/no-such-scenario.yaml";
  const auto result = w::loadScenarioFile(path);
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.error().message.find(path), std::string::npos) << result.error().message;
}

TEST(ScenarioFile, PaperScenario) {
  const std::string path = PURSUIT_SOURCE_DIR "/scenarios/paper.yaml";
  const auto result = w::loadScenarioFile(path);
  ASSERT_TRUE(result.ok()) << result.error().message;
  const w::Scenario& s = result.value();
  EXPECT_EQ(s.source, path);
  EXPECT_EQ(s.grid.width(), 80);
  EXPECT_EQ(s.grid.height(), 80);
  EXPECT_EQ(s.pursuers.size(), 10u);
  ASSERT_EQ(s.evaders.size(), 2u);
  for (const w::EvaderSpec& e : s.evaders) {
    EXPECT_EQ(e.required, 4u);
    EXPECT_EQ(e.policy.kind, w::EvaderPolicy::Kind::kFlee);
    EXPECT_DOUBLE_EQ(e.policy.flee_probability, 0.8);
    EXPECT_EQ(w::formatEvaderPolicy(e.policy), "flee:0.8");
  }
  const double share = static_cast<double>(s.grid.obstacleCount()) / s.grid.cellCount();
  EXPECT_GE(share, 0.05);
  EXPECT_LE(share, 0.08);

  // Every free cell is reachable from every other: all free cells reach one free cell.
  w::GeodesicDistances distances(s.grid);
  const w::Cell origin = s.pursuers[0].start;
  int free_cells = 0;
  for (int i = 0; i < s.grid.cellCount(); ++i) {
    const w::Cell c = s.grid.cellAt(i);
    if (s.grid.isObstacle(c)) continue;
    ++free_cells;
    EXPECT_LT(distances.distance(c, origin), w::GeodesicDistances::kUnreachable)
        << "(" << c.x << ", " << c.y << ") is cut off";
  }
  EXPECT_EQ(free_cells + s.grid.obstacleCount(), 6400);
}

}  // namespace
