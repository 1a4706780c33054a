// The page's frames and /state.json from the model (see frames.hpp for the protocol).
#include "pursuit/view/frames.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>

#include "pursuit/core/hex.hpp"
#include "pursuit/runtime/results.hpp"

namespace pursuit::view {

namespace {

using nlohmann::json;

const char* phaseName(protocol::Phase p) {
  switch (p) {
    case protocol::Phase::kRunning:
      return "running";
    case protocol::Phase::kEpisodeOver:
      return "episode_over";
    case protocol::Phase::kRunOver:
      return "run_over";
    case protocol::Phase::kRefused:
      return "refused";
  }
  return "running";
}

// The cells as run lengths, starting with free cells: free, obstacle, free, ...
json obstacleRuns(const std::vector<std::uint8_t>& cells) {
  json runs = json::array();
  std::uint8_t current = 0;
  std::size_t length = 0;
  for (std::uint8_t c : cells) {
    const std::uint8_t cell = c != 0 ? 1 : 0;
    if (cell != current) {
      runs.push_back(length);
      current = cell;
      length = 0;
    }
    ++length;
  }
  runs.push_back(length);
  return runs;
}

json runJson(const RunInfo& r) {
  return {{"width", r.width},
          {"height", r.height},
          {"obstacles", obstacleRuns(r.cells)},
          {"scenario", r.scenario},
          {"seed", std::to_string(r.seed)},
          {"coalition", r.coalition},
          {"planner", r.planner},
          {"scenario_digest", hex16(r.scenario_digest)},
          {"run_id", hex16(r.run_id)}};
}

json epochJson(const EpochView& e) {
  json latency = e.latency_ms ? json(*e.latency_ms) : json(nullptr);
  return {{"number", e.number}, {"start_tick", e.start_tick}, {"decided", e.decided}, {"tsd", e.tsd},
          {"rounds", e.rounds}, {"deliveries", e.deliveries}, {"latency_ms", latency}};
}

json stateJsonOf(const RunModel& model) {
  const DrawnState& s = *model.state();
  json agents = json::array();
  for (const Pose& p : s.agents) agents.push_back({p.id, p.role, p.x, p.y, p.group});
  json omega = json::array();
  for (const auto& [id, value] : model.omegaOf()) omega.push_back({id, value});
  return {{"episode", s.episode},
          {"tick", s.tick},
          {"task_epoch", s.task_epoch},
          {"digest", hex16(s.digest)},
          {"phase", phaseName(s.phase)},
          {"agents", std::move(agents)},
          {"epoch", epochJson(model.epoch())},
          {"omega", std::move(omega)}};
}

json capturesJson(const RunModel& model) {
  json out = json::array();
  for (const Capture& c : model.captures()) out.push_back({c.evader, c.x, c.y, c.tick});
  return out;
}
json lossesJson(const RunModel& model) {
  json out = json::array();
  for (const Loss& l : model.losses()) out.push_back({l.agent, l.episode, l.tick});
  return out;
}
json statusJson(const RunModel& model) {
  return {{"status", nameOf(model.status())}, {"text", model.statusText()}};
}
json seriesJson(const Series& s) {
  json times = json::array(), omega = json::array();
  for (const auto& [episode, ticks] : s.capture_times) times.push_back({episode, ticks});
  for (const auto& [tick, value] : s.omega) omega.push_back({tick, value});
  return {{"capture_times", std::move(times)}, {"omega", std::move(omega)}};
}
json trailsJson(const RunModel& model) {
  json out = json::array();
  for (const auto& [id, trail] : model.trails()) {
    json points = json::array();
    for (const auto& [x, y] : trail) points.push_back({x, y});
    out.push_back({id, std::move(points)});
  }
  return out;
}

}  // namespace

std::string snapshotFrame(const RunModel& model, bool controls) {
  const auto& paper = runtime::paperTable1();
  json j = {{"type", "snapshot"},
            {"source", model.source() == SourceKind::kDds ? "dds" : "replay"},
            {"where", model.where()},
            {"controls", controls},
            {"status", statusJson(model)},
            {"run", model.run() ? runJson(*model.run()) : json(nullptr)},
            {"state", model.state() ? stateJsonOf(model) : json(nullptr)},
            {"trails", trailsJson(model)},
            {"captures", capturesJson(model)},
            {"losses", lossesJson(model)},
            {"series", seriesJson(model.series())},
            {"paper", {{"agr", paper[0].capture_time}, {"yamam", paper[1].capture_time}}}};
  return j.dump();
}

std::string statusFrame(const RunModel& model) {
  json j = statusJson(model);
  j["type"] = "status";
  return j.dump();
}

std::string runFrame(const RunModel& model) {
  json j = runJson(*model.run());
  j["type"] = "run";
  return j.dump();
}

void PlotPoints::add(const RunModel& model) {
  if (model.omegaPoint()) omega.push_back(*model.omegaPoint());
  if (model.captureTime()) capture_time = model.captureTime();
}

std::string stateFrame(const RunModel& model, const PlotPoints& points) {
  json j = stateJsonOf(model);
  j["type"] = "state";
  j["captures"] = capturesJson(model);
  j["losses"] = lossesJson(model);
  j["trails"] = trailsJson(model);
  json omega = json::array();
  for (const auto& [tick, value] : points.omega) omega.push_back({tick, value});
  j["omega_points"] = std::move(omega);
  j["capture_time"] =
      points.capture_time ? json{points.capture_time->first, points.capture_time->second} : json(nullptr);
  return j.dump();
}

std::string stateJson(const RunModel& model) {
  json j = {{"source", model.source() == SourceKind::kDds ? "dds" : "replay"},
            {"status", nameOf(model.status())}};
  if (const auto& s = model.state()) {
    json agents = json::array();
    for (const Pose& p : s->agents)
      agents.push_back({{"id", p.id}, {"role", p.role}, {"x", p.x}, {"y", p.y}, {"group", p.group}});
    j["episode"] = s->episode;
    j["tick"] = s->tick;
    j["phase"] = phaseName(s->phase);
    j["agents"] = std::move(agents);
  }
  return j.dump();
}

}  // namespace pursuit::view
