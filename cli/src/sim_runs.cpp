// One run per method, played in process and written (sim_runs.hpp). Calling thread only.
#include "pursuit/cli/sim_runs.hpp"

#include <chrono>
#include <iostream>

#include "pursuit/cli/files.hpp"
#include "pursuit/cli/process_commands.hpp"
#include "pursuit/cli/progress.hpp"

namespace pursuit::cli {
namespace {

std::filesystem::path folderOf(const MethodRunsOptions& o, const std::string& method) {
  if (o.out.empty()) return {};
  return o.methods.size() == 1 ? o.out : o.out / method;
}

// Every episode of the run, its progress on stderr unless `quiet`.
Status playEpisodes(Simulator& simulator, const std::string& label, std::uint32_t episodes, bool quiet) {
  using Clock = std::chrono::steady_clock;
  Progress progress(label, episodes, std::cerr, {quiet, stderrIsTerminal()}, Clock::now());
  std::uint64_t ticks = 0;
  for (std::uint32_t e = 1; e <= episodes; ++e) {
    if (Status played = simulator.playEpisode(); !played) {
      progress.finish(e - 1, ticks, Clock::now());  // ends the line redrawn on a terminal
      return played;
    }
    const std::uint32_t played_ticks = simulator.result().episodes.back().ticks;
    ticks += played_ticks;
    progress.update(e, e, played_ticks, ticks, Clock::now());
  }
  progress.finish(episodes, ticks, Clock::now());
  return {};
}

}  // namespace

MethodRuns playMethodRuns(const world::Scenario& base, const MethodRunsOptions& o) {
  MethodRuns done;
  for (const std::string& method : o.methods) {
    world::Scenario scenario = base;
    scenario.planner.kind = plannerFor(method, base.planner.kind, o.planner, o.agr_planner);
    const SimOptions options{method, o.episodes, o.seed, o.random_spawn};
    OutputFiles files(folderOf(o, method));
    if (done.status = files.open(); !done.status) return done;
    if (o.on_start) o.on_start(options, scenario);
    Simulator simulator(scenario, options, files.trace());
    const std::string label = "sim " + method + " + " + scenario.planner.kind;
    if (done.status = playEpisodes(simulator, label, options.episodes, o.quiet); !done.status) return done;
    if (done.status = files.finish(toJson(simulator.result())); !done.status) {
      done.unwritten = true;
      return done;
    }
    done.runs.push_back(simulator.result());
    if (o.on_written) o.on_written(options, scenario);
  }
  return done;
}

}  // namespace pursuit::cli
