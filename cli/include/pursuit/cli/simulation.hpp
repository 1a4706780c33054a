// The in-process runtime (`pursuit sim`): the world and every agent in one thread, over the in-memory bus,
// running the same WorldServer and AgentNode code as the DDS processes (the agreement protocol included).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <memory>

#include "pursuit/core/result.hpp"
#include "pursuit/runtime/results.hpp"
#include "pursuit/world/scenario.hpp"

namespace pursuit::cli {

using runtime::EpisodeRecord;
using runtime::EpochRecord;
using runtime::formatTable1;
using runtime::RunResult;
using runtime::summarize;
using runtime::Summary;
using runtime::toJson;

struct SimOptions {
  std::string coalition = "yamam";  // yamam | agr
  std::uint32_t episodes = 1;       // 0: as many as playEpisode() is called for
  std::uint64_t seed = 1;
  bool random_spawn = false;  // seeded random free start cells per episode instead of the scenario's
};

// Where the time of a run went (`pursuit sim --timing`, bench/scale.sh): wall seconds of the episodes played,
// of them the seconds of the agents' batches that held an agreement message (adverts, proposals, commits, the
// solves included), the ticks played and the agent-steps (intents the world applied).
struct SimTiming {
  double seconds = 0;
  double agreement_seconds = 0;
  std::uint64_t epochs = 0;                // agreements decided (results.json's epochs)
  double max_epoch_agreement_seconds = 0;  // the longest of them: its batches since the previous decision
  std::uint64_t ticks = 0;
  std::uint64_t agent_steps = 0;
};

// The world and its agents, kept across episodes (skills, Q-tables, Tying persist). Not thread-safe.
class Simulator {
 public:
  // One JSON line per tick goes to `trace` when it is not null; it must outlive the Simulator.
  Simulator(const world::Scenario& scenario, const SimOptions& options, std::ostream* trace);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  // Plays the next episode, recorded as result().episodes.back(). Fails, naming the scenario and the episode,
  // when the world waits for a message no agent sends: a scenario that passes loadScenarioFile() yet breaks a
  // wire bound (an evader needing more than 64 pursuers: the proposal is refused, the agreement never ends).
  Status playEpisode();
  const RunResult& result() const;
  const SimTiming& timing() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// Runs `options.episodes` episodes; one JSON line per tick goes to `trace` when it is not null. Fails as
// Simulator::playEpisode() does.
Result<RunResult> runSimulation(const world::Scenario& scenario, const SimOptions& options,
                                std::ostream* trace);

}  // namespace pursuit::cli
