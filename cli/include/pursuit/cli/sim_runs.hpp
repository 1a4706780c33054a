// The runs of `pursuit sim` and `pursuit report --seeds`: one in-process run per method of one scenario, all
// with the same seed, each written to its own folder (files.hpp). Calling thread only; not thread-safe.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "pursuit/cli/simulation.hpp"
#include "pursuit/core/result.hpp"
#include "pursuit/world/scenario.hpp"

namespace pursuit::cli {

// What `sim --timing` prints on stderr: nothing, one "timing:" line per method after its run (SimTiming, the
// captures and the peak RSS), or also one after each episode (its ticks, seconds, RSS and peak RSS).
enum class TimingLines { kNone, kPerRun, kPerEpisode };

struct MethodRunsOptions {
  std::vector<std::string> methods;  // yamam | agr, played in this order, each by a Simulator of its own
  std::string planner, agr_planner;  // as plannerFor() takes them; empty: the paper's pairing
  std::uint32_t episodes = 1;
  std::uint64_t seed = 1;  // every method's
  bool random_spawn = false;
  std::filesystem::path out;  // empty: no files; one method: out/; several: out/METHOD/
  bool quiet = true;          // no Progress line ("sim METHOD + PLANNER") on stderr
  // `sim --timing`: its lines on stderr, even when quiet.
  TimingLines timing = TimingLines::kNone;
  // Told of each method: its folder made, before its first episode; its files written, after its last.
  std::function<void(const SimOptions&, const world::Scenario&)> on_start, on_written;
};

// What playMethodRuns() did: every method's run, in order, up to the first failure.
struct MethodRuns {
  std::vector<RunResult> runs;  // played and written
  Status status;                // failure: names the folder, the file or the stalled scenario
  bool unwritten = false;       // the failure is a played run whose files could not be written
};

MethodRuns playMethodRuns(const world::Scenario& base, const MethodRunsOptions& options);

}  // namespace pursuit::cli
