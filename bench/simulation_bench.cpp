// In-process throughput: agent-steps per second (one agent deciding and moving for one tick) of `pursuit sim`
// on the paper scenario, per planner and coalition method. One iteration is one episode; the set-up and
// five warm-up episodes are not timed.
#include <benchmark/benchmark.h>

#include "pursuit/cli/simulation.hpp"

namespace cli = pursuit::cli;
namespace w = pursuit::world;

namespace {

void BM_Simulation(benchmark::State& state, const char* planner, const char* method, bool random_spawn) {
  auto loaded = w::loadScenarioFile(std::string(PURSUIT_SOURCE_DIR) + "/scenarios/paper.yaml");
  if (!loaded) {
    state.SkipWithError(loaded.error().message.c_str());
    return;
  }
  w::Scenario s = std::move(loaded).value();
  s.planner.kind = planner;
  const double agents = static_cast<double>(s.pursuers.size() + s.evaders.size());
  cli::Simulator simulator(s, {method, 0, 7, random_spawn}, nullptr);  // set-up (distance fields) not timed
  for (int warm = 0; warm < 5; ++warm)
    if (const auto played = simulator.playEpisode(); !played)
      return state.SkipWithError(played.error().message.c_str());
  double steps = 0;
  for (auto _ : state) {
    if (const auto played = simulator.playEpisode(); !played) {
      state.SkipWithError(played.error().message.c_str());
      break;
    }
    steps += simulator.result().episodes.back().ticks * agents;
  }
  state.counters["agent_steps_per_s"] = benchmark::Counter(steps, benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK_CAPTURE(BM_Simulation, qlearning_yamam_fixed, "qlearning", "yamam", false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Simulation, shortest_yamam_random, "shortest", "yamam", true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Simulation, shortest_agr_random, "shortest", "agr", true)->Unit(benchmark::kMillisecond);
