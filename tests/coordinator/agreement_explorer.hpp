// Exhaustive exploration of the agreement (DESIGN §5) for one epoch of a few pursuers: every interleaving of
// deliveries (any order, across and within senders), round timers, and a budget of faults, with the states
// deduplicated by digest (Agreement::stateDigest plus the messages in flight and the faults left). Every
// reachable state is checked for safety and validity, every state where nothing is in flight for
// responsiveness, and every terminal state for termination and agreement. Test code; one thread.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "pursuit/coordinator/agreement.hpp"

namespace pursuit::coordinator::testing {

// One epoch: what every agent reads from the world, and each pursuer's true skills (ascending id).
struct ExplorationInstance {
  std::string name;
  EpochInputs inputs;
  std::vector<OwnSkills> skills;
};

// The faults a path may contain, each at any point of it (and never more than one of each kind).
struct FaultBudget {
  bool crash = true;            // one agent stops; later, each peer's lease of it runs out (onPeerLost)
  bool false_suspicion = true;  // one agent loses the lease of a live peer (onPeerLost), later regains it
  bool message_loss = false;  // one delivery never happens (a retransmission that gave up, a sample replaced)
  bool duplicate = false;     // one delivery happens twice
  // A timer may fire before the messages it waits for have arrived (a slow network) while the agent's round
  // is below this; from this round on it fires only when nothing is in flight and no failure is under way.
  std::uint32_t early_timeout_rounds = 0;
  // A failure under way (a lease still to run out, a suspicion not lifted) ends at the latest when a live
  // agent's round exceeds, by more than this, the highest round when the last failure event happened.
  std::uint32_t failure_rounds = 0;
  // start() at any point (a message that arrives before it waits in the agent), or every agent first.
  bool late_starts = true;
};

struct ExplorationOptions {
  bool stop_at_first_violation = false;
  std::uint64_t max_states = 20'000'000;  // a guard: the report says `complete = false` when reached
};

struct ExplorationReport {
  std::uint64_t states = 0;           // distinct states reached
  std::uint64_t transitions = 0;      // events applied
  std::uint64_t terminal_states = 0;  // no event changes anything
  std::uint64_t states_with_crash = 0, states_with_suspicion = 0, states_with_loss = 0,
                states_with_duplicate = 0;
  std::uint64_t terminal_with_crash = 0;
  std::uint64_t terminal_decided_after_round_zero = 0;  // some live agent holds a decision of round >= 1
  std::uint64_t terminal_views_differ = 0;              // live agents agree on the coalition, not on its view
  std::uint64_t justified_timeouts = 0;                 // timers fired with nothing in flight
  std::uint64_t adoptions = 0;                          // an agent decided on a commit it received (R8)
  std::uint32_t highest_round = 0;
  bool complete = true;
  std::uint64_t violations = 0;
  std::map<std::string, std::uint64_t> violations_by_property;
  std::string first_violation;  // its property, the states' summary and the events that lead to it
};

ExplorationReport exploreAgreement(const ExplorationInstance& instance, const FaultBudget& faults,
                                   const ExplorationOptions& options = {});

// Pursuers 1, 2, 3 and one evader that needs two (tests/coordinator/agreement_test.cpp): the coalition
// depends on the view (the full view and {1, 3} choose {1, 3}; {1, 2} and {2, 3} themselves; one alone none).
ExplorationInstance viewDependentInstance();
// The same with the tied group {1, 2} (held by both): the full view and {1, 2} now choose {1, 2}.
ExplorationInstance tiedGroupInstance();

}  // namespace pursuit::coordinator::testing
