// The start of a run over a bus with leases (DESIGN §7): the world begins once every agent joined and
// every pursuer hears every other; at the start-up deadline it refuses the run instead, naming who cannot
// reach whom, and tells the agents so.
#include <gtest/gtest.h>

#include <functional>

#include "../fixtures/in_process_run.hpp"
#include "../fixtures/paper_scenario.hpp"
#include "pursuit/world/scenario_description.hpp"

namespace proto = pursuit::protocol;
namespace d = pursuit::dds;
namespace r = pursuit::runtime;
namespace w = pursuit::world;
namespace fx = pursuit::testing;  // the fixtures
using std::chrono::milliseconds;

namespace {

d::TopicSet mapAndState() { return d::TopicSet{}.add(proto::Topic::kMap).add(proto::Topic::kState); }

struct Start : fx::InProcessRun {
  // A world that waits for `observers` observers beside the agents (WorldOptions::observers).
  explicit Start(std::uint32_t observers = 0) : InProcessRun(fx::paperScenario()) {
    connectObserver(mapAndState());
    r::WorldOptions o;
    o.seed = 11;
    o.startup = milliseconds(5000);
    o.observers = observers;
    startWorld(o, d::TopicSet{}, t0);
  }
  // Endpoints reading the map and the state as every agent of the scenario does: the readers the world
  // counts as the agents' before any observer.
  void connectAgentReaders() {
    for (std::size_t k = 0; k < scenario.pursuers.size() + scenario.evaders.size(); ++k)
      buses.push_back(hub.connect(mapAndState()));
  }
  // A heartbeat of agent `id` that joined the run and hears the pursuers `heard`.
  proto::AgentStatusMsg joined(std::uint32_t id, std::vector<std::uint32_t> heard) const {
    proto::AgentStatusMsg m = fx::joinedHeartbeat(scenario, id, 11);
    m.heard = std::move(heard);
    return m;
  }
  std::vector<std::uint32_t> pursuersBut(std::uint32_t self, std::uint32_t missing = fx::kNoAgent) const {
    return fx::pursuersBut(scenario, self, missing);
  }
  // Every agent joined, every pursuer hears every other, except what `edit` changes.
  void announceAll(const std::function<void(proto::AgentStatusMsg&)>& edit = {},
                   milliseconds at = milliseconds(100)) {
    for (const auto& p : scenario.pursuers) send(joined(p.id, pursuersBut(p.id)), edit, at);
    for (const auto& e : scenario.evaders) send(joined(e.id, {}), edit, at);
  }
  void send(proto::AgentStatusMsg m, const std::function<void(proto::AgentStatusMsg&)>& edit,
            milliseconds at) {
    if (edit) edit(m);
    world->handle(m, t0 + at);
  }
  std::optional<proto::Phase> lastPhase() {
    const auto states = observe();
    return states.empty() ? std::nullopt : std::optional(states.back().phase);
  }
};

}  // namespace

TEST(WorldStart, TheMapCarriesTheRunsConfiguration) {
  Start s;
  auto m = s.observer->receive({});
  ASSERT_TRUE(m);
  const auto* map = std::get_if<proto::GridMapMsg>(&*m->message);
  ASSERT_TRUE(map);
  EXPECT_EQ(map->seed, 11u);
  EXPECT_EQ(map->coalition, "yamam");
  EXPECT_EQ(map->scenario_digest, w::scenarioDigest(s.scenario));
  EXPECT_EQ(map->scenario_text, w::scenarioText(s.scenario));
}

TEST(WorldStart, BeginsOnceEveryoneJoinedAndHearsEveryone) {
  Start s;
  s.announceAll();
  EXPECT_EQ(s.world->episode(), 1u);
  EXPECT_EQ(s.lastPhase(), proto::Phase::kRunning);
  EXPECT_TRUE(s.world->refusal().empty());
}

TEST(WorldStart, APursuerThatDoesNotHearAnotherRefusesTheRun) {
  Start s;
  const auto deaf = [&](proto::AgentStatusMsg& m) {
    if (m.agent_id == 3) m.heard = s.pursuersBut(3, 5);
  };
  s.announceAll(deaf);
  s.announceAll(deaf, milliseconds(4500));  // the heartbeats go on until the deadline
  EXPECT_EQ(s.world->episode(), 0u);
  s.world->tick(s.t0 + milliseconds(4999));
  EXPECT_FALSE(s.world->finished());
  s.world->tick(s.t0 + milliseconds(5000));
  EXPECT_TRUE(s.world->finished());
  EXPECT_NE(s.world->refusal().find("pursuer 3 does not hear pursuer(s) 5"), std::string::npos)
      << s.world->refusal();
  EXPECT_EQ(s.lastPhase(), proto::Phase::kRefused);
  EXPECT_TRUE(s.world->result().episodes.empty());
}

TEST(WorldStart, NamesEveryKindOfAbsence) {
  Start s;
  const auto edit = [&](proto::AgentStatusMsg& m) {
    if (m.agent_id == 1) m.agent_id = 7;  // agent 1 never heard (and 7 twice, with two nonces)
    if (m.agent_id == 2) m.stage = proto::AgentStage::kWaitingForWorld;
    if (m.agent_id == 4) m.scenario_digest ^= 1;
    if (m.agent_id == 100) m.stage = proto::AgentStage::kRefused;
  };
  s.announceAll(edit);
  s.announceAll(edit, milliseconds(4500));  // the heartbeats go on until the deadline
  s.world->tick(s.t0 + milliseconds(5000));
  const std::string& why = s.world->refusal();
  for (const char* expected :
       {"pursuer 1: the world hears nothing from it", "pursuer 2: it does not receive the world's map",
        "pursuer 4: it plays a different scenario", "evader 100: it refused to join",
        "pursuer 7: two processes play it"})
    EXPECT_NE(why.find(expected), std::string::npos) << expected << "\n in: " << why;
  EXPECT_EQ(why.find("evader 101"), std::string::npos) << why;
}

TEST(WorldStart, HeartbeatsWithoutANonceOrWithAnUnknownStageAreRefused) {
  Start s;
  s.announceAll([&](proto::AgentStatusMsg& m) {
    if (m.agent_id == 0) m.nonce = 0;
    if (m.agent_id == 101) m.stage = static_cast<proto::AgentStage>(9);
  });
  EXPECT_EQ(s.world->rejectedMessages(), 2u);
  EXPECT_EQ(s.world->episode(), 0u);
}

TEST(WorldStart, AnAgentThatFellSilentBeforeTheStartIsNamed) {
  Start s;
  s.announceAll([&](proto::AgentStatusMsg& m) {
    if (m.agent_id == 0) m.heard = s.pursuersBut(0, 1);  // keeps the run from starting at once
  });
  s.announceAll(
      [&](proto::AgentStatusMsg& m) {  // the same, 4.4 s later, without evader 101
        if (m.agent_id == 0) m.heard = s.pursuersBut(0, 1);
        if (m.agent_id == 101) m.agent_id = 100;
      },
      milliseconds(4500));
  s.world->tick(s.t0 + milliseconds(5000));
  EXPECT_NE(s.world->refusal().find("evader 101: not heard for 4900 ms"), std::string::npos)
      << s.world->refusal();
}

TEST(WorldStart, AStaleHeartbeatDoesNotCountAsPresent) {
  Start s;
  s.announceAll({}, milliseconds(100));
  EXPECT_EQ(s.world->episode(), 1u);  // everyone fresh: the run begins
  Start late;
  for (const auto& p : late.scenario.pursuers)
    late.send(late.joined(p.id, late.pursuersBut(p.id)), {}, milliseconds(100));
  late.send(late.joined(100, {}), {}, milliseconds(100));
  late.send(late.joined(101, {}), {}, milliseconds(1200));  // the others' last word is 1.1 s old by now
  EXPECT_EQ(late.world->episode(), 0u);
}

TEST(WorldStart, WaitsForTheObserversAskedForBesideTheAgents) {
  Start s(2);  // the fixture's observer, and one more
  s.connectAgentReaders();
  s.announceAll();
  EXPECT_EQ(s.world->episode(), 0u) << "every agent is in, but one observer of two is matched";
  s.world->tick(s.t0 + milliseconds(200));
  EXPECT_EQ(s.world->episode(), 0u);
  auto second = s.hub.connect(mapAndState());
  s.world->tick(s.t0 + milliseconds(300));  // observers send nothing: the world looks as time passes
  EXPECT_EQ(s.world->episode(), 1u);
  EXPECT_EQ(s.lastPhase(), proto::Phase::kRunning);
}

TEST(WorldStart, ObserversThatNeverComeRefuseTheRunAndSayHowMany) {
  Start s(2);
  s.connectAgentReaders();
  s.announceAll();
  s.announceAll({}, milliseconds(4500));
  s.world->tick(s.t0 + milliseconds(5000));
  EXPECT_TRUE(s.world->finished());
  const std::string& why = s.world->refusal();
  EXPECT_NE(
      why.find("the observers did not come within 5000 ms: 2 observers awaited (--observers), 1 matched"),
      std::string::npos)
      << why;
  EXPECT_EQ(why.find("not every agent"), std::string::npos) << why;
  EXPECT_EQ(s.lastPhase(), proto::Phase::kRefused);
}

TEST(WorldStart, ReadersOfTheAgentsAreNotObservers) {
  Start s(1);  // the fixture's observer alone, without the agents' readers: 1 reader for 12 agents
  s.announceAll();
  s.world->tick(s.t0 + milliseconds(200));
  EXPECT_EQ(s.world->episode(), 0u);
  s.connectAgentReaders();
  s.world->tick(s.t0 + milliseconds(300));
  EXPECT_EQ(s.world->episode(), 1u);
}
