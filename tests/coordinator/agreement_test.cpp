// The agreement protocol (DESIGN §5), rule by rule.
#include "pursuit/coordinator/agreement.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <deque>
#include <variant>

#include "print.hpp"

namespace proto = pursuit::protocol;
namespace c = pursuit::coordinator;

namespace {

c::EpochInputs inputs(std::uint32_t epoch = 1) {
  c::EpochInputs in;
  in.epoch = epoch;
  in.width = in.height = 20;
  in.pursuers = {{1, {0, 0}}, {2, {10, 10}}, {3, {19, 0}}};
  in.evaders = {{100, {5, 5}, 2}};
  return in;
}

c::OwnSkills skills(std::uint32_t ts, std::uint32_t ta) { return {ts, ta, {}}; }

using Message = std::variant<proto::SkillAdvertMsg, proto::RoleProposalMsg, proto::RoleCommitMsg>;

// Agents 1, 2, 3 on an instant, lossless network; `cut` drops what a given agent sends.
struct Net {
  std::vector<c::Agreement> agents;
  std::deque<std::pair<int, Message>> queue;  // (sender index, message)
  std::vector<std::string> rejected;
  std::set<int> cut;

  Net() {
    for (std::uint32_t id : {1u, 2u, 3u}) agents.emplace_back(id, c::AgreementOptions{100, "exact"});
  }
  void take(int from, const c::AgreementOutput& o) {
    rejected.insert(rejected.end(), o.rejected.begin(), o.rejected.end());
    if (cut.count(from)) return;
    if (o.advert) queue.emplace_back(from, *o.advert);
    if (o.proposal) queue.emplace_back(from, *o.proposal);
    if (o.commit) queue.emplace_back(from, *o.commit);
  }
  void deliver(int to, const Message& m, std::uint64_t now = 0) {
    auto& a = agents[to];
    if (auto* x = std::get_if<proto::SkillAdvertMsg>(&m))
      take(to, a.onAdvert(*x, now));
    else if (auto* y = std::get_if<proto::RoleProposalMsg>(&m))
      take(to, a.onProposal(*y, now));
    else
      take(to, a.onCommit(std::get<proto::RoleCommitMsg>(m), now));
  }
  void pump(std::uint64_t now = 0) {
    while (!queue.empty()) {
      auto [from, m] = queue.front();
      queue.pop_front();
      for (int to = 0; to < static_cast<int>(agents.size()); ++to)
        if (to != from) deliver(to, m, now);
    }
  }
  void startAll(std::set<std::uint32_t> live = {1, 2, 3}) {
    const c::OwnSkills own[3] = {skills(3, 4), skills(0, 0), skills(2, 2)};
    for (int i = 0; i < 3; ++i) take(i, agents[i].start(inputs(), own[i], live, 0));
  }
};

proto::SkillAdvertMsg honestAdvert(std::uint32_t id, std::uint32_t ts, std::uint32_t ta,
                                   std::uint32_t epoch = 1) {
  c::Agreement probe(id, {});
  auto out = probe.start(inputs(epoch), skills(ts, ta), {id}, 0);
  return *out.advert;
}

}  // namespace

TEST(Agreement, FailureFreeCommitsInRoundZeroAfterTwoExchanges) {
  Net net;
  net.startAll();
  ASSERT_EQ(net.queue.size(), 3u);  // exchange 1: the adverts
  net.pump();
  for (const auto& a : net.agents) {
    ASSERT_TRUE(a.decision().has_value());
    EXPECT_EQ(a.decision()->round, 0u);
    EXPECT_EQ(a.decision()->view, (std::vector<std::uint32_t>{1, 2, 3}));
  }
  // The committed coalition is the exact optimum of the inputs.
  c::CoalitionProblem p = c::Agreement::problemOf(
      inputs(), {honestAdvert(1, 3, 4), honestAdvert(2, 0, 0), honestAdvert(3, 2, 2)});
  EXPECT_EQ(net.agents[0].decision()->coalition.groups,
            c::makeCoalitionSolver("exact")->solve(p).coalition.groups);
  EXPECT_TRUE(net.rejected.empty());
  // Roles: ω 0.75 and 1.0 outweigh distance here, so 1 and 3 pursue, 2 (ω 0.1) idles.
  EXPECT_EQ(net.agents[0].decision()->members, (std::vector<std::uint32_t>{1, 3}));
  EXPECT_EQ(net.agents[2].decision()->members, (std::vector<std::uint32_t>{1, 3}));
  EXPECT_EQ(net.agents[1].decision()->evader, -1);
  EXPECT_EQ(net.agents[0].decision()->evader, 100);
}

TEST(Agreement, WaitsForEveryLivePeerBeforeProposing) {
  Net net;
  net.cut = {2};  // agent 3 is silent
  net.startAll();
  net.pump();
  EXPECT_FALSE(net.agents[0].decision().has_value());
  EXPECT_FALSE(net.agents[1].decision().has_value());
  // Its lease runs out at both others: round 1 with the view {1, 2}.
  net.take(0, net.agents[0].onPeerLost(3, 10));
  net.take(1, net.agents[1].onPeerLost(3, 10));
  net.pump(10);
  ASSERT_TRUE(net.agents[0].decision().has_value());
  EXPECT_EQ(net.agents[0].decision()->view, (std::vector<std::uint32_t>{1, 2}));
  EXPECT_EQ(net.agents[1].decision()->coalition_digest, net.agents[0].decision()->coalition_digest);
}

TEST(Agreement, MissingProposalAtTheDeadlineStartsTheNextRoundWithALongerDeadline) {
  c::Agreement a(1, {100, "exact"});
  auto out = a.start(inputs(), skills(0, 0), {1, 2}, 1000);
  EXPECT_EQ(a.deadline(), 1100u);
  EXPECT_FALSE(a.onTimer(1099).advert.has_value());
  out = a.onTimer(1100);
  ASSERT_TRUE(out.advert.has_value());
  EXPECT_EQ(out.advert->round, 1u);
  EXPECT_EQ(a.deadline(), 1300u);  // 2 × 100 ms
}

TEST(Agreement, LostViewMemberAfterProposalMeansANewRound) {
  Net net;
  net.startAll();
  // Deliver only the adverts, so that everyone proposes but no proposal arrives yet.
  std::vector<std::pair<int, Message>> adverts(net.queue.begin(), net.queue.end());
  net.queue.clear();
  for (auto& [from, m] : adverts)
    for (int to = 0; to < 3; ++to)
      if (to != from) net.deliver(to, m);
  net.queue.clear();
  EXPECT_EQ(net.agents[0].round(), 0u);
  auto out = net.agents[0].onPeerLost(2, 5);
  ASSERT_TRUE(out.advert.has_value());
  EXPECT_EQ(out.advert->round, 1u);
}

TEST(Agreement, RefusesBadAdvertsAndNamesTheSender) {
  c::Agreement a(1, {});
  (void)a.start(inputs(), skills(0, 0), {1, 2, 3}, 0);
  auto refused = [&](proto::SkillAdvertMsg m, const std::string& rule) {
    const auto out = a.onAdvert(m, 0);
    ASSERT_EQ(out.rejected.size(), 1u) << rule;
    EXPECT_NE(out.rejected[0].find("agent " + std::to_string(m.agent_id)), std::string::npos)
        << out.rejected[0];
    EXPECT_NE(out.rejected[0].find(rule), std::string::npos) << out.rejected[0];
    EXPECT_FALSE(out.proposal.has_value());
  };
  proto::SkillAdvertMsg m = honestAdvert(2, 1, 2);
  m.tasks_achieved = 3;
  refused(m, "tasks_achieved exceeds tasks_affected");
  m = honestAdvert(2, 1, 2);
  m.omega = 0.9;
  refused(m, "omega does not match");
  m = honestAdvert(2, 1, 2);
  m.distances[0].distance = 1.0;  // claims to be next to the evader
  refused(m, "Dist to evader 100 does not match");
  m = honestAdvert(2, 1, 2);
  m.distances.clear();
  refused(m, "Dist does not list");
  m = honestAdvert(2, 1, 2);
  m.agent_id = 9;
  refused(m, "unknown pursuer");
  m = honestAdvert(2, 1, 2);
  m.tying = {{100, {1, 2}, 1.5}};
  refused(m, "tying value outside [0, 1]");
  m = honestAdvert(2, 1, 2);
  m.tying = {{100, {1, 3}, 0.5}};
  refused(m, "not in");
  m = honestAdvert(2, 1, 2);
  m.tying = {{100, {2, 7}, 0.5}};
  refused(m, "unknown pursuer 7");
  refused(honestAdvert(2, 1, 2, 0), "stale epoch 0");
  // A second, different advert in the same round is refused; the first one stands.
  EXPECT_TRUE(a.onAdvert(honestAdvert(2, 1, 2), 0).rejected.empty());
  refused(honestAdvert(2, 2, 2), "changed its skills");
}

TEST(Agreement, BadAdvertNeverChangesTheCoalition) {
  Net honest, attacked;
  honest.startAll();
  honest.pump();
  attacked.startAll();
  // A forged advert for agent 3 arrives first, claiming ω 1 and a distance of 0.
  proto::SkillAdvertMsg forged = honestAdvert(3, 2, 2);
  forged.distances[0].distance = 0.0;
  for (int to = 0; to < 2; ++to) attacked.deliver(to, forged);
  attacked.pump();
  EXPECT_FALSE(attacked.rejected.empty());
  for (int i = 0; i < 3; ++i)
    EXPECT_EQ(attacked.agents[i].decision()->coalition_digest, honest.agents[i].decision()->coalition_digest);
}

TEST(Agreement, MessagesOfALaterEpochWaitForStart) {
  Net net;
  const c::OwnSkills own[3] = {skills(3, 4), skills(0, 0), skills(2, 2)};
  for (int i = 1; i < 3; ++i) net.take(i, net.agents[i].start(inputs(), own[i], {1, 2, 3}, 0));
  auto early = net.queue;  // agent 1 has not started the epoch yet
  net.queue.clear();
  for (auto& [from, m] : early) net.deliver(0, m);
  EXPECT_FALSE(net.agents[0].decision().has_value());
  net.take(0, net.agents[0].start(inputs(), own[0], {1, 2, 3}, 0));
  for (auto& [from, m] : early)
    for (int to = 1; to < 3; ++to)
      if (to != from) net.deliver(to, m);
  net.pump();
  for (const auto& a : net.agents) EXPECT_TRUE(a.decision().has_value());
}

TEST(Agreement, LateAgentAdoptsAVerifiedCommitAndRefusesAForgedOne) {
  Net net;
  net.startAll();
  net.pump();
  // A newcomer that holds the round-0 adverts verifies a commit against them.
  c::Agreement late(1, {});
  (void)late.start(inputs(), skills(3, 4), {1, 2, 3}, 0);
  (void)late.onAdvert(honestAdvert(2, 0, 0), 0);
  proto::RoleCommitMsg forged = proto::RoleCommitMsg{1, 0, 3, 0, 12345, {1, 2, 3}};
  auto out = late.onAdvert(honestAdvert(3, 2, 2), 0);  // now it has them all and proposes itself
  ASSERT_TRUE(out.proposal.has_value());
  forged.view_digest = out.proposal->view_digest;
  out = late.onCommit(forged, 0);
  ASSERT_EQ(out.rejected.size(), 1u);
  EXPECT_NE(out.rejected[0].find("agent 3"), std::string::npos);
  EXPECT_FALSE(late.decision().has_value());
  proto::RoleCommitMsg real{1, 0, 2, 0, 0, {1, 2, 3}};
  real.view_digest = forged.view_digest;
  real.coalition_digest = net.agents[1].decision()->coalition_digest;
  out = late.onCommit(real, 0);
  ASSERT_TRUE(late.decision().has_value());
  EXPECT_TRUE(out.decided);
  EXPECT_EQ(late.decision()->coalition_digest, net.agents[1].decision()->coalition_digest);
}

TEST(Agreement, FalselySuspectingADecidedMemberReopensUntilItIsLiveAgain) {
  Net net;
  net.startAll();
  net.pump();
  const auto decided = *net.agents[0].decision();
  // Agent 1 suspects 2: it reopens the epoch; its advert of round 1 carries its vote of round 0.
  auto out = net.agents[0].onPeerLost(2, 10);
  ASSERT_TRUE(out.advert.has_value());
  EXPECT_EQ(out.advert->round, 1u);
  EXPECT_EQ(out.advert->vote_round, 0);
  EXPECT_EQ(out.advert->vote_view, decided.view);
  EXPECT_EQ(out.advert->vote_coalition_digest, decided.coalition_digest);
  EXPECT_EQ(net.agents[0].phase(), c::AgreementPhase::kAdvertised);
  // The decided agents keep their decision: a later round does not reopen theirs.
  net.take(0, out);
  net.pump(10);
  EXPECT_EQ(net.agents[1].phase(), c::AgreementPhase::kDecided);
  EXPECT_EQ(net.agents[1].decision()->round, 0u);
  EXPECT_FALSE(net.agents[0].decision().has_value());
  // Agent 2 is live after all: agent 1 adopts the decision it had, verified from the commits it holds.
  out = net.agents[0].onPeerAlive(2, 20);
  EXPECT_TRUE(out.decided);
  ASSERT_TRUE(net.agents[0].decision().has_value());
  EXPECT_EQ(net.agents[0].decision()->coalition_digest, decided.coalition_digest);
  EXPECT_EQ(net.agents[0].decision()->view, decided.view);
}

TEST(Agreement, DecidedAgentIgnoresALaterRound) {
  Net net;
  net.cut = {2};
  net.startAll();
  net.take(0, net.agents[0].onPeerLost(3, 10));
  net.take(1, net.agents[1].onPeerLost(3, 10));
  net.pump(10);
  ASSERT_EQ(net.agents[0].phase(), c::AgreementPhase::kDecided);
  proto::SkillAdvertMsg later = honestAdvert(3, 2, 2);
  later.round = 4;
  const auto out = net.agents[0].onAdvert(later, 20);
  EXPECT_FALSE(out.advert.has_value());
  EXPECT_EQ(net.agents[0].phase(), c::AgreementPhase::kDecided);
}

TEST(Agreement, LostMemberOfTheDecidedViewReopensTheEpochWithoutIt) {
  Net net;
  net.startAll();
  net.pump();
  ASSERT_EQ(net.agents[0].decision()->view, (std::vector<std::uint32_t>{1, 2, 3}));
  // Agent 3 leaves the grid mid-pursuit: 1 and 2 learn it from the world state.
  net.cut = {2};
  net.take(0, net.agents[0].onPeerLost(3, 50));
  net.take(1, net.agents[1].onPeerLost(3, 50));
  net.pump(50);
  for (int i : {0, 1}) {
    ASSERT_TRUE(net.agents[i].decision().has_value());
    EXPECT_EQ(net.agents[i].decision()->round, 1u);
    EXPECT_EQ(net.agents[i].decision()->view, (std::vector<std::uint32_t>{1, 2}));
  }
  EXPECT_EQ(net.agents[0].decision()->coalition_digest, net.agents[1].decision()->coalition_digest);
}

TEST(Agreement, HealedPartitionTakesTheLargerView) {
  Net net;
  net.cut = {2};  // agent 3 cannot be heard: 1 and 2 agree without it
  net.startAll();
  net.take(0, net.agents[0].onPeerLost(3, 10));
  net.take(1, net.agents[1].onPeerLost(3, 10));
  net.pump(10);
  ASSERT_TRUE(net.agents[0].decision().has_value());
  const auto small = net.agents[0].decision()->coalition_digest;
  // A full-view commit of round 0 that agent 1 can verify wins over its own smaller one.
  Net full;
  full.startAll();
  full.pump();
  const auto& d = full.agents[2].decision();
  ASSERT_TRUE(d.has_value());
  std::vector<proto::SkillAdvertMsg> adverts{honestAdvert(1, 3, 4), honestAdvert(2, 0, 0),
                                             honestAdvert(3, 2, 2)};
  proto::RoleCommitMsg commit{1, 0, 3, c::Agreement::viewDigest(1, adverts), d->coalition_digest, {1, 2, 3}};
  (void)net.agents[0].onAdvert(honestAdvert(3, 2, 2), 20);  // the partition heals: 3's advert arrives
  (void)net.agents[0].onPeerAlive(3, 20);                   // ... and renews its lease
  const auto out = net.agents[0].onCommit(commit, 20);
  EXPECT_TRUE(out.decided);
  EXPECT_EQ(net.agents[0].decision()->view.size(), 3u);
  ASSERT_NE(small, d->coalition_digest);  // {1, 2} alone must pursue; with 3 the optimum is {1, 3}
  EXPECT_EQ(net.agents[0].decision()->coalition_digest, d->coalition_digest);
  EXPECT_EQ(net.agents[0].decision()->members, (std::vector<std::uint32_t>{1, 3}));
}

TEST(Agreement, SameCoalitionFromAnotherViewIsAMismatch) {
  c::Agreement a(1, {100, "exact"});
  (void)a.start(inputs(), skills(3, 4), {1, 2, 3}, 0);
  (void)a.onAdvert(honestAdvert(2, 0, 0), 0);
  const auto proposed = a.onAdvert(honestAdvert(3, 2, 2), 0).proposal;
  ASSERT_TRUE(proposed.has_value());
  proto::RoleProposalMsg from2 = *proposed;
  from2.agent_id = 2;
  from2.evader = -1;
  from2.members.clear();
  // Agent 3 lost agent 2: from the view {1, 3} it finds the same coalition, {1, 3} pursue.
  proto::RoleProposalMsg from3 = *proposed;
  from3.agent_id = 3;
  from3.view_digest = c::Agreement::viewDigest(1, {honestAdvert(1, 3, 4), honestAdvert(3, 2, 2)});
  ASSERT_NE(from3.view_digest, proposed->view_digest);

  (void)a.onProposal(from2, 0);
  const auto out = a.onProposal(from3, 0);

  EXPECT_FALSE(a.decision().has_value());
  ASSERT_TRUE(out.advert.has_value());
  EXPECT_EQ(out.advert->round, 1u);
  EXPECT_EQ(a.round(), 1u);
}

TEST(Agreement, CommitWithTheRightCoalitionButAWrongViewDigestIsRefused) {
  Net net;
  net.startAll();
  net.pump();
  const auto& decided = net.agents[2].decision();
  ASSERT_TRUE(decided.has_value());
  c::Agreement late(1, {});
  (void)late.start(inputs(), skills(3, 4), {1, 2, 3}, 0);
  (void)late.onAdvert(honestAdvert(2, 0, 0), 0);
  (void)late.onAdvert(honestAdvert(3, 2, 2), 0);
  const auto view_digest =
      c::Agreement::viewDigest(1, {honestAdvert(1, 3, 4), honestAdvert(2, 0, 0), honestAdvert(3, 2, 2)});
  const proto::RoleCommitMsg commit{1, 0, 3, view_digest ^ 1, decided->coalition_digest, {1, 2, 3}};

  const auto out = late.onCommit(commit, 0);

  ASSERT_EQ(out.rejected.size(), 1u);
  EXPECT_NE(out.rejected[0].find("agent 3"), std::string::npos) << out.rejected[0];
  EXPECT_NE(out.rejected[0].find("view digest"), std::string::npos) << out.rejected[0];
  EXPECT_FALSE(out.decided);
  EXPECT_FALSE(late.decision().has_value());
}

TEST(Agreement, ProposalFromAnIdThatIsNoPursuerIsRefused) {
  c::Agreement a(1, {100, "exact"});
  (void)a.start(inputs(), skills(3, 4), {1, 2}, 0);
  const auto proposed = a.onAdvert(honestAdvert(2, 0, 0), 0).proposal;
  ASSERT_TRUE(proposed.has_value());
  proto::RoleProposalMsg stranger = *proposed;
  stranger.agent_id = 9;

  const auto out = a.onProposal(stranger, 0);

  ASSERT_EQ(out.rejected.size(), 1u);
  EXPECT_NE(out.rejected[0].find("agent 9"), std::string::npos) << out.rejected[0];
  EXPECT_NE(out.rejected[0].find("unknown pursuer"), std::string::npos) << out.rejected[0];
  EXPECT_FALSE(a.decision().has_value());
  // The view's own member still decides it.
  proto::RoleProposalMsg from2 = *proposed;
  from2.agent_id = 2;
  EXPECT_TRUE(a.onProposal(from2, 0).decided);
}

// R2, the votes (DESIGN §5, one-decree Paxos): agents 1 and 2 proposed X over the view {1, 2} while 3 was
// not heard, and neither decided (their proposals were lost); 3 comes back, and round 1 has the view
// {1, 2, 3}. Its adverts carry the votes for X, whose view lies inside the new one: X (with its view) is
// proposed again and decided in round 1, not the optimum of {1, 2, 3} (with 3's ω of 1.0, {1, 3} would
// pursue).
TEST(Agreement, ALaterRoundProposesTheHighestVoteWhoseViewLiesInsideItsView) {
  Net net;
  const c::OwnSkills own[3] = {skills(3, 4), skills(0, 0), skills(2, 2)};
  net.take(0, net.agents[0].start(inputs(), own[0], {1, 2}, 0));
  net.take(1, net.agents[1].start(inputs(), own[1], {1, 2}, 0));
  // The adverts of 1 and 2 reach each other only; both propose X, and the proposals are lost.
  std::vector<std::pair<int, Message>> adverts(net.queue.begin(), net.queue.end());
  net.queue.clear();
  for (auto& [from, m] : adverts) net.deliver(1 - from, m);
  ASSERT_EQ(net.agents[0].phase(), c::AgreementPhase::kProposed);
  net.queue.clear();
  EXPECT_FALSE(net.agents[0].decision() || net.agents[1].decision());
  // 3 starts, hearing everyone; 1 and 2 hear it again and reach round 1 by the deadline.
  net.take(2, net.agents[2].start(inputs(), own[2], {1, 2, 3}, 50));
  net.queue.clear();  // its round-0 advert went nowhere
  for (int i = 0; i < 2; ++i) {
    net.take(i, net.agents[i].onPeerAlive(3, 50));
    if (net.agents[i].round() == 0) net.take(i, net.agents[i].onTimer(net.agents[i].deadline()));
    ASSERT_EQ(net.agents[i].round(), 1u);
  }
  net.pump(200);
  for (std::size_t i = 0; i < net.agents.size(); ++i) {
    const auto& a = net.agents[i];
    ASSERT_TRUE(a.decision().has_value()) << "agent " << i + 1;
    EXPECT_EQ(a.decision()->round, 1u);
    EXPECT_EQ(a.decision()->view, (std::vector<std::uint32_t>{1, 2}));  // the vote's, proposed again whole
  }
  EXPECT_EQ(net.agents[0].decision()->members, (std::vector<std::uint32_t>{1, 2}));  // X, the vote
  EXPECT_EQ(net.agents[1].decision()->members, (std::vector<std::uint32_t>{1, 2}));
  EXPECT_EQ(net.agents[2].decision()->evader, -1);  // 3 idles
  EXPECT_EQ(net.agents[2].decision()->coalition_digest, net.agents[0].decision()->coalition_digest);
}

// A pursuer remembers the Tying of a group with a pursuer that is not in this epoch (lost, absent from the
// episode): it advertises without that entry, so its peers do not refuse its advert, and the epoch decides.
TEST(Agreement, TyingOfAGroupWithAPursuerOutsideTheEpochIsNotAdvertised) {
  Net net;
  c::EpochInputs two = inputs();
  two.pursuers.erase(3);  // pursuer 3 was lost: the epoch has 1 and 2
  const c::OwnSkills with_lost{3, 4, {{100, {1, 3}, 0.3}, {100, {1, 2}, 0.4}}};
  auto out = net.agents[0].start(two, with_lost, {1, 2}, 0);
  ASSERT_TRUE(out.advert.has_value());
  ASSERT_EQ(out.advert->tying.size(), 1u);
  EXPECT_EQ(out.advert->tying[0].pursuers, (std::vector<std::uint32_t>{1, 2}));
  net.take(0, out);
  net.take(1, net.agents[1].start(two, skills(0, 0), {1, 2}, 0));
  net.cut = {2};  // pursuer 3's agent is not in this epoch
  net.pump();
  EXPECT_TRUE(net.rejected.empty()) << net.rejected.front();
  ASSERT_TRUE(net.agents[0].decision().has_value());
  ASSERT_TRUE(net.agents[1].decision().has_value());
  EXPECT_EQ(net.agents[0].decision()->members, (std::vector<std::uint32_t>{1, 2}));
}

// Two different views whose words, concatenated without lengths, are the same sequence: (1, 0, 0) then an
// advert (2, 1, 2), against (1, 0, 0) holding one tying entry {evader 2, [1], the double whose bits are 2}.
// The digest length-prefixes every list, so the two cannot hash alike.
TEST(Agreement, ViewsThatDifferOnlyInWhereAListEndsHaveDifferentDigests) {
  auto advert = [](std::uint32_t id, std::uint32_t ts, std::uint32_t ta) {
    proto::SkillAdvertMsg m;
    m.agent_id = id;
    m.tasks_achieved = ts;
    m.tasks_affected = ta;
    return m;
  };
  double bits_two = 0;
  const std::uint64_t two = 2;
  std::memcpy(&bits_two, &two, sizeof bits_two);
  proto::SkillAdvertMsg tied = advert(1, 0, 0);
  tied.tying.push_back({2, {1}, bits_two});
  EXPECT_NE(c::Agreement::viewDigest(1, {advert(1, 0, 0), advert(2, 1, 2)}),
            c::Agreement::viewDigest(1, {tied}));
  // and a list's end moved from one tying entry to the next
  proto::SkillAdvertMsg a = advert(1, 0, 0), b = advert(1, 0, 0);
  a.tying = {{2, {1, 3}, 0.5}};
  b.tying = {{2, {1}, 0.5}};
  EXPECT_NE(c::Agreement::viewDigest(1, {a}), c::Agreement::viewDigest(1, {b}));
}
