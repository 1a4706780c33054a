// The view's model of the run (see run_model.hpp): positions exactly as received, the rest derived.
#include "pursuit/view/run_model.hpp"

#include <algorithm>
#include <iomanip>
#include <set>
#include <sstream>

namespace pursuit::view {

const char* nameOf(RunStatus s) {
  switch (s) {
    case RunStatus::kWaiting:
      return "waiting";
    case RunStatus::kRunning:
      return "running";
    case RunStatus::kOver:
      return "over";
    case RunStatus::kRefused:
      return "refused";
  }
  return "?";
}

RunModel::RunModel(SourceKind source, std::string where) : source_(source), where_(std::move(where)) {}

std::string RunModel::statusText() const {
  switch (status_) {
    case RunStatus::kWaiting:
      return source_ == SourceKind::kDds ? "waiting for a world on " + where_ : "loading " + where_;
    case RunStatus::kRunning:
      return run_ && !state_ ? "map received, waiting for the first state" : "running";
    case RunStatus::kOver:
      return "run over";
    case RunStatus::kRefused:
      return "refused: the world would not start the run (not every agent reached every other; its log "
             "says which)";
  }
  return "";
}

void RunModel::reset() {
  *this = RunModel(source_, where_);
  changed();
}

void RunModel::onMap(const protocol::GridMapMsg& map) {
  if (run_ && run_->run_id != map.run_id) reset();
  run_ = RunInfo{map.width,     map.height,  map.cells,           map.scenario, map.seed,
                 map.coalition, map.planner, map.scenario_digest, map.run_id};
  if (status_ == RunStatus::kWaiting) status_ = RunStatus::kRunning;
  changed();
}

// The record of task epoch `number`; nullptr for one older than every epoch kept (a stale sample).
RunModel::EpochSeen* RunModel::epochSeen(std::uint32_t number) {
  if (epochs_.size() >= kEpochsKept && number < epochs_.begin()->first) return nullptr;
  EpochSeen& seen = epochs_[number];
  if (epochs_.size() > kEpochsKept) epochs_.erase(epochs_.begin());
  return &seen;
}

void RunModel::seenAt(std::uint32_t number, Clock::time_point at) {
  if (EpochSeen* seen = epochSeen(number); seen && (!seen->first_seen || at < *seen->first_seen))
    seen->first_seen = at;
}

void RunModel::onAdvert(const protocol::SkillAdvertMsg& advert, Clock::time_point at) {
  seenAt(advert.epoch, at);
  if (state_ && state_->task_epoch <= advert.epoch) {
    omega_of_[advert.agent_id] = advert.omega;
    changed();
  }
}

void RunModel::onCommit(const protocol::RoleCommitMsg& commit, Clock::time_point at) {
  EpochSeen* seen = epochSeen(commit.epoch);
  if (!seen) return;
  seen->commits[commit.agent_id] = commit;
  seen->last_commit = at;
  if (state_ && state_->task_epoch == commit.epoch) changed();
}

void RunModel::onEpochRecord(std::uint32_t number, double tsd, std::uint32_t rounds, std::uint64_t deliveries,
                             std::optional<double> latency_ms) {
  EpochView v;
  v.number = number;
  v.decided = true;
  v.tsd = tsd;
  v.rounds = rounds;
  v.deliveries = deliveries;
  v.latency_ms = latency_ms;
  if (EpochSeen* seen = epochSeen(number)) seen->recorded = v;
}

EpochView RunModel::epoch() const {
  EpochView v;
  if (!state_) return v;
  v.number = state_->task_epoch;
  v.start_tick = epoch_start_tick_;
  auto it = epochs_.find(v.number);
  if (it == epochs_.end()) return v;
  const EpochSeen& seen = it->second;
  if (seen.recorded) {
    const std::uint32_t start = v.start_tick;
    v = *seen.recorded;
    v.start_tick = start;
    return v;
  }
  std::uint32_t top_round = 0;
  for (const auto& [id, c] : seen.commits) {
    v.deliveries += c.deliveries;
    if (c.round >= top_round) {
      top_round = c.round;
      v.tsd = c.tsd;
      v.rounds = c.round + 1;
    }
  }
  // Decided: every member of a top-round commit's view committed in that round.
  for (const auto& [id, c] : seen.commits) {
    if (c.round != top_round) continue;
    v.decided = std::all_of(c.view.begin(), c.view.end(), [&](std::uint32_t m) {
      auto other = seen.commits.find(m);
      return other != seen.commits.end() && other->second.round == top_round;
    });
    break;
  }
  if (v.decided && seen.first_seen && seen.last_commit)
    v.latency_ms = std::chrono::duration<double, std::milli>(*seen.last_commit - *seen.first_seen).count();
  return v;
}

void RunModel::beginEpisode(const protocol::WorldStateMsg& state) {
  (void)state;
  trails_.clear();
  captures_.clear();
  series_.omega.clear();
}

// Who left the grid since the state before: the evaders the state reports captured (where they were
// last), and anyone else gone is lost. A state skipped in between (the reader keeps only the latest) leaves
// the tick of a departure unknown: an evader gone then is counted captured, as it most likely was.
void RunModel::noteDepartures(const protocol::WorldStateMsg& state) {
  if (!state_ || state_->episode != state.episode) return;
  const std::set<std::uint32_t> captured(state.captured.begin(), state.captured.end());
  std::set<std::uint32_t> present;
  for (const auto& a : state.agents) present.insert(a.agent_id);
  const bool contiguous = state.tick == state_->tick + 1;
  for (const Pose& p : state_->agents) {
    if (present.count(p.id) != 0) continue;
    const bool evader = p.role == 1;
    if (captured.count(p.id) != 0 || (evader && !contiguous))
      captures_.push_back({p.id, p.x, p.y, state.tick});
    else
      losses_.push_back({p.id, state.episode, state.tick});
  }
}

// The points the plots gain with this state: the mean Ω of the tick before (the world's state carries what
// its trace line has), and the capture time of an episode that ended.
void RunModel::notePoints(const protocol::WorldStateMsg& state) {
  omega_point_.reset();
  capture_time_.reset();
  if (source_ == SourceKind::kDds && state.tick > 0 &&
      (series_.omega.empty() || series_.omega.back().first < state.tick - 1)) {
    omega_point_ = {state.tick - 1, state.omega};
    series_.omega.push_back(*omega_point_);
  }
  if (state.phase == protocol::Phase::kEpisodeOver &&
      (series_.capture_times.empty() || series_.capture_times.back().first != state.episode)) {
    capture_time_ = {state.episode, state.tick};
    series_.capture_times.push_back(*capture_time_);
  }
}

void RunModel::takeState(const protocol::WorldStateMsg& state) {
  DrawnState d{state.episode, state.tick, state.task_epoch, state.digest, state.phase, {}};
  d.agents.reserve(state.agents.size());
  for (const auto& a : state.agents) {
    d.agents.push_back({a.agent_id, a.role, a.x, a.y, a.group});
    auto& trail = trails_[a.agent_id];
    if (trail.empty() || trail.back() != std::pair<int, int>{a.x, a.y}) trail.emplace_back(a.x, a.y);
    while (trail.size() > kTrail) trail.pop_front();
  }
  for (auto it = trails_.begin(); it != trails_.end();)  // the agents that left keep no trail
    it = std::any_of(d.agents.begin(), d.agents.end(), [&](const Pose& p) { return p.id == it->first; })
             ? std::next(it)
             : trails_.erase(it);
  state_ = std::move(d);
}

void RunModel::onState(const protocol::WorldStateMsg& state, Clock::time_point at) {
  if (!state_ || state_->episode != state.episode) beginEpisode(state);
  noteDepartures(state);
  notePoints(state);
  epoch_start_tick_ = state.epoch_start_tick;
  seenAt(state.task_epoch, at);
  takeState(state);
  if (state.phase == protocol::Phase::kRunOver)
    status_ = RunStatus::kOver;
  else if (state.phase == protocol::Phase::kRefused)
    status_ = RunStatus::kRefused;
  else
    status_ = RunStatus::kRunning;
  changed();
}

void RunModel::onReplayedTick(const protocol::WorldStateMsg& state, double mean_omega) {
  onState(state, Clock::now());
  omega_point_ = {state.tick, mean_omega};
  series_.omega.push_back(*omega_point_);
}

}  // namespace pursuit::view
