// AgentNode with its leases on (DESIGN §5, "Liveness of peers"): any message renews a peer's lease, a
// pursuer never heard from is given up on after one lease, a pursuer that leaves the grid reopens a
// decided epoch, coalition messages of non-pursuers are refused, and heartbeats go out only after silence.
// Of two processes under one id, the lower nonce keeps it.
// The ten pursuers of the paper scenario run with their leases on, over one in-memory hub; the test plays
// the world and holds the clock.
#include <gtest/gtest.h>

#include <set>

#include "../fixtures/in_process_run.hpp"
#include "../fixtures/paper_scenario.hpp"

namespace proto = pursuit::protocol;
namespace c = pursuit::coordinator;
namespace d = pursuit::dds;
namespace r = pursuit::runtime;
namespace w = pursuit::world;

using namespace std::chrono_literals;

namespace {

constexpr auto kLease = 1000ms;
constexpr auto kHeartbeat = 100ms;

struct Cluster : pursuit::testing::InProcessRun {
  explicit Cluster(std::set<std::uint32_t> silent_peers = {})
      : InProcessRun(pursuit::testing::paperScenario("shortest")) {
    d::TopicSet topics;
    for (proto::Topic t : {proto::Topic::kMap, proto::Topic::kState, proto::Topic::kAdvert,
                           proto::Topic::kProposal, proto::Topic::kCommit, proto::Topic::kStatus})
      topics.add(t);
    // The world's endpoint; the test plays the world.
    world_bus = hub.connect(d::TopicSet{}.add(proto::Topic::kStatus).add(proto::Topic::kIntent));
    r::AgentNodeOptions leased;
    leased.heartbeat = kHeartbeat;
    leased.lease = kLease;
    leased.round_timeout = 5000ms;  // longer than the leases under test: no round times out here
    leased.nonce = 1;
    for (const auto& p : scenario.pursuers) {
      if (silent_peers.count(p.id)) continue;
      leased.nonce = p.id + 1;
      addAgent(p.id, topics, leased);
    }
  }

  r::AgentNode& leased() { return *nodes[0]; }

  proto::WorldStateMsg state(std::uint32_t tick, std::set<std::uint32_t> left = {}) const {
    proto::WorldStateMsg m;
    m.episode = 1;
    m.tick = tick;
    m.task_epoch = 1;
    m.digest = tick + 1;
    for (const auto& p : scenario.pursuers)
      if (!left.count(p.id))
        m.agents.push_back(
            {p.id, 0, static_cast<std::int16_t>(p.start.x), static_cast<std::int16_t>(p.start.y), -1});
    for (const auto& e : scenario.evaders)
      m.agents.push_back(
          {e.id, 1, static_cast<std::int16_t>(e.start.x), static_cast<std::int16_t>(e.start.y), -1});
    return m;
  }

  void toAll(const proto::Message& m, d::Clock::time_point now) {
    for (auto& n : nodes) n->handle(m, now);
  }

  // Delivers everything queued, except what `drop` says; returns how many were delivered.
  int pump(d::Clock::time_point now, const std::function<bool(const proto::Message&)>& drop = {}) {
    pursuit::testing::PumpOptions how;
    how.pass = [&](const proto::Message& m) { return !drop || !drop(m); };
    return static_cast<int>(InProcessRun::pump(now, how));
  }

  // Runs every node's timers every 20 ms up to `to`, delivering what they send (except what `drop` says).
  void advance(d::Clock::time_point& now, d::Clock::time_point to,
               const std::function<bool(const proto::Message&)>& drop = {}) {
    while (now < to) {
      now = std::min(to, now + 20ms);
      tick(now);
      pump(now, drop);
    }
  }
};

const d::Clock::time_point t0 = d::Clock::time_point{} + 100h;

}  // namespace

TEST(AgentLiveness, APursuerNeverHeardFromIsGivenUpOnAfterOneLease) {
  Cluster cluster({9});  // pursuer 9 is on the grid but its process never speaks
  auto now = t0;
  cluster.toAll(cluster.state(0), now);
  cluster.pump(now);
  cluster.advance(now, t0 + kLease - 20ms);
  EXPECT_EQ(cluster.leased().agreementPhase(), c::AgreementPhase::kAdvertised)
      << "given up before its lease ran out";
  EXPECT_TRUE(cluster.leased().hears(1)) << "the peers' heartbeats keep their leases while they wait";
  cluster.advance(now, t0 + kLease + 40ms);
  ASSERT_EQ(cluster.leased().agreementPhase(), c::AgreementPhase::kDecided) << "never given up on";
  EXPECT_FALSE(cluster.leased().hears(9));
  EXPECT_EQ(cluster.leased().agreementRound(), 0u);  // the view is complete without it: still round 0
}

TEST(AgentLiveness, AnyCoalitionMessageRenewsALease) {
  Cluster cluster;
  // Everything pursuer 9 sends is held back, but its advert, which everyone receives at t0 + 900 ms (each
  // of the nine receivers' queues holds a copy).
  std::vector<proto::Message> adverts_of_9;
  auto silence_9 = [&](const proto::Message& m) {
    if (proto::keyOf(m) != 9) return false;
    if (std::holds_alternative<proto::SkillAdvertMsg>(m)) adverts_of_9.push_back(m);
    return true;
  };
  auto now = t0;
  cluster.toAll(cluster.state(0), now);
  cluster.pump(now, silence_9);
  cluster.advance(now, t0 + 900ms, silence_9);
  ASSERT_EQ(adverts_of_9.size(), 9u);
  ASSERT_EQ(cluster.leased().agreementPhase(), c::AgreementPhase::kAdvertised);
  cluster.toAll(adverts_of_9.front(), now);  // the view is complete: everyone proposes, and waits for 9's
  cluster.pump(now, silence_9);
  ASSERT_EQ(cluster.leased().agreementPhase(), c::AgreementPhase::kProposed);
  // The advert renewed 9's lease: it holds 1.5 s after the epoch began, and runs out 1 s after the advert.
  cluster.advance(now, t0 + 1500ms, silence_9);
  EXPECT_TRUE(cluster.leased().hears(9));
  EXPECT_EQ(cluster.leased().agreementPhase(), c::AgreementPhase::kProposed);
  cluster.advance(now, t0 + 1960ms, silence_9);
  EXPECT_FALSE(cluster.leased().hears(9));
  EXPECT_EQ(cluster.leased().agreementRound(), 1u) << "a lost view member means a new round";
}

TEST(AgentLiveness, LeasesDoNotCountOnceDecided) {
  Cluster cluster;
  cluster.toAll(cluster.state(0), t0);
  cluster.pump(t0);
  ASSERT_EQ(cluster.leased().agreementPhase(), c::AgreementPhase::kDecided);
  // Peers say nothing while the coalition holds: the decision stands.
  cluster.leased().tick(t0 + 10 * kLease);
  EXPECT_EQ(cluster.leased().agreementPhase(), c::AgreementPhase::kDecided);
}

TEST(AgentLiveness, ADecidedMemberThatLeavesTheGridReopensTheEpochWithoutIt) {
  Cluster cluster;
  cluster.toAll(cluster.state(0), t0);
  cluster.pump(t0);
  ASSERT_EQ(cluster.leased().agreementPhase(), c::AgreementPhase::kDecided);
  // The world lost pursuer 4 (a member of a group in the paper scenario): it is missing from tick 1.
  cluster.toAll(cluster.state(1, {4}), t0 + 2 * kLease);
  cluster.pump(t0 + 2 * kLease);
  EXPECT_EQ(cluster.leased().agreementPhase(), c::AgreementPhase::kDecided);
  EXPECT_EQ(cluster.leased().agreementRound(), 1u);
  EXPECT_FALSE(cluster.leased().hears(4));
}

TEST(AgentLiveness, CoalitionMessagesOfNonPursuersAreRefusedAndEvaderHeartbeatsIgnored) {
  Cluster cluster;
  cluster.toAll(cluster.state(0), t0);
  const auto before = cluster.leased().rejectedMessages();
  proto::SkillAdvertMsg forged;
  forged.epoch = 1;
  forged.agent_id = 100;  // an evader of the scenario
  cluster.leased().handle(forged, t0);
  EXPECT_EQ(cluster.leased().rejectedMessages(), before + 1);
  EXPECT_FALSE(cluster.leased().hears(100));
  proto::AgentStatusMsg evader;
  evader.agent_id = 101;
  evader.role = 1;
  evader.nonce = 7;
  evader.stage = proto::AgentStage::kJoined;
  cluster.leased().handle(evader, t0);
  EXPECT_FALSE(cluster.leased().hears(101));
  EXPECT_EQ(cluster.leased().agreementPhase(), c::AgreementPhase::kAdvertised);
}

TEST(AgentLiveness, HeartbeatsOnlyAfterSilence) {
  Cluster cluster;
  auto now = t0;
  cluster.leased().tick(now);  // before the first world state: heartbeats, so that the world can start
  EXPECT_EQ(cluster.leased().heartbeatsSent(), 1u);
  cluster.toAll(cluster.state(0), now);
  cluster.pump(now);
  ASSERT_EQ(cluster.leased().agreementPhase(), c::AgreementPhase::kDecided);
  const auto at_start = cluster.leased().heartbeatsSent();
  // World states every 20 ms for 2 s: the intents are the agent's sign of life, no heartbeat.
  for (std::uint32_t tick = 1; tick <= 100; ++tick) {
    now += 20ms;
    cluster.toAll(cluster.state(tick), now);
    cluster.pump(now);
    for (auto& n : cluster.nodes) n->tick(now);
  }
  EXPECT_EQ(cluster.leased().heartbeatsSent(), at_start);
  // The world waits (no state): one heartbeat per period.
  for (int k = 0; k < 10; ++k) {
    now += kHeartbeat;
    cluster.leased().tick(now);
  }
  EXPECT_GE(cluster.leased().heartbeatsSent(), at_start + 9);
  EXPECT_LE(cluster.leased().heartbeatsSent(), at_start + 10);
}

// Another process heartbeats under a pursuer's id: the lower nonce keeps it. Given up before any world
// state, the id can be claimed anew (`--id auto`); given up during the run, the process only stops.
TEST(AgentLiveness, AnIdHeldByALowerNonceIsGivenUpAndSaysWhetherTheRunHadStarted) {
  const auto rival = [](std::uint32_t id, std::uint64_t nonce) {
    proto::AgentStatusMsg m;
    m.agent_id = id;
    m.role = 0;
    m.nonce = nonce;
    m.stage = proto::AgentStage::kWaitingForWorld;
    return m;
  };
  Cluster before;
  r::AgentNode& three = *before.nodes[3];                     // pursuer 3, nonce 4
  for (int k = 0; k < 3; ++k) three.handle(rival(3, 9), t0);  // a higher nonce: that one stops
  EXPECT_FALSE(three.failed());
  for (int k = 0; k < 3; ++k) three.handle(rival(3, 2), t0);
  ASSERT_TRUE(three.failed());
  EXPECT_NE(three.failure().find("another process plays agent 3 (nonce 2"), std::string::npos)
      << three.failure();
  EXPECT_TRUE(three.yieldedIdBeforeStart());

  Cluster during;
  during.toAll(during.state(0), t0);
  r::AgentNode& playing = *during.nodes[3];
  for (int k = 0; k < 3; ++k) playing.handle(rival(3, 2), t0);
  ASSERT_TRUE(playing.failed());
  EXPECT_FALSE(playing.yieldedIdBeforeStart());
}
