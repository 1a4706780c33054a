// `pursuit replay --run DIR`: a finished run's trace.jsonl and results.json through the faces of `view`
// (view_faces.hpp), at a pace the page's controls and the terminal's keys set.
#include <algorithm>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "pursuit/cli/process_commands.hpp"
#include "pursuit/runtime/results.hpp"
#include "pursuit/runtime/trace.hpp"
#include "view_faces.hpp"

namespace pursuit::cli {

namespace {

constexpr double kTicksPerSecond = 10;  // at --speed 1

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

// The page's controls, from the server's thread to the replay's.
class Controls {
 public:
  void push(const std::string& text) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (pending_.size() < 64) pending_.push_back(text);
  }
  std::deque<std::string> take() {
    std::lock_guard<std::mutex> lock(mutex_);
    return std::exchange(pending_, {});
  }

 private:
  std::mutex mutex_;
  std::deque<std::string> pending_;
};

// The replay's pace: playing or paused, the speed, and the steps asked for.
struct Pace {
  bool playing = true;
  double speed = 1;
  int steps = 0;

  void apply(view::Key key) {
    if (key == view::Key::kPause) playing = !playing;
    if (key == view::Key::kStep) ++steps, playing = false;
    if (key == view::Key::kFaster) speed = std::min(speed * 2, 1000.0);
    if (key == view::Key::kSlower) speed = std::max(speed / 2, 0.01);
  }
  void apply(const std::string& text) {  // {"op":"pause"|"play"|"step"|"speed","value":X}
    const auto j = nlohmann::json::parse(text, nullptr, false);
    if (!j.is_object() || !j.contains("op") || !j["op"].is_string()) return;
    const std::string op = j["op"];
    if (op == "pause") playing = false;
    if (op == "play") playing = true;
    if (op == "step") ++steps, playing = false;
    if (op == "speed" && j.contains("value") && j["value"].is_number())
      speed = std::clamp(j["value"].get<double>(), 0.01, 1000.0);
  }
  std::string text() const {
    char rate[32];
    std::snprintf(rate, sizeof rate, "%g", kTicksPerSecond * speed);
    return (playing ? "playing, " : "paused, ") + std::string(rate) + " ticks/s";
  }
  std::chrono::nanoseconds period() const {
    return std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / (kTicksPerSecond * speed)));
  }
};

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

// Plays every tick, then the run's end; then, for a long-lived face, waits for q or a signal.
int play(const ReplayedRun& r, ViewFaces& faces, Pace pace, Controls& controls, bool long_lived) {
  faces.map(mapOf(r.run));
  std::size_t k = 0;
  auto next = view::Clock::now();
  while (!stopRequested()) {
    const view::Key key = faces.poll();
    if (key == view::Key::kQuit) return 0;
    pace.apply(key);
    for (const auto& text : controls.take()) pace.apply(text);
    faces.playback(pace.text());
    const auto now = view::Clock::now();
    const bool due = k <= r.ticks.size() && ((pace.playing && now >= next) || pace.steps > 0);
    if (due && k < r.ticks.size()) {
      feedEpoch(r, k, faces);
      faces.replayedTick(stateOf(r, k), r.ticks[k].omega);
      ++k;
    } else if (due) {
      protocol::WorldStateMsg end = stateOf(r, r.ticks.size() - 1);
      end.phase = protocol::Phase::kRunOver;
      end.captured.clear();
      faces.state(end, now);
      ++k;
      if (!long_lived) return 0;
    }
    if (due) {
      pace.steps = std::max(0, pace.steps - 1);
      next = std::max(next + pace.period(), now - pace.period());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(pace.playing && pace.speed > 50 ? 0 : 5));
  }
  return faces.status() == view::RunStatus::kOver ? 0 : 130;
}

}  // namespace

int runReplay(const ReplayArgs& args) {
  auto run = readRunFolder(args.run);
  if (!run) {
    std::cerr << "pursuit replay: " << run.error().message << "\n";
    return kUsageError;
  }
  Controls controls;
  const Face face = defaultFace(args.lines);
  FaceOptions options{
      face, args.serve, true, [&controls](const std::string& text) { controls.push(text); }, {}};
  auto faces = ViewFaces::open(view::SourceKind::kReplay, "run " + args.run, options);
  if (!faces) {
    std::cerr << "pursuit replay: " << faces.error().message << "\n";
    return kUsageError;
  }
  if (auto url = faces.value()->url()) std::cerr << "pursuit replay: the page is at " << *url << std::endl;
  Pace pace;
  pace.playing = !args.paused;
  pace.speed = args.speed;
  const int code =
      play(run.value(), *faces.value(), pace, controls, faces.value()->serving() || face == Face::kTerminal);
  faces.value().reset();
  return code;
}

}  // namespace pursuit::cli
