// The world's timing: its pacing (WorldOptions::min_tick, `pursuit world --min-tick-ms`: a state goes out
// no sooner than min_tick after the previous one, however fast the intents come), and the map it repeats
// while agents that joined wait for the run to begin (so that their --world-timeout-ms holds).
#include <gtest/gtest.h>

#include "../fixtures/paper_scenario.hpp"

#include "pursuit/dds/memory_bus.hpp"
#include "pursuit/runtime/world_server.hpp"
#include "pursuit/world/scenario_description.hpp"

namespace proto = pursuit::protocol;
namespace d = pursuit::dds;
namespace r = pursuit::runtime;
namespace w = pursuit::world;
using std::chrono::milliseconds;

namespace {

struct Paced {
  const d::Clock::time_point t0 = d::Clock::time_point{} + std::chrono::hours(1);

  Paced() {
    scenario = pursuit::testing::paperScenario();
    d::TopicSet topics;
    topics.add(proto::Topic::kState);
    world_bus = hub.connect(d::TopicSet{});
    observer = hub.connect(topics);
    r::WorldOptions o;
    o.seed = 11;
    o.min_tick = milliseconds(10);
    world = std::make_unique<r::WorldServer>(scenario, o, *world_bus, nullptr);
    world->start(t0);
    for (const auto& p : scenario.pursuers) join(p.id, true);
    for (const auto& e : scenario.evaders) join(e.id, false);
  }
  void join(std::uint32_t id, bool pursuer) {
    proto::AgentStatusMsg m;
    m.agent_id = id;
    m.nonce = 1000 + id;
    m.scenario_digest = w::scenarioDigest(scenario);
    m.seed = 11;
    if (pursuer)
      for (const auto& p : scenario.pursuers)
        if (p.id != id) m.heard.push_back(p.id);
    world->handle(m, t0);
  }
  // Every agent answers the latest state at t0 + `ms`; the ticks of the states published since.
  std::vector<std::uint32_t> answer(int ms) {
    const auto now = t0 + milliseconds(ms);
    for (const auto& a : last.agents) {
      proto::MoveIntentMsg m;
      m.agent_id = a.agent_id;
      m.episode = last.episode;
      m.tick = last.tick;
      world->handle(m, now);
    }
    return published();
  }
  std::vector<std::uint32_t> published() {
    std::vector<std::uint32_t> ticks;
    while (auto m = observer->receive({}))
      if (auto* st = std::get_if<proto::WorldStateMsg>(&m->message)) {
        last = *st;
        ticks.push_back(st->tick);
      }
    return ticks;
  }

  w::Scenario scenario;
  d::MemoryBusHub hub;
  std::unique_ptr<d::Bus> world_bus, observer;
  std::unique_ptr<r::WorldServer> world;
  proto::WorldStateMsg last;
};

}  // namespace

TEST(WorldPacing, AStateGoesOutNoSoonerThanMinTickAfterThePrevious) {
  Paced p;
  ASSERT_EQ(p.published(), std::vector<std::uint32_t>{0});  // published at t0
  EXPECT_TRUE(p.answer(3).empty());                           // tick 1 is applied, held until t0 + 10 ms
  EXPECT_EQ(p.world->currentTick(), 1u);
  EXPECT_EQ(p.world->nextDeadline(), p.t0 + milliseconds(10));
  p.world->tick(p.t0 + milliseconds(9));
  EXPECT_TRUE(p.published().empty());
  p.world->tick(p.t0 + milliseconds(10));
  EXPECT_EQ(p.published(), std::vector<std::uint32_t>{1});
  EXPECT_EQ(p.answer(25), std::vector<std::uint32_t>{2});  // later than min_tick: at once
}

TEST(WorldMap, RepeatedEverySecondOnlyWhileJoinedAgentsWaitForTheRun) {
  const auto t0 = d::Clock::time_point{} + std::chrono::hours(1);
  const w::Scenario scenario = pursuit::testing::paperScenario();
  d::MemoryBusHub hub;
  d::TopicSet topics;
  topics.add(proto::Topic::kMap);
  auto world_bus = hub.connect(d::TopicSet{});
  auto observer = hub.connect(topics);
  r::WorldServer world(scenario, r::WorldOptions{}, *world_bus, nullptr);
  world.start(t0);
  const auto maps = [&] {
    int n = 0;
    while (auto m = observer->receive({})) n += std::holds_alternative<proto::GridMapMsg>(m->message);
    return n;
  };
  EXPECT_EQ(maps(), 1);
  world.tick(t0 + milliseconds(1500));
  EXPECT_EQ(maps(), 0);  // nobody joined: the transient-local history serves late readers
  proto::AgentStatusMsg joined;
  joined.agent_id = 100;
  joined.nonce = 5;
  joined.scenario_digest = w::scenarioDigest(scenario);
  world.handle(joined, t0 + milliseconds(1600));
  world.tick(t0 + milliseconds(1700));
  EXPECT_EQ(maps(), 1);
  world.tick(t0 + milliseconds(2000));
  EXPECT_EQ(maps(), 0);
  world.tick(t0 + milliseconds(2700));
  EXPECT_EQ(maps(), 1);
}
