// The channel feed (channels.hpp): the sample's CDR on its topic's channel, and what the run model now
// holds written as the derived channels' JSON (viz_json.hpp). A map gives the scene its obstacles (one
// entity, in every later scene update too while it is small, so that the latched update is whole); a state
// gives the grid and the scene when due, and the metrics; a state or a commit may give events.
#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>
#include <variant>

#include "pursuit/view/cdr.hpp"
#include "pursuit/view/channels.hpp"
#include "viz_json.hpp"

namespace pursuit::view {

namespace {

using viz::LogLevel;

// Obstacles of at most this much JSON go with every scene update; a bigger set only with the map.
constexpr std::size_t kInlineObstacles = 64 * 1024;
// A map of more runs of obstacles than this (about 4 MB of cubes) has none in the scene, which a viewer
// could not draw at speed; /viz/grid shows every cell of any map. Told once on /viz/events.
constexpr std::size_t kMaxObstacleCubes = 20000;

std::string fixed(double value, int digits) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

}  // namespace

// What the events have told so far, and what the feed keeps between calls so as not to allocate it anew.
struct ChannelFeed::Told {
  std::optional<std::uint32_t> episode;     // of the captures told
  std::size_t captures = 0;                 // of that episode's
  std::size_t losses = 0;                   // of the run's
  std::optional<std::uint32_t> epoch_seen;  // the task epoch seen last, and whether its decision was told
  bool decided = false;
  bool over = false;
  bool refused = false;

  std::string obstacles;                    // the map's obstacles entity
  bool obstacles_inline = false;            // small enough to go with every scene update
  std::optional<std::uint64_t> warned_run;  // the run whose map was told too big for the scene
  std::vector<std::uint8_t> cells;
  std::size_t sizes[kDerivedCount] = {};  // each derived message's last size: the next one's reserve

  // Writes one derived message with `write(text)` into a string reserved at the kind's last size.
  template <class Write>
  void emit(Derived derived, std::uint64_t ns, std::vector<ChannelMessage>& out, Write&& write) {
    std::string text;
    text.reserve(sizes[static_cast<int>(derived)] + 64);
    write(text);
    sizes[static_cast<int>(derived)] = text.size();
    out.push_back({channelOf(derived), ns, ns, std::move(text)});
  }

  void log(std::uint64_t ns, LogLevel level, const std::string& message, std::vector<ChannelMessage>& out) {
    emit(Derived::kEvents, ns, out, [&](std::string& text) { viz::appendLog(text, ns, level, message); });
  }

  void tellCaptures(const RunModel& model, std::uint64_t ns, std::vector<ChannelMessage>& out) {
    const auto& state = model.state();
    if (!state) return;
    const auto& seen = model.captures();
    if (episode != state->episode || seen.size() < captures) captures = 0;
    episode = state->episode;
    for (; captures < seen.size(); ++captures) {
      const Capture& c = seen[captures];
      log(ns, LogLevel::kInfo,
          "episode " + std::to_string(state->episode) + ", tick " + std::to_string(c.tick) + ": evader " +
              std::to_string(c.evader) + " captured at (" + std::to_string(c.x) + ", " + std::to_string(c.y) +
              ")",
          out);
    }
  }

  void tellEpoch(const EpochView& epoch, std::uint64_t ns, std::vector<ChannelMessage>& out) {
    if (epoch_seen != epoch.number) {
      if (epoch_seen)
        log(ns, LogLevel::kInfo,
            "task epoch " + std::to_string(epoch.number) + " reopened at tick " +
                std::to_string(epoch.start_tick),
            out);
      epoch_seen = epoch.number;
      decided = false;
    }
    if (!epoch.decided || std::exchange(decided, true)) return;
    log(ns, LogLevel::kInfo,
        "task epoch " + std::to_string(epoch.number) + " decided: TSD " + fixed(epoch.tsd, 3) + ", " +
            std::to_string(epoch.rounds) + " round(s), " + std::to_string(epoch.deliveries) +
            " deliveries, " +
            (epoch.latency_ms ? "agreement in " + fixed(*epoch.latency_ms, 1) + " ms"
                              : "no latency measured"),
        out);
  }

  // What is new since the last call: captures, an epoch reopened or decided, agents lost, the run's end.
  void tellEvents(const RunModel& model, const EpochView& epoch, std::uint64_t ns,
                  std::vector<ChannelMessage>& out) {
    tellCaptures(model, ns, out);
    if (model.state()) tellEpoch(epoch, ns, out);
    const auto& lost = model.losses();
    for (losses = std::min(losses, lost.size()); losses < lost.size(); ++losses) {
      const Loss& l = lost[losses];
      log(ns, LogLevel::kWarning,
          "agent " + std::to_string(l.agent) + " lost: episode " + std::to_string(l.episode) + ", tick " +
              std::to_string(l.tick) + " is the first state without it",
          out);
    }
    if (model.status() == RunStatus::kRefused && !std::exchange(refused, true))
      log(ns, LogLevel::kError, model.statusText(), out);
    if (model.status() == RunStatus::kOver && !std::exchange(over, true))
      log(ns, LogLevel::kInfo, model.statusText(), out);
  }

  // A new map: its obstacles entity, sent at once in an update that clears the scene of the run before.
  void takeMap(const RunModel& model, std::uint64_t ns, std::vector<ChannelMessage>& out) {
    if (!model.run()) return;
    const RunInfo& run = *model.run();
    const std::size_t runs = viz::obstacleRuns(run);
    const bool cubes = runs <= kMaxObstacleCubes;
    obstacles = viz::obstaclesEntity(run, ns, cubes);
    if (!cubes && warned_run != run.run_id) {
      warned_run = run.run_id;
      log(ns, LogLevel::kWarning,
          "map " + std::to_string(run.width) + "x" + std::to_string(run.height) + ": " +
              std::to_string(runs) + " runs of obstacles, more than the scene draws (" +
              std::to_string(kMaxObstacleCubes) + "); /viz/scene shows none of them, /viz/grid every cell",
          out);
    }
    obstacles_inline = obstacles.size() <= kInlineObstacles;
    emit(Derived::kScene, ns, out, [&](std::string& text) { viz::appendSceneOf(text, obstacles, ns, true); });
  }

  void draw(const RunInfo& run, const DrawnState& state, std::uint64_t ns, std::vector<ChannelMessage>& out) {
    viz::gridCells(run, state, cells);
    emit(Derived::kGrid, ns, out, [&](std::string& text) { viz::appendGrid(text, run, cells, ns); });
    const std::string_view also = obstacles_inline ? std::string_view(obstacles) : std::string_view{};
    emit(Derived::kScene, ns, out, [&](std::string& text) { viz::appendScene(text, run, state, ns, also); });
  }
};

void ChannelFeed::take(const RunModel& model, const protocol::Message& sample, std::uint64_t log_time_ns,
                       std::vector<ChannelMessage>& out) {
  out.push_back({channelOf(protocol::topicOf(sample)), log_time_ns, log_time_ns, encodeCdr(sample)});
  if (!told_) told_ = std::make_shared<Told>();
  Told& told = *told_;
  if (std::holds_alternative<protocol::GridMapMsg>(sample)) {
    told.takeMap(model, log_time_ns, out);
    drawn_pending_ = true;  // the run's first state is drawn whenever it comes
    return;
  }
  const auto* state = std::get_if<protocol::WorldStateMsg>(&sample);
  if (state == nullptr && !std::holds_alternative<protocol::RoleCommitMsg>(sample)) return;
  const EpochView epoch = model.epoch();
  if (state != nullptr && model.run() && model.state()) {
    const bool due = drawn_pending_ || log_time_ns >= last_drawn_ns_ + kDerivedPeriodNs ||
                     state->phase != protocol::Phase::kRunning;
    if (due) {
      told.draw(*model.run(), *model.state(), log_time_ns, out);
      last_drawn_ns_ = log_time_ns;
      drawn_pending_ = false;
    }
    told.emit(Derived::kMetrics, log_time_ns, out, [&](std::string& text) {
      viz::appendMetrics(text, *model.state(), state->omega, epoch, model.captures().size());
    });
  }
  told.tellEvents(model, epoch, log_time_ns, out);
}

void ChannelFeed::reset() {
  told_.reset();
  last_drawn_ns_ = 0;
  drawn_pending_ = false;
}

}  // namespace pursuit::view
