// Internal to the explorer of agreement_explorer.hpp: the global state it searches (World: the agents'
// interned local states, the deliveries in flight, the faults), its events, and class Explorer, whose members
// live in four files: agreement_explorer_model.cpp (the model, the search and its reductions),
// agreement_explorer_agents.cpp (one agent: Agreement instances fed and interned), agreement_explorer_
// properties.cpp (what every state must satisfy), agreement_explorer_report.cpp (the report and the path to
// a violation). Test code; one thread.
#pragma once

#include <algorithm>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <unordered_map>
#include <variant>
#include <vector>

#include "agreement_explorer.hpp"

namespace pursuit::coordinator::testing::explorer {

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

// Text for the report (agreement_explorer_report.cpp).
std::string idList(const std::vector<std::uint32_t>& ids);
std::string shortDigest(std::uint64_t d);
std::string coalitionText(const Coalition& c);
std::string describe(const Message& message);

class Explorer {
 public:
  Explorer(const ExplorationInstance& instance, const FaultBudget& faults, const ExplorationOptions& options);
  ExplorationReport run();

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
  bool underWay(const World& w) const { return w.lease_pending != 0 || w.suspicion == 1; }
  bool deliverable(const World& w, const Flight& f) const { return !suspended(w, f) && !parked(w, f); }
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
  int indexOf(std::uint32_t id) const {
    return static_cast<int>(std::find(ids_.begin(), ids_.end(), id) - ids_.begin());
  }

  // The model (agreement_explorer_model.cpp).
  bool leftRound(int agent, const World& w, const Input& in) const;
  bool parked(const World& w, const Flight& f) const;
  bool quiescent(const World& w) const;
  void dropFromCrashed(World& w, int at) const;
  std::vector<Event> enabled(const World& w) const;
  World next(const World& from, const Event& e);
  int give(World& w, const World& from, int agent, const Input& in);
  int progress(World& w, const World& from, const Event& e);
  int fault(World& w, const World& from, const Event& e);
  void settle(World& w, int changed);
  std::uint64_t forgottenRounds(const World& w) const;
  std::uint64_t key(const World& w);

  // One agent (agreement_explorer_agents.cpp).
  const Sent* intern(const Message& m, int sender);
  int intern(std::vector<Input> history, const Agreement& a);
  AgreementOutput feed(Agreement& a, int agent, const Input& in) const;
  const Step& apply(int agent, int from, const Input& in);
  std::uint64_t digestOf(int agent, int index, std::uint64_t forgotten);

  // The properties (agreement_explorer_properties.cpp).
  const std::vector<Group>& expected(const std::vector<std::uint32_t>& view);
  std::optional<std::string> localFault(const Local& l);
  bool checkState(const World& w);
  void checkTerminal(const World& w);

  // The report (agreement_explorer_report.cpp).
  void count(const World& w);
  bool violation(const std::string& property, const std::string& detail, const World& w,
                 bool terminal = false);
  std::string label(const World& w, const Event& e) const;
  std::string summary(const World& w) const;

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

}  // namespace pursuit::coordinator::testing::explorer
