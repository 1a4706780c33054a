// The world (DESIGN §1, §7): the environment and referee of the game over a Bus. It publishes the map and
// the state of every tick, waits for the intent of every live agent (a missing one counts as `stay` after
// intent_timeout), applies the moves in the order of DESIGN §3, numbers the task epochs, and keeps the
// metrics of the run. It never decides who pursues whom. With leases, every message of an agent that
// joined is a sign of life; one silent for longer than the lease is lost: it leaves the grid at the end of
// that tick, is recorded in RunResult::lost, and plays again from the next episode start at which it is
// heard. Driven by one thread (handle/tick).
#pragma once

#include <chrono>
#include <iosfwd>
#include <map>
#include <memory>
#include <vector>

#include "pursuit/dds/bus.hpp"
#include "pursuit/runtime/liveness.hpp"
#include "pursuit/runtime/refusal_log.hpp"
#include "pursuit/runtime/results.hpp"
#include "pursuit/world/game.hpp"
#include "pursuit/world/scenario.hpp"

namespace pursuit::runtime {

struct WorldOptions {
  std::uint32_t episodes = 1;
  std::uint64_t seed = 1;
  bool random_spawn = false;
  std::string coalition = "yamam";  // recorded in the results; the agents choose it
  std::chrono::milliseconds intent_timeout{2000};
  std::chrono::milliseconds lease = kDefaultLease;  // an agent silent for longer (any message counts) is lost
  std::chrono::milliseconds startup{60000};  // how long to wait for every agent of the scenario to appear
  bool use_leases = true;                    // false in process: every agent is live and present
  std::uint64_t run_id = 1;
  bool flush_trace = false;  // flush the trace after every tick, for observers that read it while it grows
  // Pacing: a state goes out no sooner than this after the previous one (for watching a run live, and for
  // tests that act on a given tick); 0: as soon as every intent is in.
  std::chrono::milliseconds min_tick{0};
  // Observers (pursuit record or view, other DDS readers of the map and the state) that must be matched,
  // beside the agents, before the first episode begins; the run is refused at the start-up deadline
  // without them. 0: the run waits for none, and an observer matched late misses the states before.
  std::uint32_t observers = 0;
};

class WorldServer {
 public:
  WorldServer(const world::Scenario& scenario, WorldOptions options, dds::Bus& bus, std::ostream* trace);
  ~WorldServer();

  // Publishes the map with the run's configuration (seed, coalition, scenario description); the first
  // episode begins once every agent joined and every pursuer hears every other (at once without leases),
  // and the observers asked for are matched. At the start-up deadline with one of them missing, the run
  // is refused (refusal() says why).
  void start(dds::Clock::time_point now);
  // A sample and its writer: malformed ones are refused (dds::wellFormed), a map is another world's.
  void handle(const dds::Delivery& delivery, dds::Clock::time_point now);
  // The same without a known writer (tests and in-process callers: an all-zero sender).
  void handle(const protocol::Message& message, dds::Clock::time_point now) {
    handle(dds::Delivery{message, {}}, now);
  }
  // Intent deadlines, leases, the wait for agents at start.
  void tick(dds::Clock::time_point now);

  bool finished() const;  // the run is over, or was refused
  // Why the run was not started (the agents that cannot reach each other), or empty.
  const std::string& refusal() const;
  // Evaders that two processes played during the run (they do not settle it themselves): a failed run.
  std::vector<std::uint32_t> duplicatedEvaders() const;
  const RunResult& result() const;
  std::uint32_t episode() const;
  std::uint32_t currentTick() const;
  std::uint64_t missingIntents() const;
  std::uint64_t rejectedMessages() const;  // refused samples, all reasons
  const RefusalLog& refusals() const;
  void flushRefusals();  // logs the refusals counted since their last line (at the end of the run)
  // When the next deadline falls (for a loop that sleeps until then).
  dds::Clock::time_point nextDeadline() const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace pursuit::runtime
