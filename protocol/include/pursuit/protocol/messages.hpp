// The messages of the protocol as plain C++ structs, one per IDL type of idl/pursuit.idl: what the bus
// carries, the agreement reads and writes, and the runtime exchanges. The DDS backends convert vendor types
// to and from these at their edge. Uses nothing of the project but core; header-only but for topicName().
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace pursuit::protocol {

// The bounds of idl/pursuit.idl's strings and sequences, for the converters of both backends.
namespace bounds {
inline constexpr std::size_t kCells = 1048576;       // GridMap.cells
inline constexpr std::size_t kCellsPacked = 131072;  // GridMap.cells_packed (1048576 cells, 8 a byte)
// The largest map on the wire (width × height), the most cells that travel plain in GridMap.cells (beyond,
// only GridMap.cells_packed: map_cells.hpp), and the longest side (AgentPose.x, y are int16: 0..32767).
inline constexpr std::size_t kMapCells = 1048576;
inline constexpr std::size_t kPlainCells = 65536;
inline constexpr std::size_t kMapSide = 32768;
inline constexpr std::size_t kScenarioName = 64;       // GridMap.scenario
inline constexpr std::size_t kConfigName = 16;         // GridMap.coalition, GridMap.planner
inline constexpr std::size_t kVendorName = 32;         // AgentStatus.vendor
inline constexpr std::size_t kScenarioText = 1048576;  // GridMap.scenario_text
inline constexpr std::size_t kAgentIds =
    4096;  // WorldState.agents/captured/refused, RoleCommit.view, AgentStatus.heard
inline constexpr std::size_t kDistances = 1024;    // SkillAdvert.distances
inline constexpr std::size_t kTyingEntries = 256;  // SkillAdvert.tying
inline constexpr std::size_t kMembers = 64;        // TyingEntry.pursuers, RoleProposal.members
}  // namespace bounds

// Tying(G, j): the experience of exactly the member set `pursuers` on the pursuit of `evader`.
struct TyingEntry {
  std::uint32_t evader = 0;
  std::vector<std::uint32_t> pursuers;  // sorted ascending
  double value = 0;                     // in [0, 1]
};

struct EvaderDistance {
  std::uint32_t evader = 0;
  double distance = 0;  // Euclidean, from the epoch's first world state
};

// SkillAdvert{e, r, id, Ω with its ts and ta, Dist to each active evader, the tying entries it holds}.
struct SkillAdvertMsg {
  std::uint32_t epoch = 0;
  std::uint32_t round = 0;
  std::uint32_t agent_id = 0;
  std::uint32_t tasks_achieved = 0;
  std::uint32_t tasks_affected = 0;
  double omega = 0.1;
  std::vector<EvaderDistance> distances;
  std::vector<TyingEntry> tying;
  // The sender's last vote of the epoch (round 1 on): the proposal it made in vote_round, or -1.
  std::int32_t vote_round = -1;
  std::uint64_t vote_view_digest = 0;
  std::uint64_t vote_coalition_digest = 0;
  std::vector<std::uint32_t> vote_view;  // sorted
};

// RoleProposal{e, r, id, view digest, coalition digest, its own group}.
struct RoleProposalMsg {
  std::uint32_t epoch = 0;
  std::uint32_t round = 0;
  std::uint32_t agent_id = 0;
  std::uint64_t view_digest = 0;
  std::uint64_t coalition_digest = 0;
  std::int64_t evader = -1;            // its own group: the evader, or -1
  std::vector<std::uint32_t> members;  // its own group's members, sorted
};

// RoleCommit{e, r, id, digest}, with the view so that a peer can verify and adopt it.
struct RoleCommitMsg {
  std::uint32_t epoch = 0;
  std::uint32_t round = 0;
  std::uint32_t agent_id = 0;
  std::uint64_t view_digest = 0;
  std::uint64_t coalition_digest = 0;
  std::vector<std::uint32_t> view;  // sorted pursuer ids
  double tsd = 0;                   // TSD of the committed coalition (informative; not trusted)
  std::uint32_t deliveries = 0;     // coalition samples the sender read in this epoch until it decided
};

struct GridMapMsg {
  std::uint16_t width = 0;
  std::uint16_t height = 0;
  std::vector<std::uint8_t> cells;  // row-major, 1 = obstacle; always plain here (packed on the wire)
  std::string scenario;
  std::uint64_t run_id = 0;
  // The run's configuration (DESIGN §7: one run, one configuration).
  std::uint64_t seed = 0;
  std::string coalition;              // yamam or agr
  std::string planner;                // qlearning, shortest or greedy
  std::uint64_t scenario_digest = 0;  // world::scenarioDigest of scenario_text
  std::string scenario_text;          // world::describeScenario, one "key: value" line per setting
  // Set by the edge that read the sample when its cells broke the wire rule (map_cells.hpp): the reason,
  // which wellFormed refuses the map with; empty otherwise and on every map this program makes.
  std::string cells_fault;
};

struct AgentPoseMsg {
  std::uint32_t agent_id = 0;
  std::uint8_t role = 0;  // 0 pursuer, 1 evader
  std::int16_t x = 0;
  std::int16_t y = 0;
  std::int32_t group = -1;
};

// kRefused: the world would not start the run (not every agent reached every other, see its log).
enum class Phase : std::uint8_t { kRunning = 0, kEpisodeOver = 1, kRunOver = 2, kRefused = 3 };
inline bool knownPhase(Phase p) { return static_cast<std::uint8_t>(p) <= 3; }
inline bool knownStage(std::uint8_t stage) { return stage <= 3; }

struct WorldStateMsg {
  std::uint32_t episode = 0;
  std::uint32_t tick = 0;
  std::uint32_t task_epoch = 0;
  std::uint64_t digest = 0;
  std::vector<AgentPoseMsg> agents;  // the agents on the grid
  std::uint64_t run_id = 0;
  Phase phase = Phase::kRunning;
  std::vector<std::uint32_t> captured;  // during the previous tick
  std::vector<std::uint32_t> refused;   // during the previous tick
  std::uint32_t epoch_start_tick = 0;
  // The mean Ω the intents of the previous tick reported (the trace line of that tick's), for the views:
  // they need not read every intent. 0 at an episode's first tick.
  double omega = 0;
};

struct MoveIntentMsg {
  std::uint32_t agent_id = 0;
  std::uint32_t episode = 0;
  std::uint32_t tick = 0;
  std::uint8_t action = 0;  // world::Action
  std::int32_t group = -1;
  std::uint8_t played = 0;    // the previous tick: had a role (1) or not (0); anything else is refused
  double omega = 0;           // the previous tick: ω after it
  double reward = 0;          // the previous tick: reward
  std::uint32_t refused = 0;  // samples this agent has refused so far (for the run's results)
};

// Where an agent process is on its way into a run (AgentStatus.stage).
enum class AgentStage : std::uint8_t { kClaiming = 0, kWaitingForWorld = 1, kJoined = 2, kRefused = 3 };
// The key of a claim for `--id auto`, before the agent has an id.
inline constexpr std::uint32_t kClaimKey = 0xffffffffu;

struct AgentStatusMsg {
  std::uint32_t agent_id = 0;
  std::uint8_t role = 0;
  std::uint32_t episode = 0;
  std::uint32_t tick = 0;
  std::uint32_t epoch = 0;
  std::uint8_t committed = 0;  // 0 or 1; anything else is refused
  std::string vendor;
  std::uint32_t peers = 0;  // pursuers whose heartbeat it hears (0 for an evader)
  std::uint64_t nonce = 0;  // random per process
  AgentStage stage = AgentStage::kJoined;
  std::uint64_t scenario_digest = 0;  // of its own copy of the scenario
  std::uint64_t seed = 0;             // the seed it plays with (0 before it joined)
  std::vector<std::uint32_t> heard;   // pursuers whose lease holds, ascending
};

using Message = std::variant<GridMapMsg, WorldStateMsg, MoveIntentMsg, SkillAdvertMsg, RoleProposalMsg,
                             RoleCommitMsg, AgentStatusMsg>;

// The topics, in the order of the Message alternatives.
enum class Topic : std::uint8_t { kMap, kState, kIntent, kAdvert, kProposal, kCommit, kStatus };
inline constexpr int kTopicCount = 7;
std::string_view topicName(Topic t);  // "pursuit/world/map", ...
inline Topic topicOf(const Message& m) { return static_cast<Topic>(m.index()); }
// The key (agent_id) of a keyed message; 0 for the unkeyed map and state.
std::uint32_t keyOf(const Message& m);

}  // namespace pursuit::protocol
