// The explorer of agreement_explorer.hpp: a depth-first search over the global states of n Agreement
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
//
// Properties. In every state: validity (each decision is the `exact` optimum of its view computed from the
// agents' TRUE skills), no decided view holds a peer its agent has lost (R6 reopens the epoch), two agents
// that decided in the same round, each in the other's view, hold the same decision (coalition and view, as
// R3 compares both digests), no honest message is
// refused, no handler throws, and the round bound above. In every quiescent state (nothing deliverable in
// flight, no failure under way, everyone started) of a path that lost no message: responsiveness, every
// live agent has decided (the deadline only recovers lost messages: two exchanges are the whole critical
// path). In every terminal state (no event changes anything): termination (every live agent has decided)
// and agreement (they hold the same coalition).
#include "agreement_explorer.hpp"

#include <algorithm>
#include <cstdio>
#include <deque>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <tuple>
#include <unordered_map>
#include <variant>

namespace pursuit::coordinator::testing {
namespace {

using Message = std::variant<SkillAdvertMsg, RoleProposalMsg, RoleCommitMsg>;

// A 64-bit digest: a multiply and a shift per word, the splitmix64 finalizer at the end.
class Digest {
 public:
  Digest& add(std::uint64_t v) {
    h_ = (h_ ^ v) * 0x9e3779b97f4a7c15ULL;
    h_ ^= h_ >> 29;
    return *this;
  }
  Digest& add(const std::vector<std::uint32_t>& ids) {
    add(ids.size());
    for (std::uint32_t id : ids) add(id);
    return *this;
  }
  std::uint64_t value() const { return mix(h_); }

 private:
  static std::uint64_t mix(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  std::uint64_t h_ = 0x6a09e667f3bcc909ULL;
};

// The digest of what a receiver reads of a message (a commit's tsd and deliveries are informative only).
std::uint64_t messageDigest(const Message& message) {
  Digest d;
  d.add(message.index());
  if (const auto* a = std::get_if<SkillAdvertMsg>(&message)) {
    d.add(a->epoch).add(a->round).add(a->agent_id).add(a->tasks_achieved).add(a->tasks_affected);
    d.add(static_cast<std::uint64_t>(a->omega * 1e9));
    for (const auto& e : a->distances) d.add(e.evader).add(static_cast<std::uint64_t>(e.distance * 1e9));
    for (const auto& t : a->tying)
      d.add(t.evader).add(t.pursuers).add(static_cast<std::uint64_t>(t.value * 1e9));
    d.add(static_cast<std::uint64_t>(static_cast<std::int64_t>(a->vote_round)));
    d.add(a->vote_view_digest).add(a->vote_coalition_digest).add(a->vote_view);
  } else if (const auto* p = std::get_if<RoleProposalMsg>(&message)) {
    d.add(p->epoch).add(p->round).add(p->agent_id).add(p->view_digest).add(p->coalition_digest);
    d.add(static_cast<std::uint64_t>(p->evader)).add(p->members);
  } else {
    const auto& c = std::get<RoleCommitMsg>(message);
    d.add(c.epoch).add(c.round).add(c.agent_id).add(c.view_digest).add(c.coalition_digest).add(c.view);
  }
  return d.value();
}

std::string idList(const std::vector<std::uint32_t>& ids) {
  std::string s = "{";
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (i) s += ',';
    s += std::to_string(ids[i]);
  }
  return s + "}";
}

std::string shortDigest(std::uint64_t d) {
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "%04x", static_cast<unsigned>(d & 0xFFFF));
  return buffer;
}

std::string coalitionText(const Coalition& c) {
  std::string s;
  for (const Group& g : c.groups) {
    if (!s.empty()) s += ' ';
    s += std::to_string(g.evader) + ":" + idList(g.pursuers);
  }
  return s.empty() ? "(no group)" : s;
}

std::string describe(const Message& message) {
  if (const auto* a = std::get_if<SkillAdvertMsg>(&message)) {
    std::string s = "advert r" + std::to_string(a->round) + " of " + std::to_string(a->agent_id);
    if (a->vote_round >= 0)
      s += " (vote r" + std::to_string(a->vote_round) + " view " + idList(a->vote_view) + " coalition#" +
           shortDigest(a->vote_coalition_digest) + ")";
    return s;
  }
  if (const auto* p = std::get_if<RoleProposalMsg>(&message))
    return "proposal r" + std::to_string(p->round) + " of " + std::to_string(p->agent_id) + " (view#" +
           shortDigest(p->view_digest) + " coalition#" + shortDigest(p->coalition_digest) + ")";
  const auto& c = std::get<RoleCommitMsg>(message);
  return "commit r" + std::to_string(c.round) + " of " + std::to_string(c.agent_id) + " (view " +
         idList(c.view) + " coalition#" + shortDigest(c.coalition_digest) + ")";
}

struct Sent {  // a message, interned by its digest
  Message message;
  std::uint64_t digest = 0;
  int sender = 0;
};

// What one agent is given: the inputs of its Agreement.
struct Input {
  enum Kind : std::uint8_t { kStart, kDeliver, kLost, kAlive, kTimer } kind = kStart;
  const Sent* message = nullptr;  // kDeliver
  std::uint32_t peer = 0;         // kLost, kAlive
  unsigned live = 0;              // kStart: the agents (bits by index) whose lease it holds
  std::uint64_t digest() const {
    return Digest().add(kind).add(message ? message->digest : 0).add(peer).add(live).value();
  }
};

// One agent's state, interned by its stateDigest, with a history of inputs that reaches it from scratch
// (Agreement cannot be copied: a successor is computed by replaying the history into a fresh instance).
struct Local {
  std::vector<Input> history;
  std::uint64_t digest = 0;
  AgreementPhase phase = AgreementPhase::kIdle;
  std::uint32_t round = 0;
  std::optional<AgreementDecision> decision;
  unsigned live = 0;                       // the agents (bits by index) it holds live
  std::set<std::uint32_t> commit_rounds;   // the rounds of the commits it holds
  std::optional<std::string> local_fault;  // a violation that this state alone shows (validity, R6)
  std::vector<std::pair<std::uint64_t, std::uint64_t>> forgetful;  // (forgotten rounds, digest without them)
};

struct Step {  // what an input does to a local state
  int from = 0;
  std::uint64_t input = 0;  // the input's digest
  int next = 0;
  std::vector<const Sent*> sent;
  std::vector<std::string> rejected;
  bool adopted = false;  // it decided on a commit it received
  std::string threw;     // what the handler threw, if it did (the state is then left as it was)
};

struct Flight {  // a delivery in flight
  int to = 0;
  const Sent* message = nullptr;
  bool duplicable = true;  // may still be delivered twice (not a duplicate itself)
  bool fresh = true;       // sent by the event being applied (not part of the state)
  bool operator<(const Flight& o) const {
    return std::tie(to, message->digest, duplicable) < std::tie(o.to, o.message->digest, o.duplicable);
  }
  bool operator==(const Flight& o) const {
    return to == o.to && message == o.message && duplicable == o.duplicable;
  }
};

struct World {
  std::vector<int> local;       // the interned local state of each agent
  std::vector<Flight> flights;  // sorted
  std::vector<unsigned> lease;  // per agent: the peers (bits) whose lease it holds
  int crashed = -1;
  unsigned lease_pending = 0;          // the agents at which the crashed agent's lease has yet to run out
  int suspecter = -1, suspected = -1;  // while the suspicion is under way (forgotten after it)
  std::uint8_t suspicion = 0;          // 0 not yet, 1 under way, 2 over
  bool loss_used = false, duplicate_used = false;
  std::uint64_t forgotten = 0;      // rounds (bits) that no commit will ever name: see forgottenRounds()
  bool failed = false;              // some failure event happened
  std::uint32_t failure_round = 0;  // r_f: the highest round of a live agent right after the last failure
};

struct Event {
  enum Kind : std::uint8_t {
    kStart,
    kDeliver,
    kDeliverTwice,
    kLose,
    kCrash,
    kLeaseRunsOut,
    kSuspect,
    kHeardAgain,
    kTimer
  } kind = kStart;
  int agent = -1;   // where it happens (kCrash: the victim; kSuspect, kHeardAgain: the suspecter)
  int flight = -1;  // deliveries: index into World::flights
  int peer = -1;    // kSuspect: the suspected agent
};

// The states already reached (open addressing), each with the lowest round bound it was reached with: a state
// reached again with a higher bound has nothing new to check (the same events follow, a looser bound).
class VisitedStates {
 public:
  VisitedStates() : keys_(1 << 16, 0), bounds_(1 << 16, 0) {}
  // True when the state is new, or reached with a lower bound than before.
  bool visit(std::uint64_t key, std::uint32_t bound) {
    if (key == 0) key = 1;
    if ((size_ + 1) * 2 > keys_.size()) grow();
    const std::size_t i = slot(keys_, key);
    if (keys_[i] == key) {
      if (bound >= bounds_[i]) return false;
      bounds_[i] = bound;
      return true;
    }
    keys_[i] = key;
    bounds_[i] = bound;
    ++size_;
    return true;
  }
  std::size_t size() const { return size_; }

 private:
  static std::size_t slot(const std::vector<std::uint64_t>& keys, std::uint64_t key) {
    const std::size_t mask = keys.size() - 1;
    std::size_t i = key & mask;
    while (keys[i] != 0 && keys[i] != key) i = (i + 1) & mask;
    return i;
  }
  void grow() {
    std::vector<std::uint64_t> keys(keys_.size() * 2, 0);
    std::vector<std::uint32_t> bounds(keys.size(), 0);
    for (std::size_t j = 0; j < keys_.size(); ++j)
      if (keys_[j]) {
        const std::size_t i = slot(keys, keys_[j]);
        keys[i] = keys_[j];
        bounds[i] = bounds_[j];
      }
    keys_.swap(keys);
    bounds_.swap(bounds);
  }
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> bounds_;
  std::size_t size_ = 0;
};

class Explorer {
 public:
  Explorer(const ExplorationInstance& instance, const FaultBudget& faults, const ExplorationOptions& options)
      : instance_(instance), faults_(faults), options_(options), solver_(makeCoalitionSolver("exact")) {
    for (const auto& [id, cell] : instance.inputs.pursuers) ids_.push_back(id);
    n_ = static_cast<int>(ids_.size());
  }

  ExplorationReport run() {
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

 private:
  struct Frame {
    World world;
    std::uint64_t key = 0;
    std::vector<Event> events;
    std::size_t next = 0;  // events[next - 1] led to the frame above
    bool changed = false;  // some event led to a different state
  };

  static unsigned bit(int i) { return 1u << i; }
  unsigned all() const { return (1u << n_) - 1; }
  static AgreementOptions agreementOptions() { return AgreementOptions{100, "exact"}; }
  const Local& local(const World& w, int agent) const { return locals_[w.local[agent]]; }
  bool started(const World& w, int agent) const { return local(w, agent).phase != AgreementPhase::kIdle; }
  bool live(const World& w, int agent) const { return agent != w.crashed; }

  // One agent.

  const Sent* intern(const Message& m, int sender) {
    const std::uint64_t d = messageDigest(m);
    auto it = messages_.find(d);
    if (it == messages_.end()) it = messages_.emplace(d, std::make_unique<Sent>(Sent{m, d, sender})).first;
    return it->second.get();
  }

  int intern(std::vector<Input> history, const Agreement& a) {
    const std::uint64_t d = a.stateDigest();
    auto [it, fresh] = local_index_.emplace(d, static_cast<int>(locals_.size()));
    if (fresh) {
      Local l;
      l.history = std::move(history);
      l.digest = d;
      l.phase = a.phase();
      l.round = a.round();
      l.decision = a.decision();
      for (int i = 0; i < n_; ++i)
        if (a.isLive(ids_[i])) l.live |= bit(i);
      for (const Input& in : l.history)
        if (in.kind == Input::kDeliver)
          if (const auto* c = std::get_if<RoleCommitMsg>(&in.message->message))
            l.commit_rounds.insert(c->round);
      l.local_fault = localFault(l);
      locals_.push_back(std::move(l));
    }
    return it->second;
  }

  AgreementOutput feed(Agreement& a, int agent, const Input& in) const {
    switch (in.kind) {
      case Input::kStart: {
        std::set<std::uint32_t> peers;
        for (int i = 0; i < n_; ++i)
          if (in.live & bit(i)) peers.insert(ids_[i]);
        return a.start(instance_.inputs, instance_.skills[agent], peers, 0);
      }
      case Input::kDeliver:
        return std::visit(
            [&](const auto& m) {
              using T = std::decay_t<decltype(m)>;
              if constexpr (std::is_same_v<T, SkillAdvertMsg>)
                return a.onAdvert(m, 0);
              else if constexpr (std::is_same_v<T, RoleProposalMsg>)
                return a.onProposal(m, 0);
              else
                return a.onCommit(m, 0);
            },
            in.message->message);
      case Input::kLost:
        return a.onPeerLost(in.peer, 0);
      case Input::kAlive:
        return a.onPeerAlive(in.peer, 0);
      case Input::kTimer:
        return a.onTimer(a.deadline());
    }
    return {};
  }

  const Step& apply(int agent, int from, const Input& in) {
    const std::uint64_t input = in.digest();
    const std::uint64_t cache_key = Digest().add(static_cast<std::uint64_t>(from)).add(input).value();
    std::size_t slot = cache_key & (step_slots_.size() - 1);
    for (; step_slots_[slot] >= 0; slot = (slot + 1) & (step_slots_.size() - 1)) {
      const Step& s = steps_[step_slots_[slot]];
      if (s.from == from && s.input == input) return s;
    }
    Agreement a(ids_[agent], agreementOptions());
    for (const Input& past : locals_[from].history) (void)feed(a, agent, past);
    Step s;
    s.from = from;
    s.input = input;
    AgreementOutput out;
    try {
      out = feed(a, agent, in);
      std::vector<Input> history = locals_[from].history;
      history.push_back(in);
      s.next = intern(std::move(history), a);
    } catch (const std::exception& e) {
      s.threw = e.what();
      s.next = from;
    }
    if (out.advert) s.sent.push_back(intern(Message{*out.advert}, agent));
    if (out.proposal) s.sent.push_back(intern(Message{*out.proposal}, agent));
    if (out.commit) s.sent.push_back(intern(Message{*out.commit}, agent));
    s.rejected = std::move(out.rejected);
    s.adopted = out.decided &&
                (in.kind == Input::kAlive ||
                 (in.kind == Input::kDeliver && std::holds_alternative<RoleCommitMsg>(in.message->message)));
    step_slots_[slot] = static_cast<int>(steps_.size());
    steps_.push_back(std::move(s));
    if (steps_.size() * 2 > step_slots_.size()) {  // grow the index
      std::vector<int> slots(step_slots_.size() * 2, -1);
      for (int k = 0; k < static_cast<int>(steps_.size()); ++k) {
        const std::uint64_t h =
            Digest().add(static_cast<std::uint64_t>(steps_[k].from)).add(steps_[k].input).value();
        std::size_t i = h & (slots.size() - 1);
        while (slots[i] >= 0) i = (i + 1) & (slots.size() - 1);
        slots[i] = k;
      }
      step_slots_.swap(slots);
    }
    return steps_.back();
  }

  // A proposal of a round the receiver has left or decided: stateDigest leaves such proposals out (they are
  // read only to refuse a second, different one), so the history that represents the receiver may hold
  // another proposal of that round from the same sender, from another path. Its refusal says nothing about
  // this path: an agent proposes once per round by construction (kAdvertised → kProposed happens once).
  bool leftRound(int agent, const World& w, const Input& in) const {
    if (in.kind != Input::kDeliver) return false;
    const auto* p = std::get_if<RoleProposalMsg>(&in.message->message);
    const Local& l = local(w, agent);
    return p && (p->round < l.round || (p->round == l.round && l.phase == AgreementPhase::kDecided));
  }

  // The world.

  bool underWay(const World& w) const { return w.lease_pending != 0 || w.suspicion == 1; }
  // An advert of a round the receiver has left (or decided) is read only to verify a commit of that round
  // (R8): until the receiver holds one, its delivery changes nothing that any rule reads, and commutes with
  // every other event, so it waits (parked) and is delivered when such a commit arrives, or never.
  // Likewise a commit of the very decision the receiver holds: onCommit only stores it, and adoptCommit skips
  // the decision held, so it waits until the receiver holds another decision or none.
  bool parked(const World& w, const Flight& f) const {
    const Local& l = local(w, f.to);
    if (l.phase == AgreementPhase::kIdle) return false;
    if (const auto* c = std::get_if<RoleCommitMsg>(&f.message->message))
      return l.decision && l.decision->coalition_digest == c->coalition_digest && l.decision->view == c->view;
    const auto* a = std::get_if<SkillAdvertMsg>(&f.message->message);
    if (!a) return false;
    const bool left = a->round < l.round || (a->round == l.round && l.phase == AgreementPhase::kDecided);
    return left && !l.commit_rounds.count(a->round);
  }
  bool deliverable(const World& w, const Flight& f) const { return !suspended(w, f) && !parked(w, f); }
  bool quiescent(const World& w) const {
    if (underWay(w)) return false;
    for (const Flight& f : w.flights)
      if (deliverable(w, f)) return false;
    for (int i = 0; i < n_; ++i)
      if (live(w, i) && !started(w, i)) return false;
    return true;
  }
  std::uint32_t highestLiveRound(const World& w) const {
    std::uint32_t r = 0;
    for (int i = 0; i < n_; ++i)
      if (live(w, i)) r = std::max(r, local(w, i).round);
    return r;
  }
  std::uint32_t roundBound(const World& w) const { return w.failed ? w.failure_round + 2 : 0; }

  // While a suspects b, nothing from b reaches a: any message would renew the lease (AgentNode::heard calls
  // onPeerAlive before it hands the message over), so the first one to arrive comes after kHeardAgain.
  bool suspended(const World& w, const Flight& f) const {
    return w.suspicion == 1 && f.to == w.suspecter && f.message->sender == w.suspected;
  }
  // Once an agent's lease of the crashed one has run out, what the crashed one sent it never arrives (it
  // would renew the lease; a lease that comes back for a crashed peer is not modelled).
  void dropFromCrashed(World& w, int at) const {
    std::erase_if(w.flights, [&](const Flight& f) { return f.to == at && f.message->sender == w.crashed; });
  }

  std::vector<Event> enabled(const World& w) const {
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

  World next(const World& from, const Event& e) {
    World w = from;
    int changed = -1;  // the agent given an input
    auto give = [&](int agent, const Input& in) {
      const Step& s = apply(agent, w.local[agent], in);
      w.local[agent] = s.next;
      changed = agent;
      for (const Sent* m : s.sent)
        for (int to = 0; to < n_; ++to)
          if (to != agent && live(w, to)) w.flights.push_back({to, m, true});
      if (!leftRound(agent, from, in))
        rejected_.insert(rejected_.end(), s.rejected.begin(), s.rejected.end());
      if (!s.threw.empty()) threw_ = s.threw;
      report_.adoptions += s.adopted;
    };
    bool failure = true;
    switch (e.kind) {
      case Event::kStart: {
        Input in;
        in.live = w.lease[e.agent];
        give(e.agent, in);
        failure = false;
        break;
      }
      case Event::kDeliver:
      case Event::kDeliverTwice: {
        const Flight flight = w.flights[e.flight];
        w.flights.erase(w.flights.begin() + e.flight);
        if (e.kind == Event::kDeliverTwice) {
          w.flights.push_back({flight.to, flight.message, false, false});
          w.duplicate_used = true;
        }
        Input in;
        in.kind = Input::kDeliver;
        in.message = flight.message;
        give(flight.to, in);
        failure = false;
        break;
      }
      case Event::kLose:
        w.loss_used = true;
        w.flights.erase(w.flights.begin() + e.flight);
        break;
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
        break;
      case Event::kLeaseRunsOut: {
        Input in;
        in.kind = Input::kLost;
        in.peer = ids_[w.crashed];
        give(e.agent, in);
        w.lease[e.agent] &= ~bit(w.crashed);
        w.lease_pending &= ~bit(e.agent);
        dropFromCrashed(w, e.agent);
        break;
      }
      case Event::kSuspect: {
        Input in;
        in.kind = Input::kLost;
        in.peer = ids_[e.peer];
        give(e.agent, in);
        w.lease[e.agent] &= ~bit(e.peer);
        w.suspecter = e.agent;
        w.suspected = e.peer;
        w.suspicion = 1;
        break;
      }
      case Event::kHeardAgain: {
        Input in;
        in.kind = Input::kAlive;
        in.peer = ids_[w.suspected];
        give(e.agent, in);
        w.lease[e.agent] |= bit(w.suspected);
        w.suspicion = 2;
        w.suspecter = w.suspected = -1;
        break;
      }
      case Event::kTimer: {
        failure = !quiescent(from);  // early: the messages it waited for were on their way
        if (!failure) ++report_.justified_timeouts;
        Input in;
        in.kind = Input::kTimer;
        give(e.agent, in);
        break;
      }
    }
    // A delivery that would change nothing (the receiver's digest, its output) is made at once: the
    // receiver's stores only grow and its round only rises, so it would change nothing later either. (Only a
    // new flight, or one to the agent that changed, can have become such a delivery.)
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
    if (failure) {
      w.failed = true;
      w.failure_round = highestLiveRound(w);
    }
    return w;
  }

  // The rounds below every live agent's round that no decision, commit held or commit in flight names. No
  // commit of such a round can ever appear (an agent decides only in its current round and rounds only rise;
  // an adopted commit names the round of one that exists), so their adverts are never read again: they are
  // left out of the agents' digests and dropped from flight.
  std::uint64_t forgottenRounds(const World& w) const {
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

  // A live agent's digest without the forgotten rounds (computed once per state and set of rounds).
  std::uint64_t digestOf(int agent, int index, std::uint64_t forgotten) {
    Local& l = locals_[index];
    forgotten &= (l.round >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << l.round) - 1);
    if (forgotten == 0) return l.digest;
    for (const auto& [rounds, digest] : l.forgetful)
      if (rounds == forgotten) return digest;
    Agreement a(ids_[agent], agreementOptions());
    for (const Input& past : l.history) (void)feed(a, agent, past);
    l.forgetful.emplace_back(forgotten, a.stateDigest(forgotten));
    return l.forgetful.back().second;
  }

  std::uint64_t key(const World& w) {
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

  // The properties.

  // The `exact` optimum of a view from the agents' true skills
  // (tests/coordinator/agreement_schedules_test.cpp).
  const std::vector<Group>& expected(const std::vector<std::uint32_t>& view) {
    auto it = expected_.find(view);
    if (it != expected_.end()) return it->second;
    CoalitionProblem p;
    p.width = instance_.inputs.width;
    p.height = instance_.inputs.height;
    p.weights = instance_.inputs.weights;
    p.evaders = instance_.inputs.evaders;
    for (std::uint32_t id : view) {
      const int i = static_cast<int>(std::find(ids_.begin(), ids_.end(), id) - ids_.begin());
      const OwnSkills& own = instance_.skills[i];
      p.pursuers.push_back({id, instance_.inputs.pursuers.at(id), own.tasks_achieved, own.tasks_affected});
      for (const auto& t : own.tying) {
        const bool inside = std::includes(view.begin(), view.end(), t.pursuers.begin(), t.pursuers.end());
        const bool listed =
            std::any_of(p.tying.begin(), p.tying.end(), [&](auto& x) { return x.pursuers == t.pursuers; });
        if (inside && !listed) p.tying.push_back(t);
      }
    }
    return expected_.emplace(view, solver_->solve(p).coalition.groups).first->second;
  }

  // Validity, and a decided view that holds a lost peer (R6): properties of one agent's state.
  std::optional<std::string> localFault(const Local& l) {
    if (!l.decision) return std::nullopt;
    const auto& d = *l.decision;
    if (d.coalition.groups != expected(d.view))
      return "validity: decided " + coalitionText(d.coalition) + ", not the optimum of its view " +
             idList(d.view);
    for (std::uint32_t member : d.view)
      if (!(l.live & bit(indexOf(member))))
        return "decided view holds a lost peer: its decision's view " + idList(d.view) + " has lost " +
               std::to_string(member);
    return std::nullopt;
  }

  bool checkState(const World& w) {
    bool ok = true;
    for (int i = 0; i < n_; ++i) {
      const Local& l = local(w, i);
      if (l.local_fault && live(w, i)) {
        const std::string& fault = *l.local_fault;
        const std::size_t colon = fault.find(':');
        ok = violation(fault.substr(0, colon), "agent " + std::to_string(ids_[i]) + fault.substr(colon), w);
      }
      const auto& d = l.decision;
      if (!d) continue;
      for (int j = i + 1; j < n_; ++j) {
        const auto& o = local(w, j).decision;
        if (!o || o->round != d->round || !contains(d->view, ids_[j]) || !contains(o->view, ids_[i]))
          continue;
        // Each received the other's proposal of that round with both its digests (R3), or a commit of it.
        const std::string pair = "agents " + std::to_string(ids_[i]) + " and " + std::to_string(ids_[j]);
        if (o->coalition_digest != d->coalition_digest)
          ok = violation("safety",
                         pair + " decided different coalitions in round " + std::to_string(d->round), w);
        else if (o->view != d->view)
          ok = violation("safety",
                         pair + " decided one coalition from the views " + idList(d->view) + " and " +
                             idList(o->view) + " in round " + std::to_string(d->round),
                         w);
      }
    }
    if (!underWay(w) && highestLiveRound(w) > roundBound(w))
      ok = violation("termination within two rounds",
                     "round " + std::to_string(highestLiveRound(w)) + " reached, the bound is " +
                         (w.failed ? "r_f + 2 = " : "0 without failures: ") + std::to_string(roundBound(w)),
                     w);
    if (quiescent(w) && !w.loss_used)
      for (int i = 0; i < n_; ++i)
        if (live(w, i) && !local(w, i).decision)
          ok = violation("responsiveness",
                         "nothing in flight, no failure under way, agent " + std::to_string(ids_[i]) +
                             " undecided in round " + std::to_string(local(w, i).round),
                         w);
    return ok;
  }

  void checkTerminal(const World& w) {
    ++report_.terminal_states;
    std::optional<AgreementDecision> first;
    bool later = false, views_differ = false;
    for (int i = 0; i < n_; ++i) {
      if (!live(w, i)) continue;
      const auto& d = local(w, i).decision;
      if (!d) {
        violation("termination", "terminal state, agent " + std::to_string(ids_[i]) + " undecided", w, true);
        return;
      }
      later = later || d->round > 0;
      if (!first) {
        first = d;
        continue;
      }
      if (d->coalition_digest != first->coalition_digest) {
        violation("agreement", "terminal state, live agents hold different coalitions", w, true);
        return;
      }
      views_differ = views_differ || d->view != first->view;
    }
    report_.terminal_with_crash += w.crashed >= 0;
    report_.terminal_decided_after_round_zero += later;
    report_.terminal_views_differ += views_differ;
  }

  void count(const World& w) {
    report_.states_with_crash += w.crashed >= 0;
    report_.states_with_suspicion += w.suspicion > 0;
    report_.states_with_loss += w.loss_used;
    report_.states_with_duplicate += w.duplicate_used;
    for (int i = 0; i < n_; ++i) report_.highest_round = std::max(report_.highest_round, local(w, i).round);
  }

  bool violation(const std::string& property, const std::string& detail, const World& w,
                 bool terminal = false) {
    ++report_.violations;
    ++report_.violations_by_property[property];
    if (report_.first_violation.empty()) {
      std::ostringstream s;
      s << instance_.name << ": " << property << ": " << detail << "\nevents:\n";
      // The path: the event each frame took; the last one is the event being applied (not for a terminal
      // state).
      const std::size_t frames = stack_.size();
      for (std::size_t f = 0; f < frames; ++f) {
        if (terminal && f + 1 == frames) break;
        s << "  " << label(stack_[f].world, stack_[f].events[stack_[f].next - 1]) << "\n";
      }
      s << "state:\n" << summary(w);
      report_.first_violation = s.str();
    }
    if (options_.stop_at_first_violation) stop_ = true;
    return false;
  }

  std::string label(const World& w, const Event& e) const {
    const std::string at = std::to_string(ids_[e.agent]);
    const auto delivery = [&] {
      return "to " + std::to_string(ids_[w.flights[e.flight].to]) + ": " +
             describe(w.flights[e.flight].message->message);
    };
    switch (e.kind) {
      case Event::kStart:
        return "start " + at;
      case Event::kDeliver:
        return "deliver " + delivery();
      case Event::kDeliverTwice:
        return "deliver (and keep a duplicate) " + delivery();
      case Event::kLose:
        return "lose " + delivery();
      case Event::kCrash:
        return "crash of " + at;
      case Event::kLeaseRunsOut:
        return "lease of " + std::to_string(ids_[w.crashed]) + " runs out at " + at;
      case Event::kSuspect:
        return at + " suspects " + std::to_string(ids_[e.peer]) + " (lease lost, falsely)";
      case Event::kHeardAgain:
        return at + " hears " + std::to_string(ids_[w.suspected]) + " again";
      case Event::kTimer:
        return "timer of " + at + " in round " + std::to_string(local(w, e.agent).round) +
               (quiescent(w) ? " (nothing in flight)" : " (early)");
    }
    return "?";
  }

  std::string summary(const World& w) const {
    std::ostringstream s;
    for (int i = 0; i < n_; ++i) {
      const Local& l = local(w, i);
      s << "  agent " << ids_[i] << (live(w, i) ? "" : " (crashed)") << ": " << phaseName(l.phase)
        << " round " << l.round << ", live";
      for (int j = 0; j < n_; ++j)
        if (l.live & bit(j)) s << " " << ids_[j];
      if (l.decision)
        s << ", decided r" << l.decision->round << " view " << idList(l.decision->view) << " coalition "
          << coalitionText(l.decision->coalition) << " #" << shortDigest(l.decision->coalition_digest);
      s << "\n";
    }
    s << "  in flight: " << w.flights.size() << ", r_f " << (w.failed ? std::to_string(w.failure_round) : "-")
      << "\n";
    return s.str();
  }

  int indexOf(std::uint32_t id) const {
    return static_cast<int>(std::find(ids_.begin(), ids_.end(), id) - ids_.begin());
  }
  static bool contains(const std::vector<std::uint32_t>& sorted, std::uint32_t id) {
    return std::binary_search(sorted.begin(), sorted.end(), id);
  }

  const ExplorationInstance& instance_;
  FaultBudget faults_;
  ExplorationOptions options_;
  std::unique_ptr<CoalitionSolver> solver_;
  std::vector<std::uint32_t> ids_;
  int n_ = 0;
  std::unordered_map<std::uint64_t, std::unique_ptr<Sent>> messages_;
  std::unordered_map<std::uint64_t, int> local_index_;
  std::vector<Local> locals_;
  std::deque<Step> steps_;                                       // every step computed (stable addresses)
  std::vector<int> step_slots_ = std::vector<int>(1 << 16, -1);  // open addressing into steps_
  std::map<std::vector<std::uint32_t>, std::vector<Group>> expected_;
  VisitedStates visited_;
  std::vector<Frame> stack_;
  std::vector<std::string> rejected_;
  std::string threw_;
  ExplorationReport report_;
  bool stop_ = false;
};

}  // namespace

ExplorationReport exploreAgreement(const ExplorationInstance& instance, const FaultBudget& faults,
                                   const ExplorationOptions& options) {
  return Explorer(instance, faults, options).run();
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
