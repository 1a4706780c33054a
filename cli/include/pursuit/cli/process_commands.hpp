// `pursuit world`, `pursuit agent` and `pursuit launch`: the runtime as DDS processes (DESIGN §7, §8).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pursuit/cli/exit_codes.hpp"
#include "pursuit/core/result.hpp"
#include "pursuit/dds/network.hpp"
#include "pursuit/dds/security.hpp"
#include "pursuit/runtime/liveness.hpp"

namespace pursuit::cli {

// The peers' liveness (DESIGN §5): heartbeat period and lease, in milliseconds; the same on every process.
struct Liveness {
  std::uint32_t heartbeat_ms = static_cast<std::uint32_t>(runtime::kDefaultHeartbeat.count());
  std::uint32_t lease_ms = static_cast<std::uint32_t>(runtime::kDefaultLease.count());
};
// Success when usable, else an Error saying what is wrong (a lease no longer than the heartbeat loses every
// peer).
Status checkLiveness(const Liveness& l);

// How long the world waits for its agents, and an agent for the world's map (DESIGN §7): one start-up
// allowance on both sides. 50 processes on a 2-core host take 10-20 s to discover each other.
inline constexpr std::uint32_t kDefaultStartupMs = 60000;

// The planner a run of `method` uses (the paper's pairing, Table 1): `planner` when given, else AGR's
// `agr_planner` (default shortest, the paper's MDP planner for AGR) for AGR and `scenario_planner` for
// YAMAM.
std::string plannerFor(const std::string& method, const std::string& scenario_planner,
                       const std::string& planner, const std::string& agr_planner);

struct WorldArgs {
  std::string scenario;
  std::uint32_t episodes = 1;
  std::optional<std::uint64_t> seed;
  std::string spawn = "scenario";
  std::string coalition;  // recorded in results.json; the agents choose it
  std::string planner;    // default: the scenario's; announced with the map, the agents take it
  int domain = 0;
  std::string out;
  std::uint32_t intent_timeout_ms = 2000;
  std::uint32_t startup_ms = kDefaultStartupMs;
  std::uint32_t min_tick_ms = 0;  // pacing, 0: none
  std::uint32_t observers = 0;    // observers awaited before the first episode (WorldOptions::observers)
  bool quiet = false;             // no progress lines
  Liveness liveness;              // the world uses the lease only
  dds::NetworkOptions network;
  std::string
      secure;  // --secure DIR (scripts/make-certs.sh): DDS Security with its certificates; empty: none
  // --begun-fd N (hidden; launch's supervisor): one byte written to this inherited descriptor, which is then
  // closed, when the first episode begins; -1: none. Its closing without the byte: the run never began.
  int begun_fd = -1;
};

// `pursuit agent` exits with kExitNoWorld (exit_codes.hpp) when it gets no world map within --startup-ms, or
// hears no world state for --world-timeout-ms once it has the map (DESIGN §7), so that a supervisor can
// restart it.
inline constexpr std::uint32_t kDefaultWorldTimeoutMs = 10000;

struct AgentArgs {
  std::string role;
  std::string id;  // an id of the scenario, or "auto": a free id of the role, claimed over DDS
  std::string scenario;
  int domain = 0;
  std::optional<std::uint64_t> seed;  // default: the world's
  std::string coalition;              // default: the world's
  std::string planner;                // default: the world's
  Liveness liveness;
  std::uint32_t startup_ms = kDefaultStartupMs;             // no map for this long: exit 3 (0: never)
  std::uint32_t world_timeout_ms = kDefaultWorldTimeoutMs;  // then no state for this long: exit 3 (0: never)
  dds::NetworkOptions network;
  std::string
      secure;  // --secure DIR (scripts/make-certs.sh): DDS Security with its certificates; empty: none
};

// `launch --restart` (docs/decisions.md): what launch does when an agent's process dies (exits non-zero or
// is killed by a signal) while the run goes on. It is reported either way; the world's death ends the launch.
struct RestartPolicy {
  bool on_failure = false;                    // false (`no`): the run goes on without the agent
  std::optional<std::uint32_t> max_restarts;  // per agent, with on_failure; nullopt: no limit
};
inline constexpr std::uint32_t kMaxRestartsLimit = 1000000;
// `no`, `on-failure` or `on-failure:N` (N from 1 to kMaxRestartsLimit); an Error naming `text` otherwise.
Result<RestartPolicy> parseRestartPolicy(std::string_view text);

struct LaunchArgs {
  std::string scenario;
  std::uint32_t episodes = 1;
  std::optional<std::uint64_t> seed;
  std::string coalition;
  std::string planner;      // passed on to the world (see plannerFor), whose map announces it to the agents
  std::string agr_planner;  // AGR's, when `planner` is not given (default shortest)
  std::string spawn = "scenario";
  int domain = 0;
  std::string out;
  std::vector<std::string> agent_exes;                      // [odd=|even=|ID,ID=]PATH
  std::string self;                                         // this executable, for the children
  std::uint32_t timeout_s = 0;                              // 0: no limit
  std::string log_level = "warn";                           // passed on to every child
  bool quiet = false;                                       // no progress: passed on to the world
  Liveness liveness;                                        // passed on to every child
  std::uint32_t world_timeout_ms = kDefaultWorldTimeoutMs;  // passed on to every agent
  std::uint32_t startup_ms = kDefaultStartupMs;             // passed on to the world and every agent
  std::uint32_t min_tick_ms = 0;                            // passed on to the world (pacing; 0: none)
  std::uint32_t observers = 0;                              // passed on to the world
  RestartPolicy restart;                                    // for the agents' processes
  dds::NetworkOptions network;                              // passed on to every child
  std::string
      secure;  // --secure DIR (scripts/make-certs.sh): DDS Security with its certificates; empty: none
};

struct ViewArgs {
  int domain = 0;
  bool once = false;            // exit as soon as the map arrived
  std::uint32_t timeout_s = 0;  // 0: until the run is over
  dds::NetworkOptions network;
  std::string
      secure;         // --secure DIR (scripts/make-certs.sh): DDS Security with its certificates; empty: none
  std::string serve;  // --serve [HOST:]PORT: the page over HTTP; empty: none
  bool lines = false;            // --lines: one line per state even on a terminal
  std::string record;            // --record FILE.mcap (`record --out`): every channel recorded; empty: none
  bool faceless = false;         // `pursuit record`: no face, only the recording
  std::string command = "view";  // the name its messages begin with: view or record
};

// The DDS Security files of `identity` in `--secure dir` (none when `dir` is empty), or nullopt after
// printing "pursuit COMMAND: <why>", naming the file and what is wrong with it (exit 2).
std::optional<dds::SecurityFiles> securityOrSay(const std::string& dir, const std::string& identity,
                                                const char* command);

// The options resolved for the built vendor, or nullopt after printing "pursuit COMMAND: <why>" (exit 2).
std::optional<dds::NetworkConfig> resolveNetworkOrSay(const dds::NetworkOptions& options,
                                                      const char* command);

int runWorld(const WorldArgs& args);
// `pursuit replay --run DIR` or `pursuit replay FILE.mcap`: a finished run or a recording through the faces
// of `view`.
struct ReplayArgs {
  std::string run;        // the run folder: trace.jsonl and results.json
  std::string recording;  // or an MCAP recording of `pursuit record`
  std::string serve;      // --serve [HOST:]PORT
  double speed = 1;       // × 10 ticks a second
  bool lines = false;     // --lines
  bool paused = false;    // --paused: start paused (step with the page's controls or the keys)
};

int runView(const ViewArgs& args);
int runReplay(const ReplayArgs& args);
int runReplayRecording(const ReplayArgs& args);  // args.recording
int runAgent(const AgentArgs& args);
int runLaunch(const LaunchArgs& args);

// Set by SIGINT/SIGTERM: loops finish their step, write what they have, and stop.
bool stopRequested();
void installStopHandlers();

}  // namespace pursuit::cli
