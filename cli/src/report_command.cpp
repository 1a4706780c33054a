#include "pursuit/cli/report_command.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "pursuit/cli/files.hpp"
#include "pursuit/cli/process_commands.hpp"
#include "pursuit/cli/progress.hpp"
#include "pursuit/cli/simulation.hpp"
#include "pursuit/runtime/trace.hpp"
#include "pursuit/world/scenario.hpp"

extern char** environ;

namespace pursuit::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;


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

// Mean and half-width of the 95 % confidence interval of the mean (Student's t, n − 1 degrees of freedom).
struct Band {
  double mean = 0, half = 0;
  std::size_t n = 0;
};
Band bandOf(const std::vector<double>& v) {
  static constexpr std::array<double, 30> t975 = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306,
                                                  2.262,  2.228, 2.201, 2.179, 2.160, 2.145, 2.131, 2.120,
                                                  2.110,  2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
                                                  2.060,  2.056, 2.052, 2.048, 2.045, 2.042};
  Band b;
  b.n = v.size();
  if (v.empty()) return b;
  for (double x : v) b.mean += x / static_cast<double>(v.size());
  if (v.size() < 2) return b;
  double var = 0;
  for (double x : v) var += (x - b.mean) * (x - b.mean);
  var /= static_cast<double>(v.size() - 1);
  const double t = v.size() - 1 <= t975.size() ? t975[v.size() - 2] : 1.96;
  b.half = t * std::sqrt(var / static_cast<double>(v.size()));
  return b;
}

std::string label(const RunResult& r) { return r.coalition + " + " + r.planner; }
std::string fileLabel(const RunResult& r) { return r.coalition + "_" + r.planner; }

// "7-11" or "7,9,12" → the seeds; empty on a malformed list.
std::vector<std::uint64_t> parseSeeds(const std::string& text) {
  std::vector<std::uint64_t> seeds;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, ',');) {
    const auto dash = part.find('-');
    try {
      std::size_t used = 0;
      if (dash == std::string::npos) {
        seeds.push_back(std::stoull(part, &used));
        if (used != part.size()) return {};
      } else {
        const std::uint64_t a = std::stoull(part.substr(0, dash), &used);
        if (used != dash) return {};
        const std::string rest = part.substr(dash + 1);
        const std::uint64_t b = std::stoull(rest, &used);
        if (used != rest.size() || b < a || b - a > 1000) return {};
        for (std::uint64_t s = a; s <= b; ++s) seeds.push_back(s);
      }
    } catch (const std::exception&) {
      return {};
    }
  }
  return seeds;
}

// The run in `dir` (results.json, trace.jsonl) into `out`; the error names the file and what is wrong.
Status readRun(const fs::path& dir, std::uint32_t drawn_episode, LoadedRun& out) {
  out.dir = dir;
  std::ifstream results(dir / "results.json");
  if (!results) return Error{"no results.json in " + dir.string()};
  json j;
  try {
    j = json::parse(results);
  } catch (const json::exception& e) {
    return Error{(dir / "results.json").string() + ": not JSON: " + e.what()};
  }
  auto run = runtime::runFromJson(j);
  if (!run) return Error{(dir / "results.json").string() + ": " + run.error().message};
  out.run = std::move(run).value();
  std::ifstream trace(dir / "trace.jsonl");
  if (!trace) return Error{"no trace.jsonl in " + dir.string() + " (the per-tick figures need it)"};
  std::size_t number = 0;
  for (std::string line; std::getline(trace, line);) {
    ++number;
    auto tick = runtime::parseTraceLine(line, drawn_episode);  // only the drawn episode's agents
    if (!tick)
      return Error{(dir / "trace.jsonl").string() + " line " + std::to_string(number) + ": " + tick.error().message};
    const runtime::TraceTick& t = tick.value();
    out.ticks.push_back({t.episode, t.tick, t.omega, t.reward, t.evader_utility});
    if (t.episode != drawn_episode) continue;
    auto& poses = out.drawn[t.tick];
    for (const runtime::TracePose& a : t.agents) poses.push_back({a.id, a.role, a.x, a.y, a.group});
  }
  return {};
}

// Every run under the given folders: a folder with results.json is one run; otherwise each of its
// subfolders with one (a comparison, as `sim --coalition yamam,agr --out DIR` writes it) is.
std::optional<std::string> loadRuns(const std::vector<std::string>& dirs, std::uint32_t drawn_episode,
                                    std::vector<LoadedRun>& runs) {
  for (const std::string& d : dirs) {
    const fs::path dir(d);
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) return "--run " + d + ": not a folder";
    std::vector<fs::path> found;
    if (fs::exists(dir / "results.json")) {
      found.push_back(dir);
    } else {
      for (const auto& entry : fs::directory_iterator(dir, ec))
        if (entry.is_directory() && fs::exists(entry.path() / "results.json")) found.push_back(entry.path());
      std::sort(found.begin(), found.end());
    }
    if (found.empty()) return "--run " + d + ": no results.json in it or in its subfolders";
    for (const fs::path& p : found) {
      LoadedRun r;
      if (auto read = readRun(p, drawn_episode, r); !read) return read.error().message;
      runs.push_back(std::move(r));
    }
  }
  return std::nullopt;
}

double captureMean(const runtime::EpisodeRecord& e, std::uint32_t max_ticks) {
  double sum = 0;
  for (const auto& [id, t] : e.capture_times) sum += t ? *t : max_ticks;
  return e.capture_times.empty() ? 0.0 : sum / static_cast<double>(e.capture_times.size());
}

// The groups (method + planner), YAMAM's first, each with its runs.
std::vector<std::pair<std::string, std::vector<const LoadedRun*>>> grouped(const std::vector<LoadedRun>& runs) {
  std::vector<std::pair<std::string, std::vector<const LoadedRun*>>> groups;
  for (const LoadedRun& r : runs) {
    auto it = std::find_if(groups.begin(), groups.end(), [&](auto& g) { return g.first == label(r.run); });
    if (it == groups.end()) groups.push_back({label(r.run), {&r}});
    else it->second.push_back(&r);
  }
  std::stable_sort(groups.begin(), groups.end(), [](const auto& a, const auto& b) {
    const bool ya = a.second.front()->run.coalition == "yamam", yb = b.second.front()->run.coalition == "yamam";
    return ya != yb ? ya : a.first < b.first;
  });
  return groups;
}

// x mean lo hi, one line per x where every run has a value (`valueOf`; nullopt: the run has none there),
// so that a band is always over the same runs.
void writeSeries(const fs::path& file, std::uint32_t x_max, const std::vector<const LoadedRun*>& runs,
                 const std::function<std::optional<double>(const LoadedRun&, std::uint32_t)>& valueOf) {
  std::ofstream out(file);
  for (std::uint32_t x = 0; x <= x_max; ++x) {
    std::vector<double> values;
    for (const LoadedRun* r : runs)
      if (auto v = valueOf(*r, x)) values.push_back(*v);
    if (values.empty() || values.size() < runs.size()) continue;
    const Band b = bandOf(values);
    out << x << " " << b.mean << " " << b.mean - b.half << " " << b.mean + b.half << "\n";
  }
}

// Per tick of the episode: the mean over a run's episodes still running at that tick.
std::map<std::uint32_t, std::array<double, 3>> perTickMeans(const LoadedRun& r) {
  std::map<std::uint32_t, std::array<double, 4>> sums;  // omega, reward, utility, count
  for (const TickRow& t : r.ticks) {
    auto& s = sums[t.tick];
    s[0] += t.omega;
    s[1] += t.reward;
    s[2] += t.utility;
    s[3] += 1;
  }
  std::map<std::uint32_t, std::array<double, 3>> means;
  for (const auto& [tick, s] : sums) means[tick] = {s[0] / s[3], s[1] / s[3], s[2] / s[3]};
  return means;
}

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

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

std::string percent(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f %%", 100.0 * v);
  return b;
}
std::string fixed(double v, int digits) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

std::string table1Markdown(const std::vector<LoadedRun>& runs) {
  const auto groups = grouped(runs);
  std::ostringstream md;
  const RunResult& first = runs.front().run;
  md << "# Table 1: " << first.scenario << ", spawn " << first.spawn << ", " << first.episodes.size()
     << " episodes per run\n\n"
     << "| method + planner | runs (seeds) | mean capture time (ticks) | 95 % band over the runs | median | "
        "captured | mean Ω | evader utility |\n|---|---|---|---|---|---|---|---|\n";
  std::map<std::string, double> capture_of;
  for (const auto& [name, members] : groups) {
    std::vector<double> capture, median, captured, omega, utility;
    std::string seeds;
    for (const LoadedRun* r : members) {
      const Summary s = summarize(r->run);
      capture.push_back(s.mean_capture_time);
      median.push_back(s.median_capture_time);
      captured.push_back(s.capture_rate);
      omega.push_back(s.mean_omega);
      utility.push_back(s.mean_evader_utility);
      seeds += (seeds.empty() ? "" : ", ") + std::to_string(r->run.seed);
    }
    const Band c = bandOf(capture);
    capture_of[members.front()->run.coalition] = c.mean;
    md << "| " << name << " | " << members.size() << " (" << seeds << ") | " << fixed(c.mean, 1) << " | "
       << (c.n > 1 ? fixed(std::max(0.0, c.mean - c.half), 1) + "–" + fixed(c.mean + c.half, 1) : std::string("—"))
       << " | "
       << fixed(bandOf(median).mean, 1) << " | " << percent(bandOf(captured).mean) << " | "
       << fixed(bandOf(omega).mean, 3) << " | " << percent(bandOf(utility).mean) << " |\n";
  }
  for (const auto& p : runtime::paperTable1())
    md << "| " << p.label << " | 40 episodes | " << fixed(p.capture_time, 3) << " | | | | " << fixed(p.omega, 2)
       << " | " << fixed(p.evader_utility_percent, 2) << " % |\n";
  const double paper_ratio = runtime::paperTable1()[1].capture_time / runtime::paperTable1()[0].capture_time;
  if (capture_of.count("yamam") && capture_of.count("agr") && capture_of["agr"] > 0)
    md << "\nCapture-time ratio yamam/agr: " << fixed(capture_of["yamam"] / capture_of["agr"], 3) << " (the paper's "
       << fixed(paper_ratio, 3) << ").\n";
  md << "\nMean capture time: over every evader of every episode, an evader not captured counting the episode's "
        "limit; with several runs, the mean of the runs' means and Student's 95 % interval of it.\n";
  return md.str();
}

// Plays the paper's pairing (yamam with the scenario's planner, agr with shortest) for each seed.
std::optional<std::string> playSeeds(const ReportOptions& o, const std::vector<std::uint64_t>& seeds,
                                     std::vector<std::string>& dirs) {
  auto loaded = world::loadScenarioFile(o.scenario);
  if (!loaded) return loaded.error().message;
  const world::Scenario base = std::move(loaded).value();
  for (std::uint64_t seed : seeds) {
    const fs::path seed_dir = fs::path(o.out) / "runs" / ("seed-" + std::to_string(seed));
    for (const std::string method : {"yamam", "agr"}) {
      world::Scenario scenario = base;
      scenario.planner.kind = plannerFor(method, base.planner.kind, "", "");
      SimOptions options;
      options.coalition = method;
      options.episodes = o.episodes;
      options.seed = seed;
      OutputFiles files(seed_dir / method);
      if (auto error = files.open()) return *error;
      Simulator simulator(scenario, options, files.trace());
      for (std::uint32_t e = 0; e < o.episodes; ++e) simulator.playEpisode();
      if (auto error = files.finish(toJson(simulator.result()))) return *error;
      if (!o.quiet) std::cerr << "report: seed " << seed << ", " << method << " + " << scenario.planner.kind << " played\n";
    }
    dirs.push_back(seed_dir.string());
  }
  return std::nullopt;
}

}  // namespace

int runReportCommand(const ReportOptions& o) {
  std::vector<std::string> dirs = o.runs;
  if (!o.seeds.empty()) {
    const auto seeds = parseSeeds(o.seeds);
    if (seeds.empty()) {
      std::cerr << "pursuit report: --seeds '" << o.seeds << "': expected A-B or A,B,C (non-negative integers)\n";
      return kUsageError;
    }
    if (o.scenario.empty() || o.out.empty()) {
      std::cerr << "pursuit report: --seeds plays the runs first: it needs --scenario and --out\n";
      return kUsageError;
    }
    if (auto error = playSeeds(o, seeds, dirs)) {
      std::cerr << "pursuit report: " << *error << "\n";
      return kUsageError;
    }
  }
  if (dirs.empty()) {
    std::cerr << "pursuit report: nothing to report: give --run DIR (or --seeds with --scenario)\n";
    return kUsageError;
  }
  std::vector<LoadedRun> runs;
  if (auto error = loadRuns(dirs, o.episode, runs)) {
    std::cerr << "pursuit report: " << *error << "\n";
    return kUsageError;
  }
  const fs::path out = o.out.empty() ? fs::path(dirs.front()) : fs::path(o.out);
  if (out.string().find('\'') != std::string::npos) {
    std::cerr << "pursuit report: --out '" << out.string() << "': a folder name with a quote cannot be passed to gnuplot\n";
    return kUsageError;
  }
  std::error_code ec;
  fs::create_directories(out / "data", ec);
  if (ec) {
    std::cerr << "pursuit report: --out '" << out.string() << "': cannot create the folder: " << ec.message() << "\n";
    return kUsageError;
  }
  for (const LoadedRun& r : runs)
    for (const LoadedRun& other : runs)
      if (r.run.scenario != other.run.scenario) {
        std::cerr << "pursuit report: the runs play different scenarios ('" << r.run.scenario << "' in "
                  << r.dir.string() << ", '" << other.run.scenario << "' in " << other.dir.string() << ")\n";
        return kUsageError;
      }

  const auto groups = grouped(runs);
  const fs::path data = fs::absolute(out / "data");
  std::uint32_t episodes = 0, max_tick = 0;
  for (const LoadedRun& r : runs) {
    episodes = std::max<std::uint32_t>(episodes, static_cast<std::uint32_t>(r.run.episodes.size()));
    for (const TickRow& t : r.ticks) max_tick = std::max(max_tick, t.tick);
  }
  std::map<const LoadedRun*, std::map<std::uint32_t, std::array<double, 3>>> tick_means;
  for (const LoadedRun& r : runs) tick_means[&r] = perTickMeans(r);
  for (const auto& [name, members] : groups) {
    const std::string stem = fileLabel(members.front()->run);
    writeSeries(data / ("fig4_" + stem + ".dat"), episodes, members,
                [](const LoadedRun& r, std::uint32_t episode) -> std::optional<double> {
                  if (episode == 0 || episode > r.run.episodes.size()) return std::nullopt;
                  return captureMean(r.run.episodes[episode - 1], r.run.max_ticks);
                });
    for (int k = 0; k < 3; ++k)
      writeSeries(data / ("fig" + std::to_string(5 + k) + "_" + stem + ".dat"), max_tick, members,
                  [&, k](const LoadedRun& r, std::uint32_t tick) -> std::optional<double> {
                    const auto& m = tick_means.at(&r);
                    auto it = m.find(tick);
                    if (it == m.end() || (k < 2 && tick == 0)) return std::nullopt;  // tick 0 reports nothing yet
                    return it->second[static_cast<std::size_t>(k)];
                  });
  }

  // The grid: obstacles (from --scenario), and the trajectories of the drawn episode of the first run.
  const LoadedRun& drawn = runs.front();
  std::string grid_note;
  int width = 80, height = 80;
  {
    std::ofstream obstacles(data / "grid_obstacles.dat");
    if (!o.scenario.empty()) {
      auto loaded = world::loadScenarioFile(o.scenario);
      if (!loaded) {
        std::cerr << "pursuit report: " << loaded.error().message << "\n";
        return kUsageError;
      }
      const world::Grid& grid = loaded.value().grid;
      width = grid.width();
      height = grid.height();
      for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
          if (grid.isObstacle({x, y})) obstacles << x << " " << y << "\n";
    } else {
      grid_note = " (obstacles not drawn: give --scenario)";
      obstacles << "-10 -10\n";  // gnuplot refuses an empty data file
    }
    std::map<std::uint32_t, std::vector<std::array<int, 4>>> paths;  // agent → x, y, colour, role
    std::set<int> evader_ids;
    for (const auto& [tick, poses] : drawn.drawn)
      for (const Pose& p : poses) {
        if (p.role == 1) evader_ids.insert(static_cast<int>(p.id));
        width = std::max(width, p.x + 1);
        height = std::max(height, p.y + 1);
      }
    auto colourOf = [&](int evader) {  // 1: no group; 2, 3, ...: the group of the k-th evader
      auto it = evader_ids.find(evader);
      return it == evader_ids.end() ? 1 : 2 + static_cast<int>(std::distance(evader_ids.begin(), it));
    };
    for (const auto& [tick, poses] : drawn.drawn)
      for (const Pose& p : poses)
        paths[p.id].push_back({p.x, p.y, p.role == 1 ? colourOf(static_cast<int>(p.id)) : colourOf(p.group), p.role});
    std::ofstream pursuers(data / "grid_pursuers.dat"), evaders(data / "grid_evaders.dat");
    for (const auto& [id, points] : paths) {
      std::ofstream& f = points.front()[3] == 1 ? evaders : pursuers;
      for (const auto& p : points) f << p[0] << " " << p[1] << " " << p[2] << "\n";
      f << "\n\n";
    }
    if (drawn.drawn.empty()) {
      std::cerr << "pursuit report: --episode " << o.episode << ": no such episode in " << drawn.dir.string() << "\n";
      return kUsageError;
    }
  }

  // One gnuplot script for every picture.
  const std::string seeds_note = runs.size() > groups.size() ? ", mean over the runs with a 95 % band" : "";
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1100,700 font 'DejaVu Sans,12'\nset grid\nset key outside bottom center horizontal\n"
     << "set style fill transparent solid 0.2 noborder\n";
  const std::array<const char*, 4> names = {"fig4_capture_time", "fig5_omega", "fig6_reward", "fig7_evader_utility"};
  const std::array<const char*, 4> titles = {
      "Figure 4: mean capture time per episode", "Figure 5: the pursuers' task processing degree Ω per tick",
      "Figure 6: the pursuers' mean reward per tick", "Figure 7: the evaders' mean utility per tick"};
  const std::array<const char*, 4> xlabels = {"episode", "tick of the episode (mean over the episodes still running)",
                                              "tick of the episode (mean over the episodes still running)",
                                              "tick of the episode (mean over the episodes still running)"};
  const std::array<const char*, 4> ylabels = {"capture time (ticks)", "Ω (eq. 1)", "reward",
                                              "evader utility (free neighbours / 4)"};
  for (std::size_t f = 0; f < names.size(); ++f) {
    gp << "set output " << quoted(fs::absolute(out / (std::string(names[f]) + ".png"))) << "\n"
       << "set title \"" << titles[f] << " (" << runs.front().run.scenario << seeds_note << ")\"\n"
       << "set xlabel \"" << xlabels[f] << "\"\nset ylabel \"" << ylabels[f] << "\"\n"
       << (f == 0 ? "set yrange [0:*]\n" : f == 2 ? "set autoscale y\n" : "set yrange [0:1.05]\n") << "plot ";
    int colour = 1;
    bool first = true;
    std::map<std::string, int> colour_of;  // coalition → its curve's colour
    for (const auto& [name, members] : groups) {
      colour_of.emplace(members.front()->run.coalition, colour);
      const fs::path file = data / ("fig" + std::to_string(4 + f) + "_" + fileLabel(members.front()->run) + ".dat");
      if (!first) gp << ", ";
      first = false;
      if (members.size() > 1)
        gp << quoted(file) << " using 1:3:4 with filledcurves lc " << colour << " notitle, ";
      gp << quoted(file) << " using 1:2 with lines lw 2 lc " << colour << " title \"" << name
         << (members.size() > 1 ? " (" + std::to_string(members.size()) + " runs)" : std::string()) << "\"";
      ++colour;
    }
    if (f == 0)  // the paper's means, dashed, in the colour of the method they belong to
      for (const auto& [p, method] : {std::pair{runtime::paperTable1()[0], "agr"}, {runtime::paperTable1()[1], "yamam"}}) {
        const auto c = colour_of.find(method);
        gp << ", " << p.capture_time << " with lines dt 2 lw 1.5 lc "
           << (c == colour_of.end() ? std::string("rgb '#555555'") : std::to_string(c->second)) << " title \""
           << p.label << " mean " << fixed(p.capture_time, 1) << "\"";
      }
    gp << "\n";
  }
  gp << "set output " << quoted(fs::absolute(out / "grid_trajectories.png")) << "\n"
     << "set terminal pngcairo size 900,900 font 'DejaVu Sans,12'\n"
     << "set title \"Episode " << o.episode << " of " << label(drawn.run) << ", seed " << drawn.run.seed
     << ": trajectories coloured by group" << grid_note << "\"\n"
     << "set key outside bottom center horizontal\nset size ratio -1\nset xrange [-0.5:" << width - 0.5
     << "]\nset yrange [" << height - 0.5 << ":-0.5]\nset xlabel 'x'\nset ylabel 'y'\n"
     << "set linetype 1 lc rgb '#999999'\nset linetype 2 lc rgb '#d62728'\nset linetype 3 lc rgb '#1f77b4'\n"
     << "set linetype 4 lc rgb '#2ca02c'\nset linetype 5 lc rgb '#9467bd'\nset linetype 6 lc rgb '#ff7f0e'\n"
     << "plot " << quoted(data / "grid_obstacles.dat") << " using 1:2 with points pt 5 ps 0.9 lc rgb '#303030' "
     << "title 'obstacle', " << quoted(data / "grid_pursuers.dat")
     << " using 1:2:3 with lines lw 1.5 lc variable title 'pursuer (colour: its group; grey: none)', "
     << quoted(data / "grid_evaders.dat") << " using 1:2:3 with linespoints lw 3 dt 2 pt 7 ps 0.4 lc variable "
     << "title 'evader (colour of its group)'\n";
  const fs::path script = out / "data" / "report.gp";
  std::ofstream(script) << gp.str();
  const int rc = runGnuplot(script, out / "data" / "gnuplot.log");
  if (rc != 0) {
    std::ifstream log(out / "data" / "gnuplot.log");
    std::cerr << "pursuit report: gnuplot "
              << (rc < 0 ? "could not be started (is gnuplot installed? apt-get install gnuplot-nox)"
                         : "failed (exit " + std::to_string(rc) + ")")
              << "; script " << script.string() << ":\n"
              << log.rdbuf() << "\n";
    return 1;
  }
  std::vector<std::string> written;
  for (const char* n : {"fig4_capture_time", "fig5_omega", "fig6_reward", "fig7_evader_utility", "grid_trajectories"}) {
    const fs::path png = out / (std::string(n) + ".png");
    if (!isPng(png)) {
      std::cerr << "pursuit report: gnuplot did not write a PNG at " << png.string() << " (see "
                << (out / "data" / "gnuplot.log").string() << ")\n";
      return 1;
    }
    written.push_back(png.string());
  }
  const std::string table = table1Markdown(runs);
  std::ofstream(out / "table1.md") << table;
  std::cout << table;
  if (!o.quiet) {
    std::cerr << "report: wrote " << (out / "table1.md").string();
    for (const std::string& w : written) std::cerr << ", " << w;
    std::cerr << "\n";
  }
  return 0;
}

}  // namespace pursuit::cli
