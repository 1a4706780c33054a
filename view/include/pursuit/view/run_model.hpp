// What a view knows of the run it watches: the map and the run's settings, the latest world state, short
// trails, the captures and losses of the episode, the task epoch's agreement (its coalition's TSD, rounds,
// deliveries and latency as this viewer saw it), each pursuer's Ω and the series the plots draw (capture
// time per episode, mean Ω per tick of the episode). Fed the samples of the run's world as received (DDS) or
// read back from a finished run (replay); every face (lines, terminal, page) draws from it. Not thread-safe:
// one owner, or a lock around it (LockedModel).
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pursuit/protocol/messages.hpp"

namespace pursuit::view {

using Clock = std::chrono::steady_clock;

// Where the stream comes from: a DDS domain, or a finished run replayed.
enum class SourceKind { kDds, kReplay };

// The view's own state, for its status line: nothing yet, a run being played, over, refused by its world.
enum class RunStatus { kWaiting, kRunning, kOver, kRefused };
const char* nameOf(RunStatus s);  // "waiting", "running", "over", "refused"

struct Pose {
  std::uint32_t id = 0;
  int role = 0;  // 0 pursuer, 1 evader
  int x = 0, y = 0;
  int group = -1;  // a pursuer: the evader it pursues, -1 spare; an evader: -1
};

// A world state as drawn: the positions and groups exactly as received.
struct DrawnState {
  std::uint32_t episode = 0;
  std::uint32_t tick = 0;
  std::uint32_t task_epoch = 0;
  std::uint64_t digest = 0;
  protocol::Phase phase = protocol::Phase::kRunning;
  std::vector<Pose> agents;
};

// The run, from its map: the grid and the settings every process of the run shares.
struct RunInfo {
  int width = 0, height = 0;
  std::vector<std::uint8_t> cells;  // row-major, 1 = obstacle
  std::string scenario;
  std::uint64_t seed = 0;
  std::string coalition;  // yamam or agr
  std::string planner;
  std::uint64_t scenario_digest = 0;
  std::uint64_t run_id = 0;
};

struct Capture {
  std::uint32_t evader = 0;
  int x = 0, y = 0;  // where it was cornered
  std::uint32_t tick = 0;
};
struct Loss {
  std::uint32_t agent = 0;
  std::uint32_t episode = 0;
  std::uint32_t tick = 0;  // the first state without it
};

// The task epoch's agreement as this viewer saw it (DDS; a replay knows only the epoch's number).
struct EpochView {
  std::uint32_t number = 0;
  std::uint32_t start_tick = 0;
  bool decided = false;  // a commit of this epoch from every pursuer of its view was seen
  // As results.json counts them: the TSD of the highest committed round, that round + 1, and the sum over
  // the committers of the coalition samples each read until it decided (its latest commit's count).
  double tsd = 0;
  std::uint32_t rounds = 0;
  std::uint64_t deliveries = 0;
  // The epoch's start (its first state or advert seen, whichever came first) to its last commit seen, on
  // this viewer's clock; in a replay, the world's agreement_us.
  std::optional<double> latency_ms;
};

struct Series {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> capture_times;  // (episode, ticks), episodes over
  std::vector<std::pair<std::uint32_t, double>> omega;                 // (tick, mean Ω), this episode
};

class RunModel {
 public:
  static constexpr std::size_t kTrail = 8;  // positions kept per agent, the latest last

  RunModel(SourceKind source, std::string where);  // where: "domain 0", "run out/demo/yamam"

  // The stream, in the order the world sent it. A state before any map is the caller's to hold back.
  void onMap(const protocol::GridMapMsg& map);
  void onState(const protocol::WorldStateMsg& state, Clock::time_point at);
  void onAdvert(const protocol::SkillAdvertMsg& advert, Clock::time_point at);
  void onCommit(const protocol::RoleCommitMsg& commit, Clock::time_point at);
  // A replay's tick: its state and the mean Ω its trace line records.
  void onReplayedTick(const protocol::WorldStateMsg& state, double mean_omega);
  // A replay's record of a task epoch's agreement (results.json's epochs[]): what its commits said.
  // latency_ms: none when the world measured none (agreement_us 0: a run in one process).
  void onEpochRecord(std::uint32_t number, double tsd, std::uint32_t rounds, std::uint64_t deliveries,
                     std::optional<double> latency_ms);
  // The run's world is gone and the next map starts a new run (a long-lived viewer): forget this one.
  void reset();

  SourceKind source() const { return source_; }
  const std::string& where() const { return where_; }
  RunStatus status() const { return status_; }
  std::string statusText() const;  // "waiting for a world on domain 0", "run over", "refused: ..."
  const std::optional<RunInfo>& run() const { return run_; }
  const std::optional<DrawnState>& state() const { return state_; }
  const std::map<std::uint32_t, std::deque<std::pair<int, int>>>& trails() const { return trails_; }
  const std::vector<Capture>& captures() const { return captures_; }  // this episode's
  const std::vector<Loss>& losses() const { return losses_; }         // the run's
  EpochView epoch() const;                                            // the current task epoch's
  // pursuer → the Ω of its latest advert (what its coalition was formed with); none in a replay
  const std::map<std::uint32_t, double>& omegaOf() const { return omega_of_; }
  const Series& series() const { return series_; }
  // What the last state added to the series, for the frame that carries it.
  const std::optional<std::pair<std::uint32_t, double>>& omegaPoint() const { return omega_point_; }
  const std::optional<std::pair<std::uint32_t, std::uint32_t>>& captureTime() const { return capture_time_; }
  // Increases by one with every change a face should draw.
  std::uint64_t version() const { return version_; }

 private:
  // What the viewer saw of one task epoch's agreement (adverts and commits may come before its state).
  struct EpochSeen {
    std::optional<Clock::time_point> first_seen;  // its first state or advert
    std::optional<Clock::time_point> last_commit;
    std::map<std::uint32_t, protocol::RoleCommitMsg> commits;  // committer → its latest commit
    std::optional<EpochView> recorded;                         // a replay's record
  };
  static constexpr std::size_t kEpochsKept = 8;  // the newest; older ones are forgotten

  void beginEpisode(const protocol::WorldStateMsg& state);
  void noteDepartures(const protocol::WorldStateMsg& state);
  void notePoints(const protocol::WorldStateMsg& state);
  void takeState(const protocol::WorldStateMsg& state);
  EpochSeen* epochSeen(std::uint32_t number);
  void seenAt(std::uint32_t number, Clock::time_point at);
  void changed() { ++version_; }

  SourceKind source_;
  std::string where_;
  RunStatus status_ = RunStatus::kWaiting;
  std::optional<RunInfo> run_;
  std::optional<DrawnState> state_;
  std::map<std::uint32_t, std::deque<std::pair<int, int>>> trails_;
  std::vector<Capture> captures_;
  std::vector<Loss> losses_;
  std::map<std::uint32_t, EpochSeen> epochs_;
  std::uint32_t epoch_start_tick_ = 0;
  std::map<std::uint32_t, double> omega_of_;
  std::optional<std::pair<std::uint32_t, double>> omega_point_;          // the last tick's mean Ω
  std::optional<std::pair<std::uint32_t, std::uint32_t>> capture_time_;  // an episode that just ended
  Series series_;
  std::uint64_t version_ = 0;
};

// A model shared by the thread that feeds it and the threads that draw it (the web server's).
class LockedModel {
 public:
  template <typename... Args>
  explicit LockedModel(Args&&... args) : model_(std::forward<Args>(args)...) {}
  template <typename F>
  auto with(F&& f) {
    std::lock_guard<std::mutex> lock(mutex_);
    return f(model_);
  }

 private:
  std::mutex mutex_;
  RunModel model_;
};

}  // namespace pursuit::view
