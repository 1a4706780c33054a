// `pursuit report`: the runs read back from their folders (results.json, trace.jsonl), grouped by method and
// planner, and the statistics over a group's runs (report_parts.hpp). Calling thread only.
#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "pursuit/runtime/trace.hpp"
#include "report_parts.hpp"

namespace pursuit::cli::report {
namespace {

using nlohmann::json;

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
      return Error{(dir / "trace.jsonl").string() + " line " + std::to_string(number) + ": " +
                   tick.error().message};
    const runtime::TraceTick& t = tick.value();
    out.ticks.push_back({t.episode, t.tick, t.omega, t.reward, t.evader_utility});
    if (t.episode != drawn_episode) continue;
    auto& poses = out.drawn[t.tick];
    for (const runtime::TracePose& a : t.agents) poses.push_back({a.id, a.role, a.x, a.y, a.group});
  }
  return {};
}

// The run folders `--run DIR` names: DIR itself, or its subfolders holding a results.json (sorted).
Result<std::vector<fs::path>> runsIn(const std::string& d) {
  const fs::path dir(d);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return Error{"--run " + d + ": not a folder"};
  std::vector<fs::path> found;
  if (fs::exists(dir / "results.json")) {
    found.push_back(dir);
  } else {
    for (const auto& entry : fs::directory_iterator(dir, ec))
      if (entry.is_directory() && fs::exists(entry.path() / "results.json")) found.push_back(entry.path());
    std::sort(found.begin(), found.end());
  }
  if (found.empty()) return Error{"--run " + d + ": no results.json in it or in its subfolders"};
  return found;
}

}  // namespace

Result<std::vector<LoadedRun>> loadRuns(const std::vector<std::string>& dirs, std::uint32_t drawn_episode) {
  std::vector<LoadedRun> runs;
  for (const std::string& d : dirs) {
    auto found = runsIn(d);
    if (!found) return found.error();
    for (const fs::path& p : found.value()) {
      LoadedRun r;
      if (Status read = readRun(p, drawn_episode, r); !read) return read.error();
      runs.push_back(std::move(r));
    }
  }
  return runs;
}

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

std::vector<Group> grouped(const std::vector<LoadedRun>& runs) {
  std::vector<Group> groups;
  for (const LoadedRun& r : runs) {
    auto it = std::find_if(groups.begin(), groups.end(), [&](auto& g) { return g.first == label(r.run); });
    if (it == groups.end())
      groups.push_back({label(r.run), {&r}});
    else
      it->second.push_back(&r);
  }
  std::stable_sort(groups.begin(), groups.end(), [](const auto& a, const auto& b) {
    const bool ya = a.second.front()->run.coalition == "yamam",
               yb = b.second.front()->run.coalition == "yamam";
    return ya != yb ? ya : a.first < b.first;
  });
  return groups;
}

double captureMean(const runtime::EpisodeRecord& e, std::uint32_t max_ticks) {
  double sum = 0;
  for (const auto& [id, t] : e.capture_times) sum += t ? *t : max_ticks;
  return e.capture_times.empty() ? 0.0 : sum / static_cast<double>(e.capture_times.size());
}

}  // namespace pursuit::cli::report
