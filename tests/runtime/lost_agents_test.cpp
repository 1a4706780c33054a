// Lost agents (DESIGN §7): the world counts every message of a joined agent as a sign of life, declares
// one silent for longer than the lease lost (it leaves the grid at the end of that tick and is recorded),
// and lets it play again from the next episode start at which it is heard. Also the epoch record of a
// re-coalition: deliveries of each pursuer's latest commit, the groups finally played. In-memory bus, the
// clock driven by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <set>

#include "../fixtures/in_process_run.hpp"
#include "../fixtures/paper_scenario.hpp"
#include "../world/print.hpp"

namespace proto = pursuit::protocol;
namespace d = pursuit::dds;
namespace r = pursuit::runtime;
namespace w = pursuit::world;
using std::chrono::milliseconds;

namespace {

w::Scenario paperWithMaxTicks(std::uint32_t max_ticks) {
  w::Scenario s = pursuit::testing::paperScenario();
  s.episodes.max_ticks = max_ticks;
  return s;
}

struct WorldRun : pursuit::testing::InProcessRun {
  explicit WorldRun(std::uint32_t max_ticks = 1000, std::uint32_t episodes = 2)
      : InProcessRun(paperWithMaxTicks(max_ticks)) {
    d::TopicSet observer_topics;
    observer_topics.add(proto::Topic::kMap).add(proto::Topic::kState);
    connectObserver(observer_topics);
    r::WorldOptions o;
    o.seed = 11;
    o.episodes = episodes;
    o.intent_timeout = milliseconds(10000);  // deadlines do not interfere unless a test wants them
    startWorld(o, d::TopicSet{}, t0);
  }

  // A heartbeat of a joined agent (nonce 1000 + id unless `nonce`) that hears every pursuer.
  void heartbeat(std::uint32_t id, int at_ms, std::uint64_t nonce = 0,
                 proto::AgentStage stage = proto::AgentStage::kJoined) {
    proto::AgentStatusMsg m = pursuit::testing::joinedHeartbeat(scenario, id, 11);
    if (nonce != 0) m.nonce = nonce;
    m.stage = stage;
    world->handle(m, at(at_ms));
  }
  // Every agent joins and hears every pursuer: the first episode begins.
  void joinAll(int at_ms = 100) {
    for (const auto& p : scenario.pursuers) heartbeat(p.id, at_ms);
    for (const auto& e : scenario.evaders) heartbeat(e.id, at_ms);
  }
  d::Clock::time_point at(int ms) const { return t0 + milliseconds(ms); }

  // The latest world state published so far.
  const proto::WorldStateMsg& state() {
    observe();
    return last;
  }
  bool onGrid(std::uint32_t id) {
    const auto& agents = state().agents;
    return std::any_of(agents.begin(), agents.end(), [&](auto& a) { return a.agent_id == id; });
  }
  // Intents for the latest state from every agent on the grid but `silent`; `group` gives a pursuer's.
  void answerAll(int at_ms, std::set<std::uint32_t> silent = {},
                 const std::function<std::int32_t(std::uint32_t)>& group = {}) {
    answer(state(), at(at_ms), silent, group);
  }
  proto::RoleCommitMsg commitOf(std::uint32_t id, std::uint32_t epoch, std::uint32_t round,
                                std::uint32_t deliveries, std::vector<std::uint32_t> view = {}) const {
    proto::RoleCommitMsg m;
    m.agent_id = id;
    m.epoch = epoch;
    m.round = round;
    m.deliveries = deliveries;
    m.view = std::move(view);
    return m;
  }
};

}  // namespace

TEST(LostAgents, ALeavingAgentBlocksItsCellUntilTheEndOfTheTick) {
  const w::Grid grid(3, 1);
  w::Game game(grid, {{1, w::Role::kPursuer, {0, 0}, true}, {2, w::Role::kPursuer, {1, 0}, true}});
  game.leave(2);
  const std::vector<w::Action> moves = {w::Action::kEast, w::Action::kStay};
  const auto report = game.applyTick(moves);
  EXPECT_EQ(report.refused, std::vector<std::uint32_t>{1});  // agent 2 still stands on (1, 0)
  EXPECT_FALSE(game.agents()[1].active);
  EXPECT_FALSE(game.occupied({1, 0}));
  game.applyTick(moves);
  EXPECT_EQ(game.agents()[0].pos, (w::Cell{1, 0}));
}

TEST(LostAgents, ASilentAgentIsLostAfterTheLeaseAndLeavesTheGridAtTheEndOfThatTick) {
  WorldRun run;
  run.joinAll(100);
  ASSERT_EQ(run.world->episode(), 1u);
  run.answerAll(200, {3});        // pursuer 3 falls silent after its heartbeat at 100 ms
  run.world->tick(run.at(1100));  // silent for exactly the lease: not yet lost
  EXPECT_EQ(run.state().tick, 0u);
  EXPECT_TRUE(run.world->result().lost.empty());
  run.world->tick(run.at(1101));
  // No longer awaited: the tick is applied without it, and the next state no longer lists it.
  EXPECT_EQ(run.state().tick, 1u);
  EXPECT_FALSE(run.onGrid(3));
  EXPECT_TRUE(run.onGrid(4));
  ASSERT_EQ(run.world->result().lost.size(), 1u);
  const r::LostRecord& lost = run.world->result().lost.front();
  EXPECT_EQ(lost.agent, 3u);
  EXPECT_EQ(lost.role, "pursuer");
  EXPECT_EQ(lost.episode, 1u);
  EXPECT_EQ(lost.tick, 0u);
  EXPECT_EQ(lost.silent_ms, 1001u);
  EXPECT_EQ(lost.reason, r::LossReason::kLease);
  EXPECT_EQ(run.world->missingIntents(), 0u);  // a lost agent's stay is not a missed deadline
  run.world->tick(run.at(1200));               // declared once
  EXPECT_EQ(run.world->result().lost.size(), 1u);
  const auto json = r::toJson(run.world->result());
  ASSERT_EQ(json["lost"].size(), 1u);
  EXPECT_EQ(json["lost"][0]["agent"], 3);
  EXPECT_EQ(json["lost"][0]["episode"], 1);
  EXPECT_EQ(json["lost"][0]["tick"], 0);
}

// Every kind of message of a joined agent renews its presence, not only heartbeats.
TEST(LostAgents, IntentsAdvertsProposalsAndCommitsRenewPresence) {
  for (int kind = 0; kind < 4; ++kind) {
    WorldRun run;
    run.joinAll(100);
    run.answerAll(200, {3});
    proto::Message message;
    if (kind == 0) {
      proto::MoveIntentMsg m;  // for the current tick (0)
      m.agent_id = 3;
      m.episode = 1;
      message = m;
    } else if (kind == 1) {
      proto::SkillAdvertMsg m;
      m.agent_id = 3;
      m.epoch = 1;
      message = m;
    } else if (kind == 2) {
      proto::RoleProposalMsg m;
      m.agent_id = 3;
      m.epoch = 1;
      message = m;
    } else {
      message = run.commitOf(3, 1, 0, 5);
    }
    run.world->handle(message, run.at(900));
    run.answerAll(950, {3});  // tick 1 when the intent completed tick 0; otherwise a repeat, refused
    run.world->tick(run.at(1850));
    EXPECT_TRUE(run.world->result().lost.empty()) << "message kind " << kind;
    run.world->tick(run.at(1901));
    ASSERT_EQ(run.world->result().lost.size(), 1u) << "message kind " << kind;
    EXPECT_EQ(run.world->result().lost.front().silent_ms, 1001u) << "message kind " << kind;
  }
}

TEST(LostAgents, AnAgentPlayingOnWithoutHeartbeatsIsNeverLost) {
  WorldRun run(1000, 1);
  run.joinAll(100);
  for (int k = 1; k <= 20; ++k) {  // 10 s of intents only, 500 ms apart
    run.answerAll(100 + 500 * k);
    run.world->tick(run.at(100 + 500 * k + 1));
  }
  EXPECT_TRUE(run.world->result().lost.empty());
  EXPECT_EQ(run.state().tick, 20u);
  EXPECT_EQ(run.state().agents.size(), 12u);
}

TEST(LostAgents, ALostAgentHeardAgainPlaysFromTheNextEpisodeNotBefore) {
  WorldRun run(3, 3);
  run.joinAll(100);
  run.answerAll(200, {3, 5});
  run.world->tick(run.at(1200));  // pursuers 3 and 5 lost at tick 0
  ASSERT_EQ(run.world->result().lost.size(), 2u);
  run.heartbeat(3, 1300, 77);  // a restarted process (new nonce) plays pursuer 3
  run.answerAll(1400);
  EXPECT_EQ(run.state().tick, 2u);
  EXPECT_FALSE(run.onGrid(3)) << "put back mid-episode";
  run.answerAll(1500);  // tick 2 → 3 = max_ticks: the episode is over
  run.answerAll(1600);  // the last reports: episode 2 begins
  ASSERT_EQ(run.world->episode(), 2u);
  EXPECT_EQ(run.state().tick, 0u);
  EXPECT_TRUE(run.onGrid(3));
  EXPECT_FALSE(run.onGrid(5));  // still silent: it misses the episode
  EXPECT_TRUE(run.world->duplicatedEvaders().empty());
  for (int k = 0; k < 4; ++k) run.answerAll(1700 + 10 * k);
  ASSERT_EQ(run.world->result().episodes.size(), 2u);
  EXPECT_TRUE(run.world->result().episodes[0].absent.empty());
  EXPECT_EQ(run.world->result().episodes[1].absent, std::vector<std::uint32_t>{5});
  EXPECT_EQ(run.world->result().lost.size(), 2u);  // 5 is not declared again
  EXPECT_EQ(run.world->result().lost[1].agent, 5u);
}

// A process that announces itself under an id while another process plays it: the latter is gone (or a
// duplicate). It is lost at once; the new process plays from the next episode, and it is no duplicate.
TEST(LostAgents, ARestartedProcessReplacesItsPredecessorAtOnce) {
  WorldRun run(3, 2);
  run.joinAll(100);
  run.answerAll(200);
  ASSERT_EQ(run.state().tick, 1u);
  ASSERT_EQ(run.state().task_epoch, 1u);
  run.heartbeat(101, 300, 999, proto::AgentStage::kWaitingForWorld);
  ASSERT_EQ(run.world->result().lost.size(), 1u);
  EXPECT_EQ(run.world->result().lost.front().reason, r::LossReason::kReplaced);
  EXPECT_EQ(run.world->result().lost.front().role, "evader");
  EXPECT_TRUE(run.onGrid(101));  // until the end of this tick
  run.answerAll(400);            // evader 101's intent is not awaited (nor used)
  EXPECT_EQ(run.state().tick, 2u);
  EXPECT_FALSE(run.onGrid(101));
  EXPECT_EQ(run.state().task_epoch, 2u);  // its task is gone: the pursuers re-form over the ones left
  run.heartbeat(101, 500, 999);           // the new process joined
  run.answerAll(600);
  run.answerAll(700);  // episode over, then episode 2
  ASSERT_EQ(run.world->episode(), 2u);
  EXPECT_TRUE(run.onGrid(101));
  EXPECT_TRUE(run.world->duplicatedEvaders().empty());
  const auto& first = run.world->result().episodes.front();
  EXPECT_FALSE(first.capture_times.at(101).has_value());  // a lost evader is not captured
}

TEST(LostAgents, TwoProcessesHeardInTurnUnderOneEvaderIdAreADuplicate) {
  WorldRun run;
  run.joinAll(100);
  run.heartbeat(101, 200, 999);  // another process ...
  run.heartbeat(101, 300);       // ... and the first one again: both live
  EXPECT_EQ(run.world->duplicatedEvaders(), std::vector<std::uint32_t>{101});
}

TEST(LostAgents, EveryEvaderLostEndsTheEpisodeWithNothingCaptured) {
  WorldRun run(1000, 1);
  run.joinAll(100);
  run.answerAll(200, {100, 101});
  run.world->tick(run.at(1200));
  EXPECT_EQ(run.state().phase, proto::Phase::kEpisodeOver);
  run.answerAll(1300);
  ASSERT_EQ(run.world->result().episodes.size(), 1u);
  const auto& e = run.world->result().episodes.front();
  EXPECT_EQ(e.captured, 0u);
  EXPECT_FALSE(e.capture_times.at(100).has_value());
  EXPECT_FALSE(e.capture_times.at(101).has_value());
  EXPECT_DOUBLE_EQ(r::summarize(run.world->result()).mean_capture_time, 1000.0);  // max_ticks each
  EXPECT_TRUE(run.world->finished());
}

TEST(LostAgents, DeliveriesCountEachPursuersLatestCommitOnce) {
  WorldRun run;
  run.joinAll(100);
  run.world->handle(run.commitOf(0, 1, 0, 10, {0, 1, 2}), run.at(200));
  run.world->handle(run.commitOf(1, 1, 0, 12, {0, 1, 2}), run.at(210));
  run.world->handle(run.commitOf(0, 1, 1, 25, {0, 1}), run.at(900));  // pursuer 0 again, after a re-coalition
  run.world->handle(run.commitOf(0, 1, 0, 10, {0, 1, 2}), run.at(950));  // its round-0 commit, late: ignored
  run.world->handle(run.commitOf(2, 7, 0, 99), run.at(960));             // another epoch: ignored
  const auto& e = run.world->result().epochs.front();
  EXPECT_EQ(e.deliveries, 37u);
  EXPECT_EQ(e.rounds, 2u);
  EXPECT_EQ(e.view, (std::vector<std::uint32_t>{0, 1}));
  const auto json = r::toJson(run.world->result());
  EXPECT_EQ(json["epochs"][0]["deliveries"], 37);
  EXPECT_EQ(json["epochs"][0]["rounds"], 2);
}

TEST(LostAgents, GroupsAreThoseFinallyPlayedAndTheFirstOnesAreKept) {
  WorldRun run;
  run.joinAll(100);
  const auto first = [](std::uint32_t id) -> std::int32_t { return id < 4 ? 100 : id < 8 ? 101 : -1; };
  const auto second = [](std::uint32_t id) -> std::int32_t {
    return id == 3 ? -1 : id == 8 ? 100 : id < 4 ? 100 : id < 8 ? 101 : -1;
  };
  run.answerAll(200, {}, first);
  run.answerAll(300, {}, second);
  run.answerAll(400, {9}, first);  // a tick without pursuer 9's intent does not count
  for (const auto& p : run.scenario.pursuers) run.heartbeat(p.id, 10200);
  for (const auto& e : run.scenario.evaders) run.heartbeat(e.id, 10200);
  run.world->tick(run.at(300 + 10000));  // its deadline
  ASSERT_EQ(run.state().tick, 3u);
  const auto& e = run.world->result().epochs.front();
  ASSERT_EQ(e.initial_groups.size(), 2u);
  EXPECT_EQ(e.initial_groups[0].pursuers, (std::vector<std::uint32_t>{0, 1, 2, 3}));
  ASSERT_EQ(e.groups.size(), 2u);
  EXPECT_EQ(e.groups[0].evader, 100u);
  EXPECT_EQ(e.groups[0].pursuers, (std::vector<std::uint32_t>{0, 1, 2, 8}));
  EXPECT_EQ(e.groups[1].pursuers, (std::vector<std::uint32_t>{4, 5, 6, 7}));
}
