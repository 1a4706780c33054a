// The agreement protocol under randomized schedules (DESIGN §5): delays, reordering, duplicates, drops with
// retransmission, crashes of up to k agents, leases running out (for crashed peers and, falsely, for live
// ones). A discrete-event simulation drives one Agreement per pursuer; after each schedule it asserts
// safety (every live agent commits the same coalition), validity (that coalition is the `exact` optimum of
// the committed view's inputs) and termination (every live agent commits, within two rounds of the last
// failure; in round 0 when nothing failed).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <queue>
#include <variant>

#include "print.hpp"
#include "pursuit/coordinator/agreement.hpp"
#include "pursuit/world/rng.hpp"

namespace proto = pursuit::protocol;
namespace c = pursuit::coordinator;
namespace w = pursuit::world;

namespace {

using Message = std::variant<proto::SkillAdvertMsg, proto::RoleProposalMsg, proto::RoleCommitMsg>;

struct Event {
  std::uint64_t time;
  std::uint64_t seq;
  enum Kind { kDeliver, kTimer, kLost, kAlive } kind;
  int agent;     // the receiver
  int peer = 0;  // kLost / kAlive: whose lease
  Message message;
  bool operator>(const Event& o) const { return time != o.time ? time > o.time : seq > o.seq; }
};

struct Faults {
  int crashes = 0;  // agents that crash
  bool false_suspicion = false;
  double duplicate = 0, drop = 0;
  std::uint64_t max_delay = 20;
};

class Schedule {
 public:
  Schedule(std::uint64_t seed, const Faults& faults) : rng_(seed), faults_(faults) {
    const int n = 2 + static_cast<int>(rng_.below(5));
    inputs_.epoch = 3;
    inputs_.width = inputs_.height = 12;
    for (int i = 0; i < n; ++i) {
      const auto id = static_cast<std::uint32_t>(10 + 2 * i);
      ids_.push_back(id);
      inputs_.pursuers[id] = {static_cast<int>(rng_.below(12)), static_cast<int>(rng_.below(12))};
      c::OwnSkills own;
      own.tasks_affected = rng_.below(6);
      own.tasks_achieved = own.tasks_affected ? rng_.below(own.tasks_affected + 1) : 0;
      skills_.push_back(own);
    }
    const int evaders = 1 + static_cast<int>(rng_.below(2));
    for (int j = 0; j < evaders; ++j)
      inputs_.evaders.push_back({static_cast<std::uint32_t>(100 + j),
                                 {static_cast<int>(rng_.below(12)), static_cast<int>(rng_.below(12))},
                                 1 + rng_.below(static_cast<std::uint32_t>(std::max(1, n / 2)))});
    // One tied group, held by all its members.
    const auto& e = inputs_.evaders[0];
    if (e.required <= ids_.size() && rng_.below(2)) {
      std::vector<std::uint32_t> members(ids_.begin(), ids_.begin() + e.required);
      for (std::uint32_t m : members) skills_[index(m)].tying.push_back({e.id, members, 0.3});
    }
    for (std::uint32_t id : ids_) agents_.emplace_back(id, c::AgreementOptions{100, "exact"});
    crashed_at_.assign(ids_.size(), UINT64_MAX);
    timer_at_.assign(ids_.size(), 0);
  }

  void run() {
    const std::set<std::uint32_t> all(ids_.begin(), ids_.end());
    std::vector<int> order(ids_.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    for (std::size_t i = order.size(); i > 1; --i)
      std::swap(order[i - 1], order[rng_.below(static_cast<std::uint32_t>(i))]);
    for (int a : order) {  // agents start the epoch at slightly different times
      now_ = rng_.below(10);
      handle(a, agents_[a].start(inputs_, skills_[a], all, now_));
    }
    const int crashes = std::min<int>(faults_.crashes, static_cast<int>(ids_.size()) - 1);
    for (int k = 0; k < crashes; ++k) {
      const int victim = static_cast<int>(rng_.below(static_cast<std::uint32_t>(ids_.size())));
      if (crashed_at_[victim] != UINT64_MAX) continue;
      crashed_at_[victim] = rng_.below(300);
      for (std::size_t a = 0; a < ids_.size();
           ++a)  // each peer's lease of the victim runs out (1 s ± jitter)
        if (static_cast<int>(a) != victim)
          push(crashed_at_[victim] + 250 + rng_.below(100), Event::kLost, a, victim);
    }
    if (faults_.false_suspicion) {
      const int a = static_cast<int>(rng_.below(static_cast<std::uint32_t>(ids_.size())));
      const int b = static_cast<int>(rng_.below(static_cast<std::uint32_t>(ids_.size())));
      // A lease that flaps: lost, then alive again — only for a peer that really is alive.
      if (a != b && crashed_at_[b] == UINT64_MAX) {
        const std::uint64_t t = rng_.below(200);
        push(t, Event::kLost, a, b);
        push(t + 50 + rng_.below(200), Event::kAlive, a, b);
      }
    }
    // Every failure is scheduled before stable_from_; after it the network is timely and loses nothing.
    stable_from_ = 400;
    for (std::uint64_t t : crashed_at_)
      if (t != UINT64_MAX) stable_from_ = std::max(stable_from_, t + 400);
    if (faults_.false_suspicion) stable_from_ = std::max<std::uint64_t>(stable_from_, 500);
    bool stable_seen = false;
    while (!queue_.empty() && queue_.top().time < 600000) {
      Event e = queue_.top();
      queue_.pop();
      now_ = e.time;
      if (!stable_seen && now_ >= stable_from_) {
        stable_seen = true;
        last_failure_round_ = maxRound();
      }
      if (e.time >= crashed_at_[e.agent]) continue;  // a crashed agent does nothing
      c::Agreement& agent = agents_[e.agent];
      if (std::getenv("PURSUIT_AGREEMENT_TRACE")) {  // a readable event log when debugging one seed
        fprintf(stderr, "t=%lu to=%u kind=%d", (unsigned long)now_, ids_[e.agent], (int)e.kind);
        if (auto* m = std::get_if<proto::SkillAdvertMsg>(&e.message))
          fprintf(stderr, " advert from %u e%u r%u", m->agent_id, m->epoch, m->round);
        if (auto* m = std::get_if<proto::RoleProposalMsg>(&e.message))
          fprintf(stderr, " proposal from %u r%u vd%lx cd%lx", m->agent_id, m->round,
                  (unsigned long)m->view_digest, (unsigned long)m->coalition_digest);
        if (auto* m = std::get_if<proto::RoleCommitMsg>(&e.message))
          fprintf(stderr, " commit from %u r%u view%zu cd%lx", m->agent_id, m->round, m->view.size(),
                  (unsigned long)m->coalition_digest);
        if (e.kind >= 2) fprintf(stderr, " peer %u", ids_[e.peer]);
        fprintf(stderr, " | agent round %u decided %d\n", agent.round(), (int)agent.decision().has_value());
      }
      switch (e.kind) {
        case Event::kDeliver:
          if (auto* m = std::get_if<proto::SkillAdvertMsg>(&e.message))
            handle(e.agent, agent.onAdvert(*m, now_));
          else if (auto* p = std::get_if<proto::RoleProposalMsg>(&e.message))
            handle(e.agent, agent.onProposal(*p, now_));
          else
            handle(e.agent, agent.onCommit(std::get<proto::RoleCommitMsg>(e.message), now_));
          break;
        case Event::kTimer:
          handle(e.agent, agent.onTimer(now_));
          break;
        case Event::kLost:
          handle(e.agent, agent.onPeerLost(ids_[e.peer], now_));
          break;
        case Event::kAlive:
          handle(e.agent, agent.onPeerAlive(ids_[e.peer], now_));
          break;
      }
    }
    if (!stable_seen) last_failure_round_ = maxRound();  // the schedule ran out before the network was stable
  }

  int crashed() const {
    return static_cast<int>(
        std::count_if(crashed_at_.begin(), crashed_at_.end(), [](auto t) { return t != UINT64_MAX; }));
  }
  std::uint32_t decidedRound() const {
    std::uint32_t r = 0;
    for (std::size_t a = 0; a < agents_.size(); ++a)
      if (crashed_at_[a] == UINT64_MAX && agents_[a].decision())
        r = std::max(r, agents_[a].decision()->round);
    return r;
  }

  void check(std::uint64_t seed, bool failure_free) const {
    std::optional<std::uint64_t> agreed;
    for (std::size_t a = 0; a < agents_.size(); ++a) {
      if (crashed_at_[a] != UINT64_MAX) continue;
      const auto& d = agents_[a].decision();
      ASSERT_TRUE(d.has_value()) << "seed " << seed << ": live agent " << ids_[a] << " never committed";
      if (!agreed) agreed = d->coalition_digest;
      ASSERT_EQ(*agreed, d->coalition_digest)
          << "seed " << seed << ": live agents committed different coalitions";
      // Validity: the `exact` optimum of the committed view, from the agents' true skills.
      c::CoalitionProblem p;
      p.width = inputs_.width;
      p.height = inputs_.height;
      p.evaders = inputs_.evaders;
      for (std::uint32_t id : d->view) {
        const auto& own = skills_[index(id)];
        p.pursuers.push_back({id, inputs_.pursuers.at(id), own.tasks_achieved, own.tasks_affected});
        for (const auto& t : own.tying) {
          const bool inside = std::all_of(t.pursuers.begin(), t.pursuers.end(), [&](std::uint32_t m) {
            return std::find(d->view.begin(), d->view.end(), m) != d->view.end();
          });
          const bool listed =
              std::any_of(p.tying.begin(), p.tying.end(), [&](auto& x) { return x.pursuers == t.pursuers; });
          if (inside && !listed) p.tying.push_back(t);
        }
      }
      const auto expected = c::makeCoalitionSolver("exact")->solve(p).coalition;
      ASSERT_EQ(d->coalition.groups, expected.groups) << "seed " << seed;
      // Termination within two rounds of the round reached when failures stopped; round 0 without failures.
      if (failure_free)
        ASSERT_EQ(d->round, 0u) << "seed " << seed;
      else
        ASSERT_LE(d->round, last_failure_round_ + 2) << "seed " << seed;
    }
  }

 private:
  int index(std::uint32_t id) const {
    return static_cast<int>(std::find(ids_.begin(), ids_.end(), id) - ids_.begin());
  }
  std::uint32_t maxRound() const {
    std::uint32_t r = 0;
    for (std::size_t a = 0; a < agents_.size(); ++a)
      if (crashed_at_[a] == UINT64_MAX) r = std::max(r, agents_[a].round());
    return r;
  }
  void push(std::uint64_t time, Event::Kind kind, std::size_t agent, int peer = 0, Message m = {}) {
    queue_.push(Event{time, seq_++, kind, static_cast<int>(agent), peer, std::move(m)});
  }
  void broadcast(int from, const Message& m) {
    for (std::size_t to = 0; to < agents_.size(); ++to) {
      if (static_cast<int>(to) == from) continue;
      const bool stable = now_ >= stable_from_;
      std::uint64_t at = now_ + rng_.below(static_cast<std::uint32_t>((stable ? 20 : faults_.max_delay) + 1));
      if (!stable && rng_.uniform() < faults_.drop) at += 30 + rng_.below(60);  // lost, then retransmitted
      push(at, Event::kDeliver, to, 0, m);
      if (!stable && rng_.uniform() < faults_.duplicate) push(at + rng_.below(40), Event::kDeliver, to, 0, m);
    }
  }
  void handle(int agent, const c::AgreementOutput& out) {
    for (const auto& why : out.rejected)
      ADD_FAILURE() << "agent " << ids_[agent] << ": " << why;  // honest agents never reject each other
    if (out.advert) broadcast(agent, *out.advert);
    if (out.proposal) broadcast(agent, *out.proposal);
    if (out.commit) broadcast(agent, *out.commit);
    if (!agents_[agent].decision() && agents_[agent].deadline() != timer_at_[agent]) {
      timer_at_[agent] = agents_[agent].deadline();
      push(timer_at_[agent], Event::kTimer, agent);
    }
  }

  w::Rng rng_;
  Faults faults_;
  c::EpochInputs inputs_;
  std::vector<std::uint32_t> ids_;
  std::vector<c::OwnSkills> skills_;
  std::vector<c::Agreement> agents_;
  std::vector<std::uint64_t> crashed_at_;
  std::vector<std::uint64_t> timer_at_;  // the deadline each agent's pending timer event is for
  std::priority_queue<Event, std::vector<Event>, std::greater<>> queue_;
  std::uint64_t now_ = 0, seq_ = 0, stable_from_ = 0;
  std::uint32_t last_failure_round_ = 0;
};

}  // namespace

TEST(AgreementSchedules, FailureFreeCommitsInTheFirstRound) {
  for (std::uint64_t seed = 1; seed <= 2000; ++seed) {
    Schedule s(seed, Faults{0, false, 0.2, 0.0, 20});  // reordering and duplicates are not failures
    s.run();
    s.check(seed, true);
    if (HasFatalFailure()) return;
  }
}

TEST(AgreementSchedules, SafeValidAndTerminatingUnderFaults) {
  int with_crash = 0, later_round = 0;
  const char* only = std::getenv("PURSUIT_AGREEMENT_SEED");  // replay one schedule (with the trace above)
  for (std::uint64_t seed = 1; seed <= 8000; ++seed) {
    if (only && std::strtoull(only, nullptr, 10) != seed) continue;
    w::Rng pick(seed * 7919);
    const Faults faults{static_cast<int>(pick.below(3)), pick.below(2) == 1, 0.2, 0.3, 5 + pick.below(150)};
    Schedule s(seed + 100000, faults);
    s.run();
    s.check(seed, false);
    if (HasFatalFailure()) return;
    with_crash += s.crashed() > 0;
    later_round += s.decidedRound() > 0;
  }
  // The schedules really exercise the failure paths.
  if (only) return;
  EXPECT_GT(with_crash, 3000);
  EXPECT_GT(later_round, 2000);
}
