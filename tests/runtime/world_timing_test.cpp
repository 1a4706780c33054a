// The world's timing: its pacing (WorldOptions::min_tick, `pursuit world --min-tick-ms`: a state goes out
// no sooner than min_tick after the previous one, however fast the intents come), and the map it repeats
// while agents that joined wait for the run to begin (so that their --world-timeout-ms holds).
#include <gtest/gtest.h>

#include "../fixtures/in_process_run.hpp"
#include "../fixtures/paper_scenario.hpp"

namespace proto = pursuit::protocol;
namespace d = pursuit::dds;
namespace r = pursuit::runtime;
namespace fx = pursuit::testing;  // the fixtures
using std::chrono::milliseconds;

namespace {

struct Paced : fx::InProcessRun {
  Paced() : InProcessRun(fx::paperScenario()) {
    connectObserver(d::TopicSet{}.add(proto::Topic::kState));
    r::WorldOptions o;
    o.seed = 11;
    o.min_tick = milliseconds(10);
    startWorld(o, d::TopicSet{}, t0);
    for (const auto& p : scenario.pursuers) world->handle(fx::joinedHeartbeat(scenario, p.id, 11), t0);
    for (const auto& e : scenario.evaders) world->handle(fx::joinedHeartbeat(scenario, e.id, 11), t0);
  }
  // Every agent answers the latest state at t0 + `ms`; the ticks of the states published since.
  std::vector<std::uint32_t> answer(int ms) {
    InProcessRun::answer(last, t0 + milliseconds(ms));
    return published();
  }
  std::vector<std::uint32_t> published() {
    std::vector<std::uint32_t> ticks;
    for (const auto& st : observe()) ticks.push_back(st.tick);
    return ticks;
  }
};

}  // namespace

TEST(WorldPacing, AStateGoesOutNoSoonerThanMinTickAfterThePrevious) {
  Paced p;
  ASSERT_EQ(p.published(), std::vector<std::uint32_t>{0});  // published at t0
  EXPECT_TRUE(p.answer(3).empty());                         // tick 1 is applied, held until t0 + 10 ms
  EXPECT_EQ(p.world->currentTick(), 1u);
  EXPECT_EQ(p.world->nextDeadline(), p.t0 + milliseconds(10));
  p.world->tick(p.t0 + milliseconds(9));
  EXPECT_TRUE(p.published().empty());
  p.world->tick(p.t0 + milliseconds(10));
  EXPECT_EQ(p.published(), std::vector<std::uint32_t>{1});
  EXPECT_EQ(p.answer(25), std::vector<std::uint32_t>{2});  // later than min_tick: at once
}

TEST(WorldMap, RepeatedEverySecondOnlyWhileJoinedAgentsWaitForTheRun) {
  fx::InProcessRun run(fx::paperScenario());
  const auto t0 = run.t0;
  run.connectObserver(d::TopicSet{}.add(proto::Topic::kMap));
  r::WorldServer& world = run.startWorld(r::WorldOptions{}, d::TopicSet{}, t0);
  const auto maps = [&] {
    int n = 0;
    while (auto m = run.observer->receive({})) n += std::holds_alternative<proto::GridMapMsg>(*m->message);
    return n;
  };
  EXPECT_EQ(maps(), 1);
  world.tick(t0 + milliseconds(1500));
  EXPECT_EQ(maps(), 0);  // nobody joined: the transient-local history serves late readers
  proto::AgentStatusMsg joined = fx::joinedHeartbeat(run.scenario, 100, 0);
  joined.nonce = 5;
  world.handle(joined, t0 + milliseconds(1600));
  world.tick(t0 + milliseconds(1700));
  EXPECT_EQ(maps(), 1);
  world.tick(t0 + milliseconds(2000));
  EXPECT_EQ(maps(), 0);
  world.tick(t0 + milliseconds(2700));
  EXPECT_EQ(maps(), 1);
}
