// The view's model of a run: positions exactly as received, captures and losses told apart, the epoch's
// agreement as results.json counts it, the plots' points once each, a new run forgetting the old one, and
// the frames and /state.json that carry it.
#include "pursuit/view/run_model.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "pursuit/view/frames.hpp"

namespace pursuit::view {
namespace {

namespace proto = pursuit::protocol;
using nlohmann::json;

proto::GridMapMsg mapOf(std::uint64_t run_id) {
  proto::GridMapMsg m;
  m.width = 4;
  m.height = 3;
  m.cells = {0, 0, 1, 1, 0, 0, 0, 0, 1, 0, 0, 0};
  m.scenario = "tiny";
  m.run_id = run_id;
  m.seed = 18446744073709551615ull;
  m.coalition = "yamam";
  m.planner = "shortest";
  m.scenario_digest = 0xabc;
  return m;
}

proto::WorldStateMsg stateOf(std::uint32_t episode, std::uint32_t tick,
                             std::vector<proto::AgentPoseMsg> agents) {
  proto::WorldStateMsg s;
  s.episode = episode;
  s.tick = tick;
  s.task_epoch = 1;
  s.agents = std::move(agents);
  return s;
}

const proto::AgentPoseMsg kPursuer1{1, 0, 0, 0, 9}, kPursuer2{2, 0, 1, 1, -1}, kEvader9{9, 1, 3, 2, -1};

TEST(RunModel, WaitsThenDrawsTheStateExactlyAsReceived) {
  RunModel m(SourceKind::kDds, "domain 4");
  EXPECT_EQ(m.status(), RunStatus::kWaiting);
  EXPECT_EQ(m.statusText(), "waiting for a world on domain 4");
  m.onMap(mapOf(1));
  m.onState(stateOf(1, 0, {kPursuer1, kPursuer2, kEvader9}), Clock::now());
  ASSERT_TRUE(m.state());
  EXPECT_EQ(m.status(), RunStatus::kRunning);
  ASSERT_EQ(m.state()->agents.size(), 3u);
  EXPECT_EQ(m.state()->agents[0].group, 9);
  EXPECT_EQ(m.state()->agents[2].x, 3);
  const json j = json::parse(stateJson(m));
  EXPECT_EQ(j["tick"], 0);
  EXPECT_EQ(j["agents"][2], (json{{"id", 9}, {"role", 1}, {"x", 3}, {"y", 2}, {"group", -1}}));
}

TEST(RunModel, AnEvaderTheStateReportsCapturedIsACaptureAndAPursuerGoneIsALoss) {
  RunModel m(SourceKind::kDds, "domain 0");
  m.onMap(mapOf(1));
  m.onState(stateOf(1, 4, {kPursuer1, kPursuer2, kEvader9}), Clock::now());
  auto next = stateOf(1, 5, {kPursuer1});
  next.captured = {9};
  m.onState(next, Clock::now());
  ASSERT_EQ(m.captures().size(), 1u);
  EXPECT_EQ(m.captures()[0].evader, 9u);
  EXPECT_EQ(m.captures()[0].x, 3);  // where it was last
  ASSERT_EQ(m.losses().size(), 1u);
  EXPECT_EQ(m.losses()[0].agent, 2u);
  EXPECT_EQ(m.losses()[0].tick, 5u);
}

TEST(RunModel, AnEpisodeThatEndsGivesItsCaptureTimeOnceAndANewEpisodeClearsTheEpisodesPicture) {
  RunModel m(SourceKind::kDds, "domain 0");
  m.onMap(mapOf(1));
  m.onState(stateOf(1, 6, {kPursuer1, kEvader9}), Clock::now());
  auto over = stateOf(1, 7, {kPursuer1});
  over.captured = {9};
  over.phase = proto::Phase::kEpisodeOver;
  m.onState(over, Clock::now());
  ASSERT_TRUE(m.captureTime());
  EXPECT_EQ(*m.captureTime(), (std::pair<std::uint32_t, std::uint32_t>{1, 7}));
  m.onState(over, Clock::now());  // the same state again (a re-sent sample)
  EXPECT_EQ(m.series().capture_times.size(), 1u);
  m.onState(stateOf(2, 0, {kPursuer1, kEvader9}), Clock::now());
  EXPECT_TRUE(m.captures().empty());
  EXPECT_EQ(m.trails().at(1).size(), 1u);
}

TEST(RunModel, TheMeanOmegaAStateCarriesIsThePointOfTheTickBeforeAndEachPursuersOmegaItsAdverts) {
  RunModel m(SourceKind::kDds, "domain 0");
  m.onMap(mapOf(1));
  m.onState(stateOf(1, 3, {kPursuer1, kPursuer2, kEvader9}), Clock::now());
  auto next = stateOf(1, 4, {kPursuer1, kPursuer2, kEvader9});
  next.omega = 0.4;  // the intents of tick 3, as the trace line of tick 3 has it
  m.onState(next, Clock::now());
  ASSERT_TRUE(m.omegaPoint());
  EXPECT_EQ(m.omegaPoint()->first, 3u);
  EXPECT_DOUBLE_EQ(m.omegaPoint()->second, 0.4);
  m.onState(next, Clock::now());           // the same state again: no second point for tick 3
  ASSERT_EQ(m.series().omega.size(), 2u);  // ticks 2 (the first state's) and 3
  EXPECT_EQ(m.series().omega.back(), (std::pair<std::uint32_t, double>{3, 0.4}));
  proto::SkillAdvertMsg advert;
  advert.epoch = 1;
  advert.agent_id = 2;
  advert.omega = 0.6;
  m.onAdvert(advert, Clock::now());
  EXPECT_DOUBLE_EQ(m.omegaOf().at(2), 0.6);
  advert.epoch = 0;  // an advert of an older epoch (a late sample) does not overwrite it
  advert.omega = 0.2;
  m.onAdvert(advert, Clock::now());
  EXPECT_DOUBLE_EQ(m.omegaOf().at(2), 0.6);
}

TEST(RunModel, TheEpochIsDecidedWhenEveryMemberOfTheTopRoundsViewCommitted) {
  RunModel m(SourceKind::kDds, "domain 0");
  m.onMap(mapOf(1));
  const auto t0 = Clock::now();
  proto::SkillAdvertMsg advert;
  advert.epoch = 1;
  m.onAdvert(advert, t0);
  m.onState(stateOf(1, 0, {kPursuer1, kPursuer2, kEvader9}), t0 + std::chrono::milliseconds(5));
  proto::RoleCommitMsg c1, c2;
  c1.epoch = c2.epoch = 1;
  c1.agent_id = 1, c2.agent_id = 2;
  c1.view = c2.view = {1, 2};
  c1.round = c2.round = 1;
  c1.tsd = c2.tsd = 0.75;
  c1.deliveries = 3, c2.deliveries = 4;
  m.onCommit(c1, t0 + std::chrono::milliseconds(10));
  EXPECT_FALSE(m.epoch().decided);
  m.onCommit(c2, t0 + std::chrono::milliseconds(30));
  const EpochView e = m.epoch();
  EXPECT_TRUE(e.decided);
  EXPECT_EQ(e.rounds, 2u);
  EXPECT_EQ(e.deliveries, 7u);
  EXPECT_DOUBLE_EQ(e.tsd, 0.75);
  ASSERT_TRUE(e.latency_ms);
  EXPECT_NEAR(*e.latency_ms, 30.0, 1e-6);  // from the first advert, not the state
}

TEST(RunModel, ARefusedRunAndARunOverSayWhatHappened) {
  RunModel m(SourceKind::kDds, "domain 0");
  m.onMap(mapOf(1));
  auto refused = stateOf(0, 0, {});
  refused.phase = proto::Phase::kRefused;
  m.onState(refused, Clock::now());
  EXPECT_EQ(m.status(), RunStatus::kRefused);
  EXPECT_NE(m.statusText().find("refused: the world would not start the run"), std::string::npos);
  auto over = stateOf(1, 9, {kPursuer1});
  over.phase = proto::Phase::kRunOver;
  m.onState(over, Clock::now());
  EXPECT_EQ(m.statusText(), "run over");
  EXPECT_EQ(json::parse(statusFrame(m))["status"], "over");
}

TEST(RunModel, AMapOfAnotherRunForgetsTheOldRun) {
  RunModel m(SourceKind::kDds, "domain 0");
  m.onMap(mapOf(1));
  m.onState(stateOf(1, 0, {kPursuer1}), Clock::now());
  m.onMap(mapOf(2));
  EXPECT_FALSE(m.state());
  EXPECT_EQ(m.run()->run_id, 2u);
}

TEST(Frames, TheRunFrameCarriesTheObstaclesAsRunLengthsAndUint64AsText) {
  RunModel m(SourceKind::kDds, "domain 0");
  m.onMap(mapOf(1));
  const json j = json::parse(runFrame(m));
  EXPECT_EQ(j["type"], "run");
  EXPECT_EQ(j["obstacles"], (json{2, 2, 4, 1, 3}));  // 0 0 1 1 0 0 0 0 1 0 0 0
  EXPECT_EQ(j["seed"], "18446744073709551615");
  EXPECT_EQ(j["scenario_digest"], "0000000000000abc");
}

TEST(Frames, AStateFrameCarriesThePointsOfTheStatesItStandsForAndNoneWhenItOnlyUpdatesThePanel) {
  RunModel m(SourceKind::kReplay, "run x");
  m.onMap(mapOf(1));
  m.onReplayedTick(stateOf(1, 0, {kPursuer1}), 0.3);
  PlotPoints points;
  points.add(m);
  m.onReplayedTick(stateOf(1, 1, {kPursuer1}), 0.5);
  points.add(m);  // two states, one frame: both points
  EXPECT_EQ(json::parse(stateFrame(m, points))["omega_points"], (json{{0, 0.3}, {1, 0.5}}));
  EXPECT_EQ(json::parse(stateFrame(m))["omega_points"], json::array());
  EXPECT_EQ(json::parse(stateFrame(m))["trails"], (json{{1, {{0, 0}}}}));
  const json snap = json::parse(snapshotFrame(m, true));
  EXPECT_EQ(snap["type"], "snapshot");
  EXPECT_EQ(snap["controls"], true);
  EXPECT_EQ(snap["series"]["omega"], (json{{0, 0.3}, {1, 0.5}}));
  EXPECT_GT(snap["paper"]["agr"].get<double>(), snap["paper"]["yamam"].get<double>());
}

}  // namespace
}  // namespace pursuit::view
