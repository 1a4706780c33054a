// The pieces of `pursuit report` (report_command.cpp puts them together): the runs read back from their
// folders (report_runs.cpp), Table 1 (report_table.cpp), the plot data (report_data.cpp) and the gnuplot
// pictures (report_plot.cpp). Private to cli/src; calling thread only.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "pursuit/cli/simulation.hpp"
#include "pursuit/core/result.hpp"

namespace pursuit::cli::report {

namespace fs = std::filesystem;

struct TickRow {
  std::uint32_t episode = 0, tick = 0;
  double omega = 0, reward = 0, utility = 0;
};

struct Pose {
  std::uint32_t id = 0;
  int role = 0, x = 0, y = 0, group = -1;
};

struct LoadedRun {
  fs::path dir;
  RunResult run;
  std::vector<TickRow> ticks;
  std::map<std::uint32_t, std::vector<Pose>> drawn;  // tick → poses, of the episode drawn on the grid
};

// ---- report_runs.cpp

// Every run under the given folders: a folder with results.json is one run; otherwise each of its
// subfolders with one (a comparison, as `sim --coalition yamam,agr --out DIR` writes it) is. The error
// names the folder or the file and line.
Result<std::vector<LoadedRun>> loadRuns(const std::vector<std::string>& dirs, std::uint32_t drawn_episode);

// Mean and half-width of the 95 % confidence interval of the mean (Student's t, n − 1 degrees of freedom).
struct Band {
  double mean = 0, half = 0;
  std::size_t n = 0;
};
Band bandOf(const std::vector<double>& v);

std::string label(const RunResult& r);      // "yamam + qlearning"
std::string fileLabel(const RunResult& r);  // "yamam_qlearning"

// A method + planner and its runs (one per seed).
using Group = std::pair<std::string, std::vector<const LoadedRun*>>;
// The groups, YAMAM's first; they point into `runs`.
std::vector<Group> grouped(const std::vector<LoadedRun>& runs);

// The mean capture time of an episode's evaders, one not captured counting `max_ticks`.
double captureMean(const runtime::EpisodeRecord& e, std::uint32_t max_ticks);

// ---- report_table.cpp

std::string table1Markdown(const std::vector<LoadedRun>& runs);  // table1.md, beside the paper's values
std::string fixed(double v, int digits);                         // "%.*f"

// ---- report_data.cpp (the files under OUT/data that the pictures plot)

// DATA/fig4_STEM.dat … fig7_STEM.dat per group: x, mean, band low, band high.
void writeCurveData(const std::vector<LoadedRun>& runs, const fs::path& data);

// What the grid picture frames: the grid's size, and why obstacles are missing.
struct GridFrame {
  int width = 80, height = 80;
  std::string note;  // " (obstacles not drawn: give --scenario)" or empty
};
// DATA/grid_obstacles.dat (from `scenario`, when given), grid_pursuers.dat and grid_evaders.dat (the
// trajectories of `drawn`'s drawn episode, `episode`). Fails on a bad scenario or an episode not drawn.
Result<GridFrame> writeGridData(const std::string& scenario, std::uint32_t episode, const LoadedRun& drawn,
                                const fs::path& data);

// The scaling curve (`report --scaling FILE`): bench/scale.sh's data file, whitespace-separated columns
// under a header line naming them; grid (WxH), planner, agents, status and agent_steps_per_s are read, other
// columns ignored. A case of status "ok" is a point; any other status (timeout, error) is a case not
// measured.
struct ScalingPoint {
  std::uint32_t agents = 0;
  double steps_per_s = 0;
};
struct ScalingCurves {
  // (cells of the grid, "GRID PLANNER") → its points, by agents: the curves, smallest grid first.
  std::map<std::pair<std::uint64_t, std::string>, std::vector<ScalingPoint>> curves;
  std::vector<std::string> unmeasured;  // "GRID PLANNER AGENTS: STATUS"
};
// Fails, naming the file and the line, on a missing column, a row of another width, a bad value, a case
// given twice, or no case measured.
Result<ScalingCurves> readScaling(const fs::path& file);
// DATA/scaling_K.dat (K = 1, 2, ...: the curves in order): agents, agent-steps/s.
void writeScalingData(const ScalingCurves& scaling, const fs::path& data);

// ---- report_plot.cpp

// The PNG files the pictures are drawn into, in OUT.
inline constexpr std::array<const char*, 5> kPictures = {"fig4_capture_time", "fig5_omega", "fig6_reward",
                                                         "fig7_evader_utility", "grid_trajectories"};

// OUT/data/report.gp drawn by gnuplot into OUT/kPictures[k].png; the PNG paths, or why not (gnuplot
// missing or failing, with its log; a PNG not written).
Result<std::vector<std::string>> drawPictures(const std::vector<LoadedRun>& runs, const fs::path& out,
                                              std::uint32_t episode, const GridFrame& grid);

// OUT/data/scaling.gp drawn by gnuplot into OUT/scaling.png (agent-steps/s against agents, log axes, one
// line per grid and planner, from writeScalingData()'s files); its path, or why not. `source` names the
// data file in the title.
Result<std::string> drawScaling(const ScalingCurves& scaling, const fs::path& out, const fs::path& source);

}  // namespace pursuit::cli::report
