// The metrics of the episode being played (DESIGN §3): mean Ω and reward from the pursuers' reports, the
// evaders' mean utility, captures and refused moves, gathered tick by tick into an EpisodeRecord. Private to
// the runtime; owned by the world's thread.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <vector>

#include "pursuit/dds/bus.hpp"
#include "pursuit/runtime/results.hpp"
#include "pursuit/world/game.hpp"

namespace pursuit::runtime {

// An evader's utility at `cell`: its free neighbours / 4.
double evaderUtility(const world::Game& game, world::Cell cell);
// The indices in game.agents() of the evaders on the grid.
std::vector<std::size_t> evadersOnGrid(const world::Game& game);

class EpisodeMetrics {
 public:
  // Episode `episode` begins without the `absent` agents; `evaders`: every evader of the scenario.
  void begin(std::uint32_t episode, const std::set<std::uint32_t>& absent,
             const std::vector<std::uint32_t>& evaders, dds::Clock::time_point now);

  struct Means {
    double omega = 0, reward = 0;  // over the pursuers that played; 0 when none did
  };
  // The reports the intents of the state at `tick` carry: what the tick before did to each pursuer.
  Means addReports(const std::map<std::uint32_t, protocol::MoveIntentMsg>& intents, std::uint32_t tick);
  // What the tick just played did: the utilities of `evaders` (game.agents() indices, those on the grid
  // before it, as evadersOnGrid gave them) at their new cells, the moves refused, the captures.
  void addTick(const world::Game& game, const std::vector<std::size_t>& evaders,
               const world::TickReport& report);

  // The episode is over at the game's state: its record.
  const EpisodeRecord& finish(const world::Game& game, dds::Clock::time_point now);
  std::uint32_t captured() const { return record_.captured; }

 private:
  EpisodeRecord record_;
  dds::Clock::time_point began_{};
  double omega_sum_ = 0, reward_sum_ = 0, utility_sum_ = 0;
  std::uint32_t omega_ticks_ = 0, reward_count_ = 0, utility_count_ = 0;
};

}  // namespace pursuit::runtime
