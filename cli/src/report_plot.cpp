// `pursuit report`: the pictures, one gnuplot script (OUT/data/report.gp) that draws every PNG from the data
// files (report_parts.hpp). The script is written here rather than kept as a resource file because nearly all
// of it depends on the runs: a curve per group, a band only with several runs, colours shared with the
// paper's lines, titles naming the scenario, the grid's frame, the paths. Calling thread only.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <fstream>
#include <ostream>
#include <sstream>

#include "report_parts.hpp"

extern char** environ;

namespace pursuit::cli::report {
namespace {

// Figures 4–7: one curve per group over the episodes (4) or the ticks of an episode (5–7).
struct CurveFigure {
  const char* title;
  const char* xlabel;
  const char* ylabel;
  const char* yrange;  // a gnuplot command
};
constexpr const char* kPerTick = "tick of the episode (mean over the episodes still running)";
constexpr std::array<CurveFigure, 4> kCurveFigures = {{
    {"Figure 4: mean capture time per episode", "episode", "capture time (ticks)", "set yrange [0:*]"},
    {"Figure 5: the pursuers' task processing degree Ω per tick", kPerTick, "Ω (eq. 1)",
     "set yrange [0:1.05]"},
    {"Figure 6: the pursuers' mean reward per tick", kPerTick, "reward", "set autoscale y"},
    {"Figure 7: the evaders' mean utility per tick", kPerTick, "evader utility (free neighbours / 4)",
     "set yrange [0:1.05]"},
}};
static_assert(kCurveFigures.size() + 1 == kPictures.size(), "the grid is the last picture");

// What every picture's script needs to know of the report.
struct Plot {
  const std::vector<LoadedRun>& runs;
  std::vector<Group> groups;
  fs::path out, data;  // absolute
};

std::string quoted(const fs::path& p) {
  std::string text = p.string();
  text.insert(text.begin(), '\'');  // not "'" + text: GCC 12 then warns -Wrestrict, a false positive
  return text + "'";
}

// Figure 4's dashed lines: the paper's mean capture times, in the colour of the method they belong to.
void paperMeans(std::ostream& gp, const std::map<std::string, int>& colour_of) {
  for (const auto& [p, method] :
       {std::pair{runtime::paperTable1()[0], "agr"}, {runtime::paperTable1()[1], "yamam"}}) {
    const auto c = colour_of.find(method);
    gp << ", " << p.capture_time << " with lines dt 2 lw 1.5 lc "
       << (c == colour_of.end() ? std::string("rgb '#555555'") : std::to_string(c->second)) << " title \""
       << p.label << " mean " << fixed(p.capture_time, 1) << "\"";
  }
}

// Figure 4 + f: a line per group, its 95 % band filled when it has several runs.
void curveFigure(std::ostream& gp, const Plot& plot, std::size_t f) {
  const CurveFigure& figure = kCurveFigures[f];
  const std::string seeds_note =
      plot.runs.size() > plot.groups.size() ? ", mean over the runs with a 95 % band" : "";
  gp << "set output " << quoted(plot.out / (std::string(kPictures[f]) + ".png")) << "\n"
     << "set title \"" << figure.title << " (" << plot.runs.front().run.scenario << seeds_note << ")\"\n"
     << "set xlabel \"" << figure.xlabel << "\"\nset ylabel \"" << figure.ylabel << "\"\n"
     << figure.yrange << "\nplot ";
  int colour = 1;
  std::map<std::string, int> colour_of;  // coalition → its curve's colour
  for (const auto& [name, members] : plot.groups) {
    colour_of.emplace(members.front()->run.coalition, colour);
    const fs::path file =
        plot.data / ("fig" + std::to_string(4 + f) + "_" + fileLabel(members.front()->run) + ".dat");
    if (colour > 1) gp << ", ";
    if (members.size() > 1)
      gp << quoted(file) << " using 1:3:4 with filledcurves lc " << colour << " notitle, ";
    gp << quoted(file) << " using 1:2 with lines lw 2 lc " << colour << " title \"" << name
       << (members.size() > 1 ? " (" + std::to_string(members.size()) + " runs)" : std::string()) << "\"";
    ++colour;
  }
  if (f == 0) paperMeans(gp, colour_of);
  gp << "\n";
}

// The grid: obstacles, and the trajectories of one episode of the first run coloured by group.
void gridFigure(std::ostream& gp, const Plot& plot, std::uint32_t episode, const GridFrame& grid) {
  const LoadedRun& drawn = plot.runs.front();
  gp << "set output " << quoted(plot.out / (std::string(kPictures.back()) + ".png")) << "\n"
     << "set terminal pngcairo size 900,900 font 'DejaVu Sans,12'\n"
     << "set title \"Episode " << episode << " of " << label(drawn.run) << ", seed " << drawn.run.seed
     << ": trajectories coloured by group" << grid.note << "\"\n"
     << "set key outside bottom center horizontal\nset size ratio -1\nset xrange [-0.5:" << grid.width - 0.5
     << "]\nset yrange [" << grid.height - 0.5 << ":-0.5]\nset xlabel 'x'\nset ylabel 'y'\n"
     << "set linetype 1 lc rgb '#999999'\nset linetype 2 lc rgb '#d62728'\nset linetype 3 lc rgb '#1f77b4'\n"
     << "set linetype 4 lc rgb '#2ca02c'\nset linetype 5 lc rgb '#9467bd'\nset linetype 6 lc rgb '#ff7f0e'\n"
     << "plot " << quoted(plot.data / "grid_obstacles.dat")
     << " using 1:2 with points pt 5 ps 0.9 lc rgb '#303030' "
     << "title 'obstacle', " << quoted(plot.data / "grid_pursuers.dat")
     << " using 1:2:3 with lines lw 1.5 lc variable title 'pursuer (colour: its group; grey: none)', "
     << quoted(plot.data / "grid_evaders.dat")
     << " using 1:2:3 with linespoints lw 3 dt 2 pt 7 ps 0.4 lc variable "
     << "title 'evader (colour of its group)'\n";
}

std::string script(const Plot& plot, std::uint32_t episode, const GridFrame& grid) {
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1100,700 font 'DejaVu Sans,12'\nset grid\n"
     << "set key outside bottom center horizontal\nset style fill transparent solid 0.2 noborder\n";
  for (std::size_t f = 0; f < kCurveFigures.size(); ++f) curveFigure(gp, plot, f);
  gridFigure(gp, plot, episode, grid);
  return gp.str();
}

// gnuplot SCRIPT, its output and errors into `log`: its exit status, -1 when it could not be started.
int runGnuplot(const fs::path& script, const fs::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::string prog = "gnuplot", arg = script.string();
  char* argv[] = {prog.data(), arg.data(), nullptr};
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

bool isPng(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  return in && std::string(magic, 8) == std::string("\x89PNG\r\n\x1a\n", 8) && fs::file_size(p) > 1000;
}

// Writes `text` to `script_file` and runs gnuplot on it, its output into `log_file`; the error says why it
// failed, with gnuplot's log.
Status runScript(const std::string& text, const fs::path& script_file, const fs::path& log_file) {
  std::ofstream(script_file) << text;
  const int rc = runGnuplot(script_file, log_file);
  if (rc == 0) return {};
  std::ostringstream message;
  message << "gnuplot "
          << (rc < 0 ? std::string("could not be started (is gnuplot installed? apt-get install gnuplot-nox)")
                     : "failed (exit " + std::to_string(rc) + ")")
          << "; script " << script_file.string() << ":";
  if (std::ifstream log(log_file); log && log.peek() != std::ifstream::traits_type::eof())
    message << "\n" << log.rdbuf();
  return Error{message.str()};
}

}  // namespace

Result<std::vector<std::string>> drawPictures(const std::vector<LoadedRun>& runs, const fs::path& out,
                                              std::uint32_t episode, const GridFrame& grid) {
  const Plot plot{runs, grouped(runs), fs::absolute(out), fs::absolute(out / "data")};
  const fs::path log_file = out / "data" / "gnuplot.log";
  if (Status drawn = runScript(script(plot, episode, grid), out / "data" / "report.gp", log_file); !drawn)
    return drawn.error();
  std::vector<std::string> written;
  for (const char* name : kPictures) {
    const fs::path png = out / (std::string(name) + ".png");
    if (!isPng(png))
      return Error{"gnuplot did not write a PNG at " + png.string() + " (see " + log_file.string() + ")"};
    written.push_back(png.string());
  }
  return written;
}

Result<std::string> drawScaling(const ScalingCurves& scaling, const fs::path& out, const fs::path& source) {
  const fs::path png = fs::absolute(out / "scaling.png"), data = fs::absolute(out / "data");
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1100,700 font 'DejaVu Sans,12'\nset output " << quoted(png) << "\n"
     << "set grid\nset logscale xy\nset format x '%.0s%c'\nset format y '%.0s%c'\nset key outside right top\n"
     << "set title \"pursuit sim: agent-steps per second against agents (" << source.filename().string()
     << (scaling.unmeasured.empty()
             ? ""
             : "; " + std::to_string(scaling.unmeasured.size()) + " cases not measured")
     << ")\" noenhanced\nset xlabel \"agents (pursuers + evaders)\"\nset ylabel \"agent-steps/s\"\nplot ";
  std::size_t k = 0;
  for (const auto& [key, points] : scaling.curves) {
    ++k;
    gp << (k == 1 ? "" : ", ") << quoted(data / ("scaling_" + std::to_string(k) + ".dat"))
       << " using 1:2 with linespoints lw 2 pt 7 title \"" << key.second << "\"";
  }
  gp << "\n";
  const fs::path log_file = data / "scaling.log";
  if (Status drawn = runScript(gp.str(), data / "scaling.gp", log_file); !drawn) return drawn.error();
  if (!isPng(png))
    return Error{"gnuplot did not write a PNG at " + png.string() + " (see " + log_file.string() + ")"};
  return png.string();
}

}  // namespace pursuit::cli::report
