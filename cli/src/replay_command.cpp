// `pursuit replay --run DIR`: a finished run's trace.jsonl and results.json through the faces of `view`
// (view_faces.hpp), at a pace the page's controls and the terminal's keys set.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>

#include "pursuit/cli/process_commands.hpp"
#include "pursuit/runtime/results.hpp"
#include "pursuit/runtime/trace.hpp"
#include "replay_pacing.hpp"
#include "view_faces.hpp"

namespace pursuit::cli {

namespace {

// The run folder read back: its settings and grid, epochs and losses, and every tick of its trace.
struct ReplayedRun {
  runtime::RunResult run;
  std::vector<runtime::TraceTick> ticks;
};

// The trace is of the run results.json describes: every agent on a free cell of its grid, no episode past
// its last. A trace beside another run's results.json would be shown on the wrong map: refused.
Status traceFitsRun(const ReplayedRun& r) {
  const runtime::RunGrid& g = r.run.grid;
  for (std::size_t k = 0; k < r.ticks.size(); ++k) {
    const std::string where = "trace.jsonl line " + std::to_string(k + 1) + ": ";
    const std::string apart = " (trace.jsonl and results.json are not of one run)";
    if (r.ticks[k].episode > r.run.episodes.size())
      return Error{where + "episode " + std::to_string(r.ticks[k].episode) + ", but results.json has " +
                   std::to_string(r.run.episodes.size()) + apart};
    for (const auto& a : r.ticks[k].agents) {
      const std::string at =
          "agent " + std::to_string(a.id) + " at (" + std::to_string(a.x) + ", " + std::to_string(a.y) + ")";
      if (a.x < 0 || a.y < 0 || a.x >= g.width || a.y >= g.height)
        return Error{where + at + " is outside results.json's " + std::to_string(g.width) + "x" +
                     std::to_string(g.height) + " grid" + apart};
      if (g.cells[static_cast<std::size_t>(a.y * g.width + a.x)] != 0)
        return Error{where + at + " stands on an obstacle of results.json's grid" + apart};
    }
  }
  return {};
}

Result<ReplayedRun> readRunFolder(const std::filesystem::path& dir) {
  std::vector<std::string> missing;
  for (const char* name : {"trace.jsonl", "results.json"})
    if (!std::filesystem::is_regular_file(dir / name)) missing.push_back(name);
  if (!missing.empty())
    return Error{dir.string() + " has no " +
                 (missing.size() == 2 ? "trace.jsonl and no results.json" : missing[0]) +
                 " (a run folder of pursuit sim, world or launch --out holds both)"};
  ReplayedRun out;
  std::ifstream results(dir / "results.json");
  nlohmann::json j = nlohmann::json::parse(results, nullptr, false);
  if (j.is_discarded()) return Error{(dir / "results.json").string() + ": not JSON"};
  auto run = runtime::runFromJson(j);
  if (!run) return Error{(dir / "results.json").string() + ": " + run.error().message};
  out.run = std::move(run).value();
  if (out.run.grid.cells.empty())
    return Error{(dir / "results.json").string() +
                 " has no grid (written by an older pursuit): run it again"};
  std::ifstream trace(dir / "trace.jsonl");
  std::string line;
  for (int number = 1; std::getline(trace, line); ++number) {
    auto tick = runtime::parseTraceLine(line);
    if (!tick)
      return Error{(dir / "trace.jsonl").string() + " line " + std::to_string(number) + ": " +
                   tick.error().message};
    out.ticks.push_back(std::move(tick).value());
  }
  if (out.ticks.empty()) return Error{(dir / "trace.jsonl").string() + " is empty"};
  if (Status fits = traceFitsRun(out); !fits) return Error{dir.string() + ": " + fits.error().message};
  return out;
}

protocol::GridMapMsg mapOf(const runtime::RunResult& run) {
  protocol::GridMapMsg map;
  map.width = static_cast<std::uint16_t>(run.grid.width);
  map.height = static_cast<std::uint16_t>(run.grid.height);
  map.cells = run.grid.cells;
  map.scenario = run.scenario;
  map.seed = run.seed;
  map.coalition = run.coalition;
  map.planner = run.planner;
  map.scenario_digest = run.scenario_digest;
  return map;
}

// The world state of trace line k: its positions and groups as written, the phase from where it stands in
// its episode, and as captured the evaders of line k-1 that are gone and were not lost (results.json).
protocol::WorldStateMsg stateOf(const ReplayedRun& r, std::size_t k) {
  const runtime::TraceTick& t = r.ticks[k];
  protocol::WorldStateMsg st;
  st.episode = t.episode;
  st.tick = t.tick;
  st.task_epoch = t.task_epoch;
  for (const auto& a : t.agents)
    st.agents.push_back({a.id, static_cast<std::uint8_t>(a.role), static_cast<std::int16_t>(a.x),
                         static_cast<std::int16_t>(a.y), a.group});
  const bool last_of_episode = k + 1 == r.ticks.size() || r.ticks[k + 1].episode != t.episode;
  st.phase = last_of_episode ? protocol::Phase::kEpisodeOver : protocol::Phase::kRunning;
  for (const auto& e : r.run.epochs)
    if (e.task_epoch == t.task_epoch) st.epoch_start_tick = e.start_tick;
  if (k == 0 || r.ticks[k - 1].episode != t.episode) return st;
  std::set<std::uint32_t> present;
  for (const auto& a : t.agents) present.insert(a.id);
  for (const auto& a : r.ticks[k - 1].agents) {
    const bool lost = std::any_of(r.run.lost.begin(), r.run.lost.end(), [&](const runtime::LostRecord& l) {
      return l.agent == a.id && l.episode == t.episode;
    });
    if (a.role == 1 && present.count(a.id) == 0 && !lost) st.captured.push_back(a.id);
  }
  return st;
}

void feedEpoch(const ReplayedRun& r, std::size_t k, ViewFaces& faces) {
  const runtime::TraceTick& t = r.ticks[k];
  if (k > 0 && r.ticks[k - 1].task_epoch == t.task_epoch) return;
  for (const auto& e : r.run.epochs)
    if (e.task_epoch == t.task_epoch && e.episode == t.episode)
      faces.epochRecord(e.task_epoch, e.tsd, e.rounds, e.deliveries,
                        e.agreement_us == 0
                            ? std::nullopt
                            : std::optional<double>(static_cast<double>(e.agreement_us) / 1e3));
}

// The ticks of a run folder's trace, then the run's end (the trace has no line for it).
class TraceSource final : public ReplaySource {
 public:
  explicit TraceSource(const ReplayedRun& r) : r_(r) {}
  void begin(ViewFaces& faces) override { faces.map(mapOf(r_.run)); }
  bool tick(ViewFaces& faces) override {
    if (k_ == r_.ticks.size()) return false;
    feedEpoch(r_, k_, faces);
    faces.replayedTick(stateOf(r_, k_), r_.ticks[k_].omega);
    ++k_;
    return true;
  }
  void end(ViewFaces& faces) override {
    protocol::WorldStateMsg last = stateOf(r_, r_.ticks.size() - 1);
    last.phase = protocol::Phase::kRunOver;
    last.captured.clear();
    faces.state(last, view::Clock::now());
  }

 private:
  const ReplayedRun& r_;
  std::size_t k_ = 0;
};

}  // namespace

int runReplay(const ReplayArgs& args) {
  if (args.run.empty() == args.recording.empty()) {
    std::cerr << "pursuit replay: give either --run DIR (a run folder) or FILE.mcap (a recording)\n";
    return kUsageError;
  }
  if (!args.recording.empty()) return runReplayRecording(args);
  auto run = readRunFolder(args.run);
  if (!run) {
    std::cerr << "pursuit replay: " << run.error().message << "\n";
    return kUsageError;
  }
  TraceSource source(run.value());
  const int code = replayThroughFaces(args, "run " + args.run, source);
  return code;
}

}  // namespace pursuit::cli
