// The explorer of agreement_explorer.hpp, its model and search (the types: agreement_explorer_model.hpp; one
// agent's states: agreement_explorer_agents.cpp; the properties: agreement_explorer_properties.cpp; the
// report: agreement_explorer_report.cpp). A depth-first search over the global states of n Agreement
// instances. A state is stored once, by a 64-bit digest of every live agent's stateDigest (a crashed
// agent's decision only), the deliveries in flight, the leases each agent holds and the faults spent or
// under way.
//
// The model. A message is broadcast: one delivery per peer, taken in any order, across and within senders
// (reordering; a drop with retransmission is a later delivery). start() happens at any point, with the
// peers whose lease the agent then holds; what arrives before it waits in the agent. One crash: the agent
// stops at any point, what is in flight to it vanishes, what it sent may still arrive until each peer's
// lease of it runs out (onPeerLost, at any later point; what has not arrived by then never does, as it
// would renew the lease). One false suspicion (a, b): onPeerLost(b) at a at any point, onPeerAlive(b) at a
// at any later point, and nothing from b reaches a in between (AgentNode::heard revives a lease before it
// hands the message over). Optionally one delivery lost for good and one delivered twice. Clocks are
// abstract: a timer fires with now = the agent's deadline, any other event with now = 0 (only the deadline
// reads `now`, and stateDigest leaves it out).
//
// Timers and bounds (every path is finite, and none is cut where the protocol promises something):
//  * A timer fires early, before the messages its round waits for have arrived, only while the agent's
//    round is below FaultBudget::early_timeout_rounds. Otherwise it fires only when nothing deliverable is
//    in flight, no failure is under way and every agent has started: the network has become timely, and a
//    deadline passes only when no message is coming (a lost one: R5).
//  * Failure events: the crash, each lease event, the suspicion and its end, an early timer, a lost
//    delivery. r_f = the highest round of a live agent right after the last one. DESIGN §5 promises that
//    once failures stop every live agent decides within two rounds, in round 0 without failures, so in every
//    state where no failure is under way every live agent's round must be <= r_f + 2 (0 if nothing failed):
//    a path that needs more rounds is reported as a violation, not cut.
//  * While a failure is under way (a lease still to run out, a suspicion not yet lifted) rounds may rise
//    without end: an agent that suspects a live peer mismatches its peers' views in every round. Once a live
//    round exceeds r_f + FaultBudget::failure_rounds there, only the events that end the failure remain
//    (the lease runs out, the suspected peer is heard again): a failure lasts that many rounds at most.
//  Each failure event lifts r_f by at most 3 (the two rounds the promise allows, and the one the event
//  opens), and there are at most 1 + (n − 1) + 2 + 1 of them plus n · early_timeout_rounds early timers:
//  rounds stay bounded and the search ends.
//
// Reductions (each merges or skips only what no rule can tell apart, so every verdict stands):
//  * stateDigest leaves out what honest peers cannot make a handler read (agreement.hpp). A delivery that
//    would change nothing (the receiver's digest, its output) is made at once: the receiver's stores only
//    grow and its round only rises, so it would change nothing later either.
//  * Parked deliveries: an advert of a round the receiver has left (or decided) is read only to verify a
//    commit of that round, and a commit of the decision the receiver holds is read only once it holds
//    another; until then they wait (and are delivered then, in any order, or never), as a slow network may
//    make them wait.
//  * Forgotten rounds: a round below every live agent's round that no decision, commit held or commit in
//    flight names will never be named by a commit (an agent decides only in its current round, rounds only
//    rise, an adopted commit names the round of one that exists); its adverts are dropped from flight and
//    left out of the agents' digests (stateDigest(forgotten)).
//  * A crashed agent counts by its decision only; the suspicion's pair is forgotten once it is over; r_f is
//    part of the state only while a failure is under way, and otherwise a state is kept with the lowest
//    round bound it was reached with (the same events follow, under a looser bound).
#include "agreement_explorer_model.hpp"

#include <set>

namespace pursuit::coordinator::testing::explorer {

Explorer::Explorer(const ExplorationInstance& instance, const FaultBudget& faults,
                   const ExplorationOptions& options)
    : instance_(instance), faults_(faults), options_(options), solver_(makeCoalitionSolver("exact")) {
  for (const auto& [id, cell] : instance.inputs.pursuers) ids_.push_back(id);
  n_ = static_cast<int>(ids_.size());
}

ExplorationReport Explorer::run() {
  World start;
  for (int i = 0; i < n_; ++i) {
    Agreement fresh(ids_[i], agreementOptions());
    start.local.push_back(intern(std::vector<Input>{}, fresh));
    start.lease.push_back(all() & ~bit(i));
  }
  if (!faults_.late_starts)
    for (int i = 0; i < n_; ++i) start = next(start, Event{Event::kStart, i});
  const std::uint64_t k = key(start);
  visited_.visit(k, roundBound(start));
  if (!checkState(start)) return report_;
  stack_.push_back(Frame{start, k, enabled(start)});
  while (!stack_.empty() && !stop_) {
    Frame& top = stack_.back();
    if (top.next == top.events.size()) {
      if (!top.changed) checkTerminal(top.world);
      stack_.pop_back();
      continue;
    }
    const Event e = top.events[top.next++];
    const World& from = top.world;
    rejected_.clear();
    threw_.clear();
    World to = next(from, e);
    ++report_.transitions;
    const std::uint64_t to_key = key(to);
    if (to_key != top.key) top.changed = true;
    if (!rejected_.empty()) violation("an honest message was refused", rejected_.front(), to);
    if (!threw_.empty()) violation("a handler threw", threw_, to);
    if (!visited_.visit(to_key, underWay(to) ? 0 : roundBound(to))) continue;
    if (visited_.size() >= options_.max_states) {
      report_.complete = false;
      break;
    }
    count(to);
    if (!checkState(to)) continue;  // a violating state is not expanded
    std::vector<Event> events = enabled(to);
    stack_.push_back(Frame{std::move(to), to_key, std::move(events)});
  }
  if (stop_) report_.complete = false;
  report_.states = visited_.size();
  return report_;
}

// A proposal of a round the receiver has left or decided: stateDigest leaves such proposals out (they are
// read only to refuse a second, different one), so the history that represents the receiver may hold
// another proposal of that round from the same sender, from another path. Its refusal says nothing about
// this path: an agent proposes once per round by construction (kAdvertised → kProposed happens once).
bool Explorer::leftRound(int agent, const World& w, const Input& in) const {
  if (in.kind != Input::kDeliver) return false;
  const auto* p = std::get_if<RoleProposalMsg>(&in.message->message);
  const Local& l = local(w, agent);
  return p && (p->round < l.round || (p->round == l.round && l.phase == AgreementPhase::kDecided));
}

// An advert of a round the receiver has left (or decided) is read only to verify a commit of that round
// (R8): until the receiver holds one, its delivery changes nothing that any rule reads, and commutes with
// every other event, so it waits (parked) and is delivered when such a commit arrives, or never.
// Likewise a commit of the very decision the receiver holds: onCommit only stores it, and adoptCommit skips
// the decision held, so it waits until the receiver holds another decision or none.
bool Explorer::parked(const World& w, const Flight& f) const {
  const Local& l = local(w, f.to);
  if (l.phase == AgreementPhase::kIdle) return false;
  if (const auto* c = std::get_if<RoleCommitMsg>(&f.message->message))
    return l.decision && l.decision->coalition_digest == c->coalition_digest && l.decision->view == c->view;
  const auto* a = std::get_if<SkillAdvertMsg>(&f.message->message);
  if (!a) return false;
  const bool left = a->round < l.round || (a->round == l.round && l.phase == AgreementPhase::kDecided);
  return left && !l.commit_rounds.count(a->round);
}

bool Explorer::quiescent(const World& w) const {
  if (underWay(w)) return false;
  for (const Flight& f : w.flights)
    if (deliverable(w, f)) return false;
  for (int i = 0; i < n_; ++i)
    if (live(w, i) && !started(w, i)) return false;
  return true;
}

// Once an agent's lease of the crashed one has run out, what the crashed one sent it never arrives (it
// would renew the lease; a lease that comes back for a crashed peer is not modelled).
void Explorer::dropFromCrashed(World& w, int at) const {
  std::erase_if(w.flights, [&](const Flight& f) { return f.to == at && f.message->sender == w.crashed; });
}

std::vector<Event> Explorer::enabled(const World& w) const {
  std::vector<Event> events;
  const bool cut = underWay(w) && highestLiveRound(w) > w.failure_round + faults_.failure_rounds;
  for (int i = 0; i < n_; ++i) {
    if (!live(w, i)) continue;
    if (w.lease_pending & bit(i)) events.push_back({Event::kLeaseRunsOut, i});
    if (w.suspicion == 1 && w.suspecter == i) events.push_back({Event::kHeardAgain, i});
  }
  if (cut) return events;  // the failure under way ends now
  for (int i = 0; i < n_; ++i)
    if (live(w, i) && !started(w, i)) events.push_back({Event::kStart, i});
  for (int f = 0; f < static_cast<int>(w.flights.size()); ++f) {
    if (f > 0 && w.flights[f] == w.flights[f - 1]) continue;  // the same delivery twice in flight
    const Flight& flight = w.flights[f];
    if (faults_.message_loss && !w.loss_used && flight.message->sender != w.crashed)
      events.push_back({Event::kLose, flight.to, f});  // parked or suspended ones too: they never arrive
    if (!deliverable(w, flight)) continue;
    events.push_back({Event::kDeliver, flight.to, f});
    if (faults_.duplicate && !w.duplicate_used && flight.duplicable)
      events.push_back({Event::kDeliverTwice, flight.to, f});
  }
  if (faults_.crash && w.crashed < 0)
    for (int i = 0; i < n_; ++i) events.push_back({Event::kCrash, i});
  if (faults_.false_suspicion && w.suspicion == 0)
    for (int a = 0; a < n_; ++a)
      for (int b = 0; b < n_; ++b)
        if (a != b && live(w, a) && live(w, b)) events.push_back({Event::kSuspect, a, -1, b});
  const bool calm = quiescent(w);
  for (int i = 0; i < n_; ++i) {
    if (!live(w, i)) continue;
    const Local& l = local(w, i);
    const bool waiting = l.phase == AgreementPhase::kAdvertised || l.phase == AgreementPhase::kProposed;
    if (waiting && (calm || l.round < faults_.early_timeout_rounds)) events.push_back({Event::kTimer, i});
  }
  return events;
}

World Explorer::next(const World& from, const Event& e) {
  World w = from;
  const bool progresses = e.kind == Event::kStart || e.kind == Event::kDeliver ||
                          e.kind == Event::kDeliverTwice || e.kind == Event::kTimer;
  // A failure event: every fault, and a timer that fires early (its messages were on their way).
  const bool failure = !progresses || (e.kind == Event::kTimer && !quiescent(from));
  if (e.kind == Event::kTimer && !failure) ++report_.justified_timeouts;
  settle(w, progresses ? progress(w, from, e) : fault(w, from, e));
  if (failure) {
    w.failed = true;
    w.failure_round = highestLiveRound(w);
  }
  return w;
}

// The input to `agent`: its step, the deliveries of what it sent, what it refused or threw.
int Explorer::give(World& w, const World& from, int agent, const Input& in) {
  const Step& s = apply(agent, w.local[agent], in);
  w.local[agent] = s.next;
  for (const Sent* m : s.sent)
    for (int to = 0; to < n_; ++to)
      if (to != agent && live(w, to)) w.flights.push_back({to, m, true});
  if (!leftRound(agent, from, in)) rejected_.insert(rejected_.end(), s.rejected.begin(), s.rejected.end());
  if (!s.threw.empty()) threw_ = s.threw;
  report_.adoptions += s.adopted;
  return agent;
}

// A start, a delivery or a timer; the agent given the input.
int Explorer::progress(World& w, const World& from, const Event& e) {
  Input in;
  switch (e.kind) {
    case Event::kStart:
      in.live = w.lease[e.agent];
      return give(w, from, e.agent, in);
    case Event::kDeliver:
    case Event::kDeliverTwice: {
      const Flight flight = w.flights[e.flight];
      w.flights.erase(w.flights.begin() + e.flight);
      if (e.kind == Event::kDeliverTwice) {
        w.flights.push_back({flight.to, flight.message, false, false});
        w.duplicate_used = true;
      }
      in.kind = Input::kDeliver;
      in.message = flight.message;
      return give(w, from, flight.to, in);
    }
    case Event::kTimer:
      in.kind = Input::kTimer;
      return give(w, from, e.agent, in);
    default:
      return -1;
  }
}

// A loss, the crash, a lease that runs out, the suspicion or its end; the agent given an input, or -1.
int Explorer::fault(World& w, const World& from, const Event& e) {
  Input in;
  switch (e.kind) {
    case Event::kLose:
      w.loss_used = true;
      w.flights.erase(w.flights.begin() + e.flight);
      return -1;
    case Event::kCrash:
      w.crashed = e.agent;
      std::erase_if(w.flights, [&](const Flight& f) { return f.to == e.agent; });
      w.lease_pending = all() & ~bit(e.agent);
      if (w.suspicion == 1 && (w.suspecter == e.agent || w.suspected == e.agent)) {
        w.suspicion = 2;  // the suspecter is gone, or it had lost the crashed agent already
        if (w.suspected == e.agent) {
          w.lease_pending &= ~bit(w.suspecter);
          dropFromCrashed(w, w.suspecter);
        }
        w.suspecter = w.suspected = -1;
      }
      return -1;
    case Event::kLeaseRunsOut:
      in.kind = Input::kLost;
      in.peer = ids_[w.crashed];
      give(w, from, e.agent, in);
      w.lease[e.agent] &= ~bit(w.crashed);
      w.lease_pending &= ~bit(e.agent);
      dropFromCrashed(w, e.agent);
      return e.agent;
    case Event::kSuspect:
      in.kind = Input::kLost;
      in.peer = ids_[e.peer];
      give(w, from, e.agent, in);
      w.lease[e.agent] &= ~bit(e.peer);
      w.suspecter = e.agent;
      w.suspected = e.peer;
      w.suspicion = 1;
      return e.agent;
    case Event::kHeardAgain:
      in.kind = Input::kAlive;
      in.peer = ids_[w.suspected];
      give(w, from, e.agent, in);
      w.lease[e.agent] |= bit(w.suspected);
      w.suspicion = 2;
      w.suspecter = w.suspected = -1;
      return e.agent;
    default:
      return -1;
  }
}

// A delivery that would change nothing (the receiver's digest, its output) is made at once: the receiver's
// stores only grow and its round only rises, so it would change nothing later either. (Only a new flight, or
// one to the agent that `changed`, can have become such a delivery.) Adverts of forgotten rounds are dropped.
void Explorer::settle(World& w, int changed) {
  w.forgotten = forgottenRounds(w);
  std::size_t kept = 0;
  for (std::size_t f = 0; f < w.flights.size(); ++f) {
    const Flight& flight = w.flights[f];
    const auto* a = std::get_if<SkillAdvertMsg>(&flight.message->message);
    bool drop = a && a->round < 64 && (w.forgotten >> a->round & 1);  // no commit will ever need it
    if (!drop && (flight.to == changed || flight.fresh)) {
      Input in;
      in.kind = Input::kDeliver;
      in.message = flight.message;
      const Step& s = apply(flight.to, w.local[flight.to], in);
      drop = s.next == w.local[flight.to] && s.sent.empty() && s.threw.empty() &&
             (s.rejected.empty() || leftRound(flight.to, w, in));
    }
    if (!drop) {
      w.flights[kept] = flight;
      w.flights[kept++].fresh = false;
    }
  }
  w.flights.resize(kept);
  std::sort(w.flights.begin(), w.flights.end());
}

// The rounds below every live agent's round that no decision, commit held or commit in flight names. No
// commit of such a round can ever appear (an agent decides only in its current round and rounds only rise;
// an adopted commit names the round of one that exists), so their adverts are never read again: they are
// left out of the agents' digests and dropped from flight.
std::uint64_t Explorer::forgottenRounds(const World& w) const {
  std::uint32_t lowest = 64;
  for (int i = 0; i < n_; ++i)
    if (live(w, i)) {
      if (!started(w, i)) return 0;
      lowest = std::min(lowest, local(w, i).round);
    }
  std::uint64_t named = 0;
  auto name = [&](std::uint32_t round) {
    if (round < 64) named |= std::uint64_t{1} << round;
  };
  for (int i = 0; i < n_; ++i) {
    const Local& l = local(w, i);
    if (l.decision) name(l.decision->round);
    for (std::uint32_t r : l.commit_rounds) name(r);
  }
  for (const Flight& f : w.flights)
    if (const auto* c = std::get_if<RoleCommitMsg>(&f.message->message)) name(c->round);
  const std::uint64_t below = lowest >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << lowest) - 1;
  return below & ~named;
}

std::uint64_t Explorer::key(const World& w) {
  Digest d;
  for (int i = 0; i < n_; ++i) {
    // A crashed agent never acts again: only its decision is read (by the safety check).
    const Local& l = local(w, i);
    if (live(w, i))
      d.add(digestOf(i, w.local[i], w.forgotten)).add(w.lease[i]);
    else if (l.decision)
      d.add(l.decision->round).add(l.decision->coalition_digest).add(l.decision->view);
  }
  d.add(w.flights.size());
  for (const Flight& f : w.flights) d.add(f.to).add(f.message->digest).add(f.duplicable);
  d.add(static_cast<std::uint64_t>(w.crashed + 1)).add(w.lease_pending);
  d.add(static_cast<std::uint64_t>(w.suspecter + 1)).add(static_cast<std::uint64_t>(w.suspected + 1));
  d.add(w.suspicion).add(w.loss_used).add(w.duplicate_used);
  // r_f decides which events remain while a failure is under way; after it, only the bound it sets, which
  // VisitedStates keeps the lowest of.
  if (underWay(w)) d.add(w.failed).add(w.failure_round);
  return d.value();
}

}  // namespace pursuit::coordinator::testing::explorer

namespace pursuit::coordinator::testing {

ExplorationReport exploreAgreement(const ExplorationInstance& instance, const FaultBudget& faults,
                                   const ExplorationOptions& options) {
  return explorer::Explorer(instance, faults, options).run();
}

ExplorationInstance viewDependentInstance() {
  ExplorationInstance x;
  x.name = "view-dependent";
  x.inputs.epoch = 1;
  x.inputs.width = x.inputs.height = 20;
  x.inputs.pursuers = {{1, {0, 0}}, {2, {10, 10}}, {3, {19, 0}}};
  x.inputs.evaders = {{100, {5, 5}, 2}};
  x.skills = {{3, 4, {}}, {0, 0, {}}, {2, 2, {}}};
  return x;
}

ExplorationInstance tiedGroupInstance() {
  ExplorationInstance x = viewDependentInstance();
  x.name = "tied group";
  const TyingEntry tied{100, {1, 2}, 0.5};
  x.skills[0].tying = {tied};
  x.skills[1].tying = {tied};
  return x;
}

}  // namespace pursuit::coordinator::testing
