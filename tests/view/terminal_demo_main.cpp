// terminal_demo: the terminal face on a synthetic run, for tests/view/terminal.sh and for looking at it. An
// 80×80 grid with walls, 8 pursuers chasing 4 evaders (pursuer 7 spare), an evader captured and a pursuer
// lost in the first episode, episodes of 60 ticks, one agreement per task epoch; the model fed through its
// on*() methods as a viewer would be. Keys as a replay's: space pause/play, n or → step, +/- speed, q quit.
//
//   terminal_demo [--paused] [--pause-at EPISODE:TICK] [--ticks-per-second N]
//   exit 0 on q, 1 when the terminal cannot be opened, 2 on a bad argument
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <random>
#include <string>
#include <thread>

#include "pursuit/view/terminal.hpp"

namespace {

using namespace pursuit;
constexpr int kSize = 80;
constexpr std::uint32_t kEpisodeTicks = 60;

struct Rect {
  int x, y, w, h;
};
constexpr Rect kWalls[] = {{24, 8, 1, 20},  {40, 54, 25, 1}, {64, 18, 1, 25}, {8, 62, 20, 1},
                           {28, 32, 15, 1}, {8, 8, 4, 4},    {48, 30, 5, 5},  {22, 45, 6, 4},
                           {70, 62, 5, 5},  {34, 12, 6, 6},  {55, 5, 8, 3}};

class DemoRun {
 public:
  DemoRun() : model_(view::SourceKind::kReplay, "demo (synthetic)") {
    map_.width = map_.height = kSize;
    map_.cells.assign(kSize * kSize, 0);
    for (const Rect& r : kWalls)
      for (int y = r.y; y < r.y + r.h; ++y)
        for (int x = r.x; x < r.x + r.w; ++x) map_.cells[static_cast<std::size_t>(y * kSize + x)] = 1;
    map_.scenario = "demo";
    map_.run_id = 42;
    map_.seed = 7;
    map_.coalition = "yamam";
    map_.planner = "qlearning";
    map_.scenario_digest = 0x0123456789abcdefULL;
    model_.onMap(map_);
    spawn();
    publish();
  }
  const view::RunModel& model() const { return model_; }
  bool at(std::uint32_t episode, std::uint32_t tick) const {
    return state_.episode == episode && state_.tick == tick;
  }

  // One tick of the synthetic game: every agent one step, then its events, then the state published.
  void step() {
    state_.captured.clear();
    if (state_.tick + 1 >= kEpisodeTicks) {
      state_.phase = protocol::Phase::kEpisodeOver;
      if (state_.tick >= kEpisodeTicks) {
        ++state_.episode;
        spawn();
        publish();
        return;
      }
    }
    ++state_.tick;
    for (auto& a : state_.agents) move(a);
    if (state_.episode == 1 && state_.tick == 30) leave(103, true);  // captured
    if (state_.episode == 1 && state_.tick == 45) leave(6, false);   // lost
    publish();
  }

 private:
  bool free(int x, int y) const {
    if (x < 0 || y < 0 || x >= kSize || y >= kSize || map_.cells[static_cast<std::size_t>(y * kSize + x)])
      return false;
    return std::none_of(state_.agents.begin(), state_.agents.end(),
                        [&](const protocol::AgentPoseMsg& a) { return a.x == x && a.y == y; });
  }
  void spawn() {
    state_.agents.clear();
    state_.tick = 0;
    state_.phase = protocol::Phase::kRunning;
    state_.task_epoch = state_.episode * 2;
    state_.epoch_start_tick = 0;
    const int evader_at[4][2] = {{15, 15}, {65, 60}, {40, 25}, {12, 50}};
    for (std::uint32_t e = 0; e < 4; ++e)
      state_.agents.push_back({100 + e, 1, static_cast<std::int16_t>(evader_at[e][0]),
                               static_cast<std::int16_t>(evader_at[e][1]), -1});
    for (std::uint32_t p = 0; p < 8; ++p) {
      const int group = p == 7 ? -1 : static_cast<int>(100 + p / 2);
      state_.agents.push_back(
          {p, 0, static_cast<std::int16_t>(5 + p * 9), static_cast<std::int16_t>(2 + p % 3), group});
    }
    agree();
  }
  // Evaders and the spare pursuer wander; a pursuer steps toward its evader where the cell is free.
  void move(protocol::AgentPoseMsg& a) {
    int dx = 0, dy = 0;
    auto target = std::find_if(
        state_.agents.begin(), state_.agents.end(),
        [&](const protocol::AgentPoseMsg& e) { return e.agent_id == static_cast<std::uint32_t>(a.group); });
    if (a.role == 0 && a.group >= 0 && target != state_.agents.end()) {
      dx = (target->x > a.x) - (target->x < a.x);
      dy = (target->y > a.y) - (target->y < a.y);
      if (dx != 0 && dy != 0) (rng_() % 2 ? dx : dy) = 0;
    } else {
      const int d = static_cast<int>(rng_() % 5);
      dx = d == 1 ? 1 : d == 2 ? -1 : 0;
      dy = d == 3 ? 1 : d == 4 ? -1 : 0;
    }
    if (free(a.x + dx, a.y + dy)) {
      a.x = static_cast<std::int16_t>(a.x + dx);
      a.y = static_cast<std::int16_t>(a.y + dy);
    }
  }
  void leave(std::uint32_t id, bool captured) {
    std::erase_if(state_.agents, [&](const protocol::AgentPoseMsg& a) { return a.agent_id == id; });
    if (!captured) return;
    state_.captured.push_back(id);
    for (auto& a : state_.agents)
      if (a.group == static_cast<int>(id)) a.group = -1;
    ++state_.task_epoch;
    state_.epoch_start_tick = state_.tick;
    agree();
  }
  // The task epoch's agreement: every pursuer's commit of round 0 on the view of all pursuers.
  void agree() { pending_commits_ = true; }
  void publish() {
    const auto now = view::Clock::now();
    model_.onState(state_, now);
    if (pending_commits_) {
      pending_commits_ = false;
      std::vector<std::uint32_t> view;
      for (const auto& a : state_.agents)
        if (a.role == 0) view.push_back(a.agent_id);
      for (std::uint32_t id : view) model_.onCommit({state_.task_epoch, 0, id, 1, 2, view, 3.25, 7}, now);
    }
    for (const auto& a : state_.agents)
      if (a.role == 0) {  // each pursuer's advert of the epoch, with its Ω
        protocol::SkillAdvertMsg advert;
        advert.epoch = state_.task_epoch;
        advert.agent_id = a.agent_id;
        advert.omega = 0.1 + 0.05 * a.agent_id + 0.001 * state_.tick;
        model_.onAdvert(advert, now);
      }
  }

  protocol::GridMapMsg map_;
  protocol::WorldStateMsg state_;
  view::RunModel model_;
  std::mt19937 rng_{7};
  bool pending_commits_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  bool paused = false;
  double rate = 10;  // ticks a second
  std::optional<std::pair<unsigned, unsigned>> pause_at;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--paused") {
      paused = true;
    } else if (unsigned e = 0, t = 0;
               arg == "--pause-at" && i + 1 < argc && std::sscanf(argv[i + 1], "%u:%u", &e, &t) == 2) {
      pause_at = {e, t};
      ++i;
    } else if (arg == "--ticks-per-second" && i + 1 < argc && std::atof(argv[i + 1]) > 0) {
      rate = std::atof(argv[++i]);
    } else {
      std::fprintf(stderr,
                   "terminal_demo: unknown argument '%s' (--paused, --pause-at E:T, --ticks-per-second N)\n",
                   argv[i]);
      return 2;
    }
  }
  auto opened = view::TerminalView::open(true);
  if (!opened) {
    std::fprintf(stderr, "terminal_demo: %s\n", opened.error().message.c_str());
    return 1;
  }
  auto& term = *opened.value();
  DemoRun run;
  auto next = view::Clock::now();
  for (;;) {
    for (view::Key k = term.poll(); k != view::Key::kNone; k = term.poll()) {
      if (k == view::Key::kQuit) return 0;
      if (k == view::Key::kPause) paused = !paused;
      if (k == view::Key::kStep) run.step();
      if (k == view::Key::kFaster) rate = std::min(rate * 2, 1000.0);
      if (k == view::Key::kSlower) rate = std::max(rate / 2, 0.25);
    }
    char playback[48];
    std::snprintf(playback, sizeof playback, "%s, %g ticks/s", paused ? "paused" : "playing", rate);
    term.showPlayback(playback);
    if (!paused && view::Clock::now() >= next) {
      run.step();
      if (pause_at && run.at(pause_at->first, pause_at->second)) paused = true;
      next = view::Clock::now() + std::chrono::microseconds(static_cast<long>(1e6 / rate));
    }
    term.draw(run.model());
    std::this_thread::sleep_for(std::chrono::milliseconds(10));  // the frame interval
  }
}
