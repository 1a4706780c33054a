// `pursuit world`, `pursuit agent` and `pursuit launch`: the runtime as DDS processes (DESIGN §7, §8).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace pursuit::cli {

// The peers' liveness (DESIGN §5): heartbeat period and lease, in milliseconds; the same on every process.
struct Liveness {
  std::uint32_t heartbeat_ms = 100;
  std::uint32_t lease_ms = 1000;
};
// Nullopt when usable, else what is wrong (a lease no longer than the heartbeat loses every peer).
std::optional<std::string> checkLiveness(const Liveness& l);

struct WorldArgs {
  std::string scenario;
  std::uint32_t episodes = 1;
  std::optional<std::uint64_t> seed;
  std::string spawn = "scenario";
  std::string coalition;  // recorded in results.json; the agents choose it
  int domain = 0;
  std::string out;
  std::uint32_t intent_timeout_ms = 2000;
  std::uint32_t startup_ms = 30000;
  Liveness liveness;  // the world uses the lease only
};

struct AgentArgs {
  std::string role;
  std::uint32_t id = 0;
  std::string scenario;
  int domain = 0;
  std::optional<std::uint64_t> seed;
  std::string coalition;  // default: the scenario's
  Liveness liveness;
};

struct LaunchArgs {
  std::string scenario;
  std::uint32_t episodes = 1;
  std::optional<std::uint64_t> seed;
  std::string coalition;
  std::string spawn = "scenario";
  int domain = 0;
  std::string out;
  std::vector<std::string> agent_exes;  // [odd=|even=|ID,ID=]PATH
  std::string self;                     // this executable, for the children
  std::uint32_t timeout_s = 0;          // 0: no limit
  std::string log_level = "warn";       // passed on to every child
  Liveness liveness;                    // passed on to every child
};

struct ViewArgs {
  int domain = 0;
  bool once = false;            // exit as soon as the map arrived
  std::uint32_t timeout_s = 0;  // 0: until the run is over
};

int runWorld(const WorldArgs& args);
int runView(const ViewArgs& args);
int runAgent(const AgentArgs& args);
int runLaunch(const LaunchArgs& args);

// Set by SIGINT/SIGTERM: loops finish their step, write what they have, and stop.
bool stopRequested();
void installStopHandlers();

}  // namespace pursuit::cli
