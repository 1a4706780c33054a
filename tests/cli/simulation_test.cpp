// The in-process runtime: determinism, the results.json contract and the metrics' invariants.
#include "pursuit/cli/simulation.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "../fixtures/paper_scenario.hpp"

namespace cli = pursuit::cli;
namespace w = pursuit::world;

namespace {

w::Scenario paper() { return pursuit::testing::paperScenario(); }

std::vector<std::uint64_t> digests(const cli::RunResult& r) {
  std::vector<std::uint64_t> out;
  for (const auto& e : r.episodes) out.push_back(e.digest);
  return out;
}

}  // namespace

TEST(Simulation, SameSeedSameDigests) {
  const w::Scenario s = paper();
  for (const char* method : {"yamam", "agr"}) {
    for (bool random_spawn : {false, true}) {
      cli::SimOptions o{method, 3, 11, random_spawn};
      const auto a = cli::runSimulation(s, o, nullptr).value();
      const auto b = cli::runSimulation(s, o, nullptr).value();
      EXPECT_EQ(digests(a), digests(b)) << method << " random " << random_spawn;
      EXPECT_EQ(cli::toJson(a).dump(), cli::toJson(b).dump());
    }
  }
}

TEST(Simulation, OtherSeedOtherTrajectory) {
  const w::Scenario s = paper();
  const auto a = cli::runSimulation(s, {"yamam", 2, 1, true}, nullptr).value();
  const auto b = cli::runSimulation(s, {"yamam", 2, 2, true}, nullptr).value();
  EXPECT_NE(digests(a), digests(b));
}

// Learning from the peers' moves changes what the pursuers do within two episodes, so the sim = DDS digest
// tests (integration/run_dds.sh, on scenarios/paper.yaml with `experience: peers`) would see it go wrong.
TEST(Simulation, PeerExperienceChangesTheTrajectories) {
  w::Scenario peers = paper();
  ASSERT_EQ(peers.planner.kind, "qlearning");
  ASSERT_EQ(peers.planner.experience, "peers");
  w::Scenario own = peers;
  own.planner.experience = "own";
  const cli::SimOptions o{"yamam", 2, 7, false};
  EXPECT_NE(digests(cli::runSimulation(peers, o, nullptr).value()),
            digests(cli::runSimulation(own, o, nullptr).value()));
}

TEST(Simulation, ResultsFollowTheContract) {
  w::Scenario s = paper();
  s.planner.kind = "shortest";
  std::ostringstream trace;
  const auto run = cli::runSimulation(s, {"yamam", 4, 7, false}, &trace).value();
  const nlohmann::json j = cli::toJson(run);
  for (const char* key : {"scenario", "seed", "coalition", "planner", "episodes", "summary", "epochs"})
    EXPECT_TRUE(j.contains(key)) << key;
  ASSERT_EQ(j["episodes"].size(), 4u);
  std::size_t ticks = 0;
  for (const auto& e : j["episodes"]) {
    for (const char* key : {"episode", "ticks", "capture_times", "captured", "mean_omega", "mean_reward",
                            "mean_evader_utility", "refused_moves", "digest"})
      EXPECT_TRUE(e.contains(key)) << key;
    EXPECT_EQ(e["digest"].get<std::string>().size(), 16u);
    EXPECT_EQ(e["capture_times"].size(), 2u);
    EXPECT_TRUE(e["capture_times"].contains("100"));
    int captured = 0;
    for (const auto& [id, t] : e["capture_times"].items()) {
      if (t.is_null()) continue;
      ++captured;
      EXPECT_LE(t.get<int>(), e["ticks"].get<int>());
    }
    EXPECT_EQ(captured, e["captured"].get<int>());
    EXPECT_GE(e["mean_omega"].get<double>(), 0.1);
    EXPECT_LE(e["mean_omega"].get<double>(), 1.0);
    EXPECT_GE(e["mean_evader_utility"].get<double>(), 0.0);
    EXPECT_LE(e["mean_evader_utility"].get<double>(), 1.0);
    ticks += e["ticks"].get<std::size_t>() + 1;  // one trace line per tick, and the start
  }
  const std::string lines = trace.str();
  EXPECT_EQ(static_cast<std::size_t>(std::count(lines.begin(), lines.end(), '\n')), ticks);
  // mean_capture_time counts an uncaptured evader as max_ticks.
  double sum = 0;
  int n = 0;
  for (const auto& e : run.episodes)
    for (const auto& [id, t] : e.capture_times) {
      sum += t ? *t : s.episodes.max_ticks;
      ++n;
    }
  EXPECT_DOUBLE_EQ(j["summary"]["mean_capture_time"].get<double>(), sum / n);
  // The first epoch of every episode starts at tick 0 with a group for each evader.
  EXPECT_EQ(run.epochs.front().start_tick, 0u);
  EXPECT_EQ(run.epochs.front().groups.size(), 2u);
}

TEST(Simulation, UncapturedEvaderCountsMaxTicks) {
  w::Scenario s = paper();
  s.episodes.max_ticks = 3;  // far too short to capture anyone
  const auto run = cli::runSimulation(s, {"yamam", 1, 7, false}, nullptr).value();
  const auto summary = cli::summarize(run);
  EXPECT_EQ(run.episodes[0].ticks, 3u);
  EXPECT_EQ(run.episodes[0].captured, 0u);
  EXPECT_DOUBLE_EQ(summary.mean_capture_time, 3.0);
  EXPECT_DOUBLE_EQ(summary.capture_rate, 0.0);
  EXPECT_TRUE(cli::toJson(run)["episodes"][0]["capture_times"]["100"].is_null());
}

TEST(Simulation, CaptureRecordsTyingAndReformsTheCoalition) {
  w::Scenario s = paper();
  s.planner.kind = "shortest";
  const auto run = cli::runSimulation(s, {"yamam", 2, 7, false}, nullptr).value();
  ASSERT_EQ(run.episodes[0].captured, 2u);
  // Episode 1: the start epoch, then a new one at the first capture with the one evader left.
  ASSERT_GE(run.epochs.size(), 2u);
  EXPECT_EQ(run.epochs[1].episode, 1u);
  EXPECT_EQ(run.epochs[1].task_epoch, 2u);
  EXPECT_EQ(run.epochs[1].groups.size(), 1u);
}

// A scenario loadScenarioFile() accepts but the wire cannot carry: an evader needing 66 pursuers, more than a
// RoleProposal holds (64). The proposal is refused, the agreement never ends and, with no clock in process,
// the world waits for ever: the run fails naming the scenario and the episode (`sim` exits 2), not a throw.
TEST(Simulation, StalledRunFailsNamingTheScenario) {
  std::string yaml = "name: stall\nseed: 1\ngrid: {width: 20, height: 20, obstacles: []}\npursuers:\n";
  for (int k = 0; k < 70; ++k)
    yaml += "  - {id: " + std::to_string(k) + ", x: " + std::to_string(k % 7 * 3) +
            ", y: " + std::to_string(k / 7 * 2) + "}\n";
  yaml +=
      "evaders:\n  - {id: 100, x: 19, y: 19, required: 66}\nplanner: {kind: shortest}\n"
      "episodes: {max_ticks: 20}\n";
  auto s = w::parseScenario(yaml, "stall.yaml");
  ASSERT_TRUE(s.ok()) << s.error().message;
  const auto run = cli::runSimulation(s.value(), {"yamam", 1, 1, false}, nullptr);
  ASSERT_FALSE(run.ok());
  EXPECT_NE(run.error().message.find("scenario 'stall': episode 1 stalled at tick "), std::string::npos)
      << run.error().message;
}
