// `pursuit report`: the data files under OUT/data that the pictures plot, one per curve of Figures 4–7 and
// three for the grid (report_parts.hpp). Calling thread only.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <iterator>
#include <optional>
#include <regex>
#include <set>
#include <sstream>

#include "pursuit/world/scenario.hpp"
#include "report_parts.hpp"

namespace pursuit::cli::report {
namespace {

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

// Per tick of the episode: the mean over a run's episodes still running at that tick (Ω, reward, utility).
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

// DATA/grid_obstacles.dat: the scenario's obstacles, the frame its grid; without a scenario, a point off
// the grid (gnuplot refuses an empty data file) and a note.
Result<GridFrame> writeObstacles(const std::string& scenario, const fs::path& data) {
  GridFrame frame;
  std::ofstream obstacles(data / "grid_obstacles.dat");
  if (scenario.empty()) {
    frame.note = " (obstacles not drawn: give --scenario)";
    obstacles << "-10 -10\n";
    return frame;
  }
  auto loaded = world::loadScenarioFile(scenario);
  if (!loaded) return loaded.error();
  const world::Grid& grid = loaded.value().grid;
  frame.width = grid.width();
  frame.height = grid.height();
  for (int y = 0; y < frame.height; ++y)
    for (int x = 0; x < frame.width; ++x)
      if (grid.isObstacle({x, y})) obstacles << x << " " << y << "\n";
  return frame;
}

// DATA/grid_pursuers.dat and grid_evaders.dat: one block per agent of x, y, colour (1: no group; 2, 3, ...:
// the group of the k-th evader); the frame grows to hold every pose.
void writeTrajectories(const LoadedRun& drawn, const fs::path& data, GridFrame& frame) {
  std::map<std::uint32_t, std::vector<std::array<int, 4>>> paths;  // agent → x, y, colour, role
  std::set<int> evader_ids;
  for (const auto& [tick, poses] : drawn.drawn)
    for (const Pose& p : poses) {
      if (p.role == 1) evader_ids.insert(static_cast<int>(p.id));
      frame.width = std::max(frame.width, p.x + 1);
      frame.height = std::max(frame.height, p.y + 1);
    }
  auto colourOf = [&](int evader) {
    auto it = evader_ids.find(evader);
    return it == evader_ids.end() ? 1 : 2 + static_cast<int>(std::distance(evader_ids.begin(), it));
  };
  for (const auto& [tick, poses] : drawn.drawn)
    for (const Pose& p : poses)
      paths[p.id].push_back(
          {p.x, p.y, p.role == 1 ? colourOf(static_cast<int>(p.id)) : colourOf(p.group), p.role});
  std::ofstream pursuers(data / "grid_pursuers.dat"), evaders(data / "grid_evaders.dat");
  for (const auto& [id, points] : paths) {
    std::ofstream& f = points.front()[3] == 1 ? evaders : pursuers;
    for (const auto& p : points) f << p[0] << " " << p[1] << " " << p[2] << "\n";
    f << "\n\n";
  }
}

std::vector<std::string> fieldsOf(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> fields;
  for (std::string f; in >> f;) fields.push_back(f);
  return fields;
}

// `text` as a positive number (a whole one up to 10^9 when `whole`); nullopt when it is not one.
std::optional<double> positive(const std::string& text, bool whole) {
  if (text.empty() || text.front() == '-' || text.front() == '+') return std::nullopt;
  try {
    std::size_t used = 0;
    const double v = whole ? static_cast<double>(std::stoul(text, &used)) : std::stod(text, &used);
    if (used == text.size() && v > 0 && std::isfinite(v) && (!whole || v <= 1e9)) return v;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

// The header's column of each name the curve needs, or the first name it lacks.
Result<std::map<std::string, std::size_t>> scalingColumns(const std::vector<std::string>& header) {
  std::map<std::string, std::size_t> at;
  for (const char* name : {"grid", "planner", "agents", "status", "agent_steps_per_s"}) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) return Error{std::string("the header line has no column '") + name + "'"};
    at[name] = static_cast<std::size_t>(it - header.begin());
  }
  return at;
}

// One row into `scaling`; the error says what is wrong with it (without the file and line).
Status addScalingRow(const std::vector<std::string>& row, const std::map<std::string, std::size_t>& at,
                     std::set<std::string>& seen, ScalingCurves& scaling) {
  const std::string& grid = row[at.at("grid")];
  const std::string& planner = row[at.at("planner")];
  const std::string& status = row[at.at("status")];
  std::smatch size;
  if (!std::regex_match(grid, size, std::regex("([0-9]{1,6})x([0-9]{1,6})")))
    return Error{"grid '" + grid + "': expected WIDTHxHEIGHT"};
  if (!std::regex_match(planner, std::regex("[a-z_]+"))) return Error{"planner '" + planner + "'"};
  const auto agents = positive(row[at.at("agents")], true);
  if (!agents) return Error{"agents '" + row[at.at("agents")] + "': expected a positive whole number"};
  const std::string curve = grid + " " + planner, name = curve + " " + row[at.at("agents")];
  if (!seen.insert(name).second) return Error{"a second row for " + name};
  if (status != "ok") {
    scaling.unmeasured.push_back(name + ": " + status);
    return {};
  }
  const auto rate = positive(row[at.at("agent_steps_per_s")], false);
  if (!rate)
    return Error{"agent_steps_per_s '" + row[at.at("agent_steps_per_s")] + "': expected a positive number"};
  auto& points = scaling.curves[{std::stoull(size[1]) * std::stoull(size[2]), curve}];
  points.push_back({static_cast<std::uint32_t>(*agents), *rate});
  std::sort(points.begin(), points.end(), [](auto& a, auto& b) { return a.agents < b.agents; });
  return {};
}

}  // namespace

Result<ScalingCurves> readScaling(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return Error{"--scaling " + file.string() + ": no such file"};
  std::ifstream in(file);
  if (!in) return Error{"--scaling " + file.string() + ": cannot open it"};
  std::optional<std::map<std::string, std::size_t>> at;
  std::size_t width = 0, number = 0;
  std::set<std::string> seen;
  ScalingCurves scaling;
  for (std::string line; std::getline(in, line);) {
    ++number;
    const std::vector<std::string> fields = fieldsOf(line);
    if (fields.empty() || fields.front().front() == '#') continue;
    const std::string where = file.string() + " line " + std::to_string(number) + ": ";
    if (!at) {
      auto columns = scalingColumns(fields);
      if (!columns) return Error{where + columns.error().message + " (not a data file of bench/scale.sh)"};
      at = columns.value();
      width = fields.size();
      continue;
    }
    if (fields.size() != width)
      return Error{where + std::to_string(fields.size()) + " fields, the header has " +
                   std::to_string(width)};
    if (Status added = addScalingRow(fields, *at, seen, scaling); !added)
      return Error{where + added.error().message};
  }
  if (!at)
    return Error{"--scaling " + file.string() +
                 ": no header line naming the columns (not a data file of bench/scale.sh)"};
  if (scaling.curves.empty())
    return Error{"--scaling " + file.string() + ": no measured case (status ok) to plot"};
  return scaling;
}

void writeScalingData(const ScalingCurves& scaling, const fs::path& data) {
  std::size_t k = 0;
  for (const auto& [curve, points] : scaling.curves) {
    std::ofstream out(data / ("scaling_" + std::to_string(++k) + ".dat"));
    for (const ScalingPoint& p : points) out << p.agents << " " << p.steps_per_s << "\n";
  }
}

void writeCurveData(const std::vector<LoadedRun>& runs, const fs::path& data) {
  std::uint32_t episodes = 0, max_tick = 0;
  for (const LoadedRun& r : runs) {
    episodes = std::max<std::uint32_t>(episodes, static_cast<std::uint32_t>(r.run.episodes.size()));
    for (const TickRow& t : r.ticks) max_tick = std::max(max_tick, t.tick);
  }
  std::map<const LoadedRun*, std::map<std::uint32_t, std::array<double, 3>>> tick_means;
  for (const LoadedRun& r : runs) tick_means[&r] = perTickMeans(r);
  for (const auto& [name, members] : grouped(runs)) {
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
                    if (it == m.end() || (k < 2 && tick == 0))
                      return std::nullopt;  // tick 0 reports nothing yet
                    return it->second[static_cast<std::size_t>(k)];
                  });
  }
}

Result<GridFrame> writeGridData(const std::string& scenario, std::uint32_t episode, const LoadedRun& drawn,
                                const fs::path& data) {
  auto frame = writeObstacles(scenario, data);
  if (!frame) return frame;
  writeTrajectories(drawn, data, frame.value());
  if (drawn.drawn.empty())
    return Error{"--episode " + std::to_string(episode) + ": no such episode in " + drawn.dir.string()};
  return frame;
}

}  // namespace pursuit::cli::report
