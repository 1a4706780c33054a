#include "pursuit/runtime/results.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "pursuit/core/hex.hpp"

namespace pursuit::runtime {
namespace {

std::vector<double> captureTimes(const RunResult& run) {
  std::vector<double> times;
  for (const auto& e : run.episodes)
    for (const auto& [id, t] : e.capture_times) times.push_back(t ? *t : run.max_ticks);
  return times;
}

}  // namespace

std::string_view nameOf(LossReason reason) {
  switch (reason) {
    case LossReason::kLease:
      return "lease";
    case LossReason::kReplaced:
      return "replaced";
  }
  assert(false && "a LossReason without a name");
  return "unknown";
}

Summary summarize(const RunResult& run) {
  Summary s;
  s.episodes = static_cast<std::uint32_t>(run.episodes.size());
  std::vector<double> times = captureTimes(run);
  if (times.empty()) return s;
  double captured = 0;
  for (const auto& e : run.episodes) {
    captured += e.captured;
    s.mean_omega += e.mean_omega / s.episodes;
    s.mean_reward += e.mean_reward / s.episodes;
    s.mean_evader_utility += e.mean_evader_utility / s.episodes;
  }
  s.capture_rate = captured / static_cast<double>(times.size());
  s.mean_capture_time = std::accumulate(times.begin(), times.end(), 0.0) / static_cast<double>(times.size());
  double var = 0;
  for (double t : times) var += (t - s.mean_capture_time) * (t - s.mean_capture_time);
  s.stddev_capture_time = times.size() > 1 ? std::sqrt(var / static_cast<double>(times.size() - 1)) : 0.0;
  std::sort(times.begin(), times.end());
  const std::size_t n = times.size();
  s.median_capture_time = n % 2 ? times[n / 2] : (times[n / 2 - 1] + times[n / 2]) / 2.0;
  return s;
}

namespace {

using nlohmann::json;

json episodeJson(const EpisodeRecord& e) {
  json times = json::object();
  for (const auto& [id, t] : e.capture_times) times[std::to_string(id)] = t ? json(*t) : json(nullptr);
  return {{"episode", e.episode},
          {"ticks", e.ticks},
          {"capture_times", times},
          {"captured", e.captured},
          {"mean_omega", e.mean_omega},
          {"mean_reward", e.mean_reward},
          {"mean_evader_utility", e.mean_evader_utility},
          {"refused_moves", e.refused_moves},
          {"digest", hex16(e.digest)},
          {"wall_us", e.wall_us},
          {"absent", e.absent}};
}

json groupsJson(const std::vector<coordinator::Group>& groups) {
  json out = json::array();
  for (const auto& g : groups) out.push_back({{"evader", g.evader}, {"pursuers", g.pursuers}});
  return out;
}

json epochJson(const EpochRecord& ep) {
  return {{"episode", ep.episode},
          {"task_epoch", ep.task_epoch},
          {"start_tick", ep.start_tick},
          {"rounds", ep.rounds},
          {"agreement_us", ep.agreement_us},
          {"deliveries", ep.deliveries},
          {"tsd", ep.tsd},
          {"view", ep.view},
          {"groups", groupsJson(ep.groups)},
          {"initial_groups", groupsJson(ep.initial_groups)}};
}

json lostJson(const LostRecord& l) {
  return {{"agent", l.agent}, {"role", l.role},           {"episode", l.episode},
          {"tick", l.tick},   {"silent_ms", l.silent_ms}, {"reason", std::string(nameOf(l.reason))}};
}

// {total, world: by reason, agents: by id}: the samples the run refused.
json refusedJson(const RefusedRecord& refused) {
  json agents = json::object();
  std::uint64_t total = 0;
  for (const auto& [reason, n] : refused.world) total += n;
  for (const auto& [agent, n] : refused.agents) {
    agents[std::to_string(agent)] = n;
    total += n;
  }
  return {{"total", total}, {"world", refused.world}, {"agents", agents}};
}

json summaryJson(const Summary& s) {
  return {{"episodes", s.episodes},
          {"mean_capture_time", s.mean_capture_time},
          {"median_capture_time", s.median_capture_time},
          {"stddev_capture_time", s.stddev_capture_time},
          {"capture_rate", s.capture_rate},
          {"mean_omega", s.mean_omega},
          {"mean_reward", s.mean_reward},
          {"mean_evader_utility", s.mean_evader_utility}};
}

template <typename T, typename ToJson>
json arrayOf(const std::vector<T>& items, ToJson toJson) {
  json out = json::array();
  for (const T& item : items) out.push_back(toJson(item));
  return out;
}

json gridJson(const RunGrid& grid) {
  json rows = json::array();
  for (int y = 0; y < grid.height; ++y) {
    std::string row(static_cast<std::size_t>(grid.width), '.');
    for (int x = 0; x < grid.width; ++x)
      if (grid.cells[static_cast<std::size_t>(y * grid.width + x)] != 0)
        row[static_cast<std::size_t>(x)] = '#';
    rows.push_back(std::move(row));
  }
  return {{"width", grid.width}, {"height", grid.height}, {"rows", std::move(rows)}};
}

RunGrid gridFromJson(const json& j) {
  RunGrid grid;
  grid.width = j.at("width").get<int>();
  grid.height = j.at("height").get<int>();
  const json& rows = j.at("rows");
  if (grid.width <= 0 || grid.height <= 0 || rows.size() != static_cast<std::size_t>(grid.height))
    throw std::invalid_argument("grid: " + std::to_string(rows.size()) + " rows for a " +
                                std::to_string(grid.width) + "x" + std::to_string(grid.height) + " grid");
  for (const json& row : rows) {
    const auto text = row.get<std::string>();
    if (text.size() != static_cast<std::size_t>(grid.width))
      throw std::invalid_argument("grid: a row of " + std::to_string(text.size()) + " cells, not " +
                                  std::to_string(grid.width));
    for (char c : text) grid.cells.push_back(c == '#' ? 1 : 0);
  }
  return grid;
}

EpochRecord epochFromJson(const json& e) {
  EpochRecord r;
  r.episode = e.at("episode").get<std::uint32_t>();
  r.task_epoch = e.at("task_epoch").get<std::uint32_t>();
  r.start_tick = e.at("start_tick").get<std::uint32_t>();
  r.rounds = e.at("rounds").get<std::uint32_t>();
  r.agreement_us = e.at("agreement_us").get<std::uint64_t>();
  r.deliveries = e.at("deliveries").get<std::uint64_t>();
  r.tsd = e.at("tsd").get<double>();
  return r;
}

LostRecord lostFromJson(const json& l) {
  LostRecord r;
  r.agent = l.at("agent").get<std::uint32_t>();
  r.role = l.at("role").get<std::string>();
  r.episode = l.at("episode").get<std::uint32_t>();
  r.tick = l.at("tick").get<std::uint32_t>();
  return r;
}

}  // namespace

nlohmann::json toJson(const RunResult& run) {
  json other_worlds = json::array();
  for (const auto& o : run.other_worlds)
    other_worlds.push_back({{"participant", o.participant}, {"scenario", o.scenario}, {"run_id", o.run_id}});
  return {{"scenario", run.scenario},
          {"scenario_digest", hex16(run.scenario_digest)},
          {"grid", gridJson(run.grid)},
          {"seed", run.seed},
          {"coalition", run.coalition},
          {"planner", run.planner},
          {"spawn", run.spawn},
          {"max_ticks", run.max_ticks},
          {"episodes", arrayOf(run.episodes, episodeJson)},
          {"epochs", arrayOf(run.epochs, epochJson)},
          {"lost", arrayOf(run.lost, lostJson)},
          {"refused", refusedJson(run.refused)},
          {"other_worlds", other_worlds},
          {"summary", summaryJson(summarize(run))}};
}

std::string formatTable1(const std::vector<RunResult>& runs) {
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line, "%-26s %8s %22s %8s %9s %10s %14s\n", "method + planner", "episodes",
                "capture time mean±sd", "median", "captured", "mean Ω", "evader utility");
  out << line;
  for (const RunResult& r : runs) {
    const Summary s = summarize(r);
    char cell[64];
    std::snprintf(cell, sizeof cell, "%.1f ± %.1f", s.mean_capture_time, s.stddev_capture_time);
    const std::string method = r.coalition + " + " + r.planner;
    std::snprintf(line, sizeof line, "%-26s %8u %22s %8.1f %8.1f%% %9.3f %13.2f%%\n", method.c_str(),
                  s.episodes, cell, s.median_capture_time, 100.0 * s.capture_rate, s.mean_omega,
                  100.0 * s.mean_evader_utility);
    out << line;
  }
  for (const PaperRow& p : paperTable1()) {
    std::snprintf(line, sizeof line, "%-26s %8s %22.3f %8s %9s %10.2f %13.2f%%\n", p.label, "",
                  p.capture_time, "", "", p.omega, p.evader_utility_percent);
    out << line;
  }
  const auto mean_of = [&](const char* method) -> std::optional<double> {
    for (const RunResult& r : runs)
      if (r.coalition == method) return summarize(r).mean_capture_time;
    return std::nullopt;
  };
  const auto yamam = mean_of("yamam"), agr = mean_of("agr");
  if (yamam && agr && *agr > 0) {
    std::snprintf(line, sizeof line, "capture-time ratio yamam/agr: %.3f (the paper's: %.3f)\n",
                  *yamam / *agr, paperTable1()[1].capture_time / paperTable1()[0].capture_time);
    out << line;
  }
  return out.str();
}

Result<RunResult> runFromJson(const nlohmann::json& j) {
  using nlohmann::json;
  try {
    RunResult run;
    run.scenario = j.at("scenario").get<std::string>();
    run.seed = j.at("seed").get<std::uint64_t>();
    run.coalition = j.at("coalition").get<std::string>();
    run.planner = j.at("planner").get<std::string>();
    run.spawn = j.at("spawn").get<std::string>();
    run.max_ticks = j.at("max_ticks").get<std::uint32_t>();
    for (const json& e : j.at("episodes")) {
      EpisodeRecord r;
      r.episode = e.at("episode").get<std::uint32_t>();
      r.ticks = e.at("ticks").get<std::uint32_t>();
      for (const auto& [id, t] : e.at("capture_times").items())
        r.capture_times[static_cast<std::uint32_t>(std::stoul(id))] =
            t.is_null() ? std::nullopt : std::optional<std::uint32_t>(t.get<std::uint32_t>());
      r.captured = e.at("captured").get<std::uint32_t>();
      r.mean_omega = e.at("mean_omega").get<double>();
      r.mean_reward = e.at("mean_reward").get<double>();
      r.mean_evader_utility = e.at("mean_evader_utility").get<double>();
      r.refused_moves = e.at("refused_moves").get<std::uint32_t>();
      run.episodes.push_back(std::move(r));
    }
    if (auto grid = j.find("grid"); grid != j.end()) run.grid = gridFromJson(*grid);
    if (auto digest = j.find("scenario_digest"); digest != j.end())
      run.scenario_digest = std::stoull(digest->get<std::string>(), nullptr, 16);
    if (auto epochs = j.find("epochs"); epochs != j.end())
      for (const json& e : *epochs) run.epochs.push_back(epochFromJson(e));
    if (auto lost = j.find("lost"); lost != j.end())
      for (const json& l : *lost) run.lost.push_back(lostFromJson(l));
    return run;
  } catch (const std::exception& e) {  // json::exception, and std::stoul on an evader id that is no number
    return Error{std::string("not a results.json of pursuit: ") + e.what()};
  }
}

const std::array<PaperRow, 2>& paperTable1() {
  static const std::array<PaperRow, 2> rows{
      {{"paper: AGR (MDP)", 111.925, 0.44, 67.09}, {"paper: YAMAM (Q-learning)", 74.0, 0.52, 65.81}}};
  return rows;
}

}  // namespace pursuit::runtime
