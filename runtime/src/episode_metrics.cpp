// The metrics of one episode, gathered tick by tick (see episode_metrics.hpp).
#include "episode_metrics.hpp"

#include <spdlog/spdlog.h>

namespace pursuit::runtime {

using dds::Clock;

double evaderUtility(const world::Game& game, world::Cell cell) {
  int free = 0;
  for (world::Cell n : world::neighbours(cell)) free += game.blocked(n) ? 0 : 1;
  return free / 4.0;
}

std::vector<std::size_t> evadersOnGrid(const world::Game& game) {
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < game.agents().size(); ++k)
    if (game.agents()[k].role == world::Role::kEvader && game.agents()[k].active) out.push_back(k);
  return out;
}

void EpisodeMetrics::begin(std::uint32_t episode, const std::set<std::uint32_t>& absent,
                           const std::vector<std::uint32_t>& evaders, Clock::time_point now) {
  *this = EpisodeMetrics{};
  began_ = now;
  record_.episode = episode;
  record_.absent.assign(absent.begin(), absent.end());
  for (std::uint32_t id : evaders) record_.capture_times[id] = std::nullopt;
}

EpisodeMetrics::Means EpisodeMetrics::addReports(
    const std::map<std::uint32_t, protocol::MoveIntentMsg>& intents, std::uint32_t tick) {
  double omega_tick = 0, reward_tick = 0;
  int playing = 0;
  for (const auto& [id, in] : intents) {
    if (!in.played) continue;
    reward_sum_ += in.reward;
    ++reward_count_;
    reward_tick += in.reward;
    omega_tick += in.omega;
    ++playing;
  }
  if (playing > 0 && tick > 0) {
    omega_sum_ += omega_tick / playing;
    ++omega_ticks_;
  }
  if (playing == 0) return {};
  return {omega_tick / playing, reward_tick / playing};
}

void EpisodeMetrics::addTick(const world::Game& game, const std::vector<std::size_t>& evaders,
                             const world::TickReport& report) {
  const std::uint32_t tick = game.tick();
  for (std::size_t k : evaders) {
    utility_sum_ += evaderUtility(game, game.agents()[k].pos);
    ++utility_count_;
  }
  record_.refused_moves += static_cast<std::uint32_t>(report.refused.size());
  for (std::uint32_t id : report.captured) {
    record_.capture_times[id] = tick;
    ++record_.captured;
    spdlog::info("world: evader {} captured at tick {} of episode {}", id, tick, record_.episode);
  }
}

const EpisodeRecord& EpisodeMetrics::finish(const world::Game& game, Clock::time_point now) {
  record_.ticks = game.tick();
  record_.mean_omega = omega_ticks_ ? omega_sum_ / omega_ticks_ : 0.0;
  record_.mean_reward = reward_count_ ? reward_sum_ / reward_count_ : 0.0;
  record_.mean_evader_utility = utility_count_ ? utility_sum_ / utility_count_ : 0.0;
  record_.digest = game.digest();
  record_.wall_us =
      static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(now - began_).count());
  return record_;
}

}  // namespace pursuit::runtime
