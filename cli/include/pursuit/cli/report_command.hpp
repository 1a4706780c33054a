// `pursuit report`: a run, the two runs of a comparison, or such runs over several seeds, turned into the
// paper's Table 1 (table1.md, beside the paper's values) and PNG plots drawn by gnuplot: Figure 4 (capture
// time per episode), 5 (Ω per tick), 6 (the pursuers' reward per tick), 7 (the evaders' utility per tick)
// and the grid with one episode's trajectories coloured by group. With several runs of one method and
// planner (seeds), the curves are their mean with a 95 % band. `--seeds A-B` first plays the paper's
// pairing with `pursuit sim` for each seed. `--scaling FILE` instead draws only the scaling curve of
// bench/scale.sh's data file (OUT/scaling.png).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace pursuit::cli {

struct ReportOptions {
  std::vector<std::string> runs;  // folders holding results.json and trace.jsonl, or subfolders that do
  std::string out;                // default: the first run's folder (with --seeds: required)
  std::string scenario;           // for the obstacles of the grid picture, and for --seeds
  std::string seeds;              // "7-11" or "7,9": play yamam and agr (the paper's pairing) per seed first
  std::uint32_t episodes = 40;    // with --seeds
  std::uint32_t episode = 1;      // the one drawn on the grid
  std::string scaling;            // bench/scale.sh's data file: draw OUT/scaling.png, nothing else
  bool quiet = false;
};

// Returns the exit code: 0, 1 when gnuplot fails, 2 for bad options or input (named on stderr).
int runReportCommand(const ReportOptions& options);

}  // namespace pursuit::cli
