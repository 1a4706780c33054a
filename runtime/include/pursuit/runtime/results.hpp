// The results of a run (DESIGN §3 metrics, `results.json`), the same for `sim` and the DDS world.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pursuit/coordinator/coalition.hpp"
#include "pursuit/core/result.hpp"

namespace pursuit::runtime {

struct EpochRecord {
  std::uint32_t episode = 0;
  std::uint32_t task_epoch = 0;
  std::uint32_t start_tick = 0;
  std::uint32_t rounds = 1;  // agreement rounds used: highest committed round + 1 (1 when nothing failed)
  std::uint64_t agreement_us = 0;  // epoch start to the last commit, wall clock (0 in process)
  double tsd = 0;                  // of the highest committed round
  // Coalition samples the pursuers read in the epoch until they decided: the sum over pursuers of the
  // count in each one's latest commit (a pursuer that committed again after a re-coalition counts once).
  std::uint64_t deliveries = 0;
  std::vector<std::uint32_t> view;         // the view of the highest committed round (empty in process)
  std::vector<coordinator::Group> groups;  // the groups finally played (the epoch's last full tick)
  std::vector<coordinator::Group>
      initial_groups;  // the groups of its first full tick (differ after a re-coalition)
};

// Why the world declared an agent lost (DESIGN §7).
enum class LossReason {
  kLease,     // silent for longer than the lease
  kReplaced,  // another process announced itself under its id
};
std::string_view nameOf(LossReason reason);  // "lease", "replaced": as results.json writes it

// An agent the world stopped hearing (DESIGN §7): it left the grid at the end of `tick` of `episode`.
struct LostRecord {
  std::uint32_t agent = 0;
  std::string role;  // pursuer or evader
  std::uint32_t episode = 0;
  std::uint32_t tick = 0;
  std::uint64_t silent_ms = 0;  // since its last message, when it was declared lost
  LossReason reason = LossReason::kLease;
};

struct EpisodeRecord {
  std::uint32_t episode = 0;
  std::uint32_t ticks = 0;
  std::map<std::uint32_t, std::optional<std::uint32_t>> capture_times;  // evader id → tick, nullopt if not
  std::uint32_t captured = 0;
  double mean_omega = 0;
  double mean_reward = 0;
  double mean_evader_utility = 0;
  std::uint32_t refused_moves = 0;
  std::uint64_t digest = 0;
  std::uint64_t wall_us = 0;          // first state to last report, wall clock (0 in process)
  std::vector<std::uint32_t> absent;  // agents lost before the episode began and not heard since: not spawned
};

// Another world heard on the run's domain (its map): a second run on the same domain id, or a forgery.
struct OtherWorldRecord {
  std::string participant;  // Sender::text() of its writer
  std::string scenario;
  std::uint64_t run_id = 0;
};

// Samples refused during the run (never converted, never followed): by the world, by reason; and by each
// agent, as its last intent reported (all reasons together).
struct RefusedRecord {
  std::map<std::string, std::uint64_t> world;
  std::map<std::uint32_t, std::uint64_t> agents;
};

// The run's grid, for the views of a finished run (replay): in results.json as rows of '.' and '#'.
struct RunGrid {
  int width = 0, height = 0;
  std::vector<std::uint8_t> cells;  // row-major, 1 = obstacle; empty when results.json has no grid
};

struct RunResult {
  std::string scenario;
  std::uint64_t scenario_digest = 0;  // world::scenarioDigest; in results.json as 16 hex digits
  RunGrid grid;
  std::uint64_t seed = 0;
  std::string coalition;
  std::string planner;
  std::string spawn;
  std::uint32_t max_ticks = 0;
  std::vector<EpisodeRecord> episodes;
  std::vector<EpochRecord> epochs;
  std::vector<LostRecord> lost;  // in the order the world declared them
  RefusedRecord refused;
  std::vector<OtherWorldRecord> other_worlds;
};

struct Summary {
  std::uint32_t episodes = 0;
  double mean_capture_time = 0;  // over every evader of every episode; an uncaptured one counts max_ticks
  double median_capture_time = 0;
  double stddev_capture_time = 0;
  double capture_rate = 0;
  double mean_omega = 0;
  double mean_reward = 0;
  double mean_evader_utility = 0;
};

// The world and its agents, kept across episodes (skills, Q-tables, Tying persist). Not thread-safe.
Summary summarize(const RunResult& run);
nlohmann::json toJson(const RunResult& run);
// Rows shaped like the paper's Table 1, one per run.
// One row per run ("yamam + qlearning", ...), then the paper's two rows, then the ratio of the mean capture
// times of YAMAM and AGR beside the paper's (when both methods ran).
std::string formatTable1(const std::vector<RunResult>& runs);

// A results.json read back (what `pursuit report` plots and `replay` shows): the run's settings, its grid,
// episodes, epochs and losses; the error names the field that is missing or of the wrong type. The grid is
// left empty, and epochs and losses too, for a results.json of an older pursuit that has none.
Result<RunResult> runFromJson(const nlohmann::json& results);

// Table 1 of the paper: AGR (its pursuers plan with an MDP) and YAMAM (Q-learning), 40 episodes.
struct PaperRow {
  const char* label;
  double capture_time;  // mean capture time, ticks
  double omega;         // mean task processing degree
  double evader_utility_percent;
};
const std::array<PaperRow, 2>& paperTable1();  // AGR, then YAMAM

}  // namespace pursuit::runtime
