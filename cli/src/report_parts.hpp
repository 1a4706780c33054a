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

// ---- report_plot.cpp

// The PNG files the pictures are drawn into, in OUT.
inline constexpr std::array<const char*, 5> kPictures = {"fig4_capture_time", "fig5_omega", "fig6_reward",
                                                         "fig7_evader_utility", "grid_trajectories"};

// OUT/data/report.gp drawn by gnuplot into OUT/kPictures[k].png; the PNG paths, or why not (gnuplot
// missing or failing, with its log; a PNG not written).
Result<std::vector<std::string>> drawPictures(const std::vector<LoadedRun>& runs, const fs::path& out,
                                              std::uint32_t episode, const GridFrame& grid);

}  // namespace pursuit::cli::report
