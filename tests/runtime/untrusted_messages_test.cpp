// Nothing on the wire is trusted (issue: DDS processes, item 9): the world and the agents refuse bad
// intents and coalition messages, log them, and play on exactly as if they had never been sent.
#include <gtest/gtest.h>

#include <functional>

#include "pursuit/cli/simulation.hpp"
#include "pursuit/dds/memory_bus.hpp"
#include "pursuit/runtime/agent_node.hpp"
#include "pursuit/runtime/world_server.hpp"

namespace d = pursuit::dds;
namespace r = pursuit::runtime;
namespace w = pursuit::world;

namespace {

w::Scenario paper() {
  auto s = w::loadScenarioFile(std::string(PURSUIT_SOURCE_DIR) + "/scenarios/paper.yaml");
  EXPECT_TRUE(s.ok());
  w::Scenario out = std::move(s).value();
  out.planner.kind = "shortest";
  return out;
}

// The world and every agent over one in-memory hub, plus an attacker endpoint that may publish anything.
// `attack` runs before each message reaches the world's or the agents' side.
struct Harness {
  explicit Harness(const w::Scenario& s) : scenario(s), distances(scenario.grid) {
    d::TopicSet agent_topics, world_topics;
    for (d::Topic t : {d::Topic::kMap, d::Topic::kState, d::Topic::kAdvert, d::Topic::kProposal, d::Topic::kCommit})
      agent_topics.add(t);
    world_topics.add(d::Topic::kIntent).add(d::Topic::kCommit);
    r::AgentNodeOptions o;
    o.heartbeats = false;
    o.shared = &distances;
    o.seed = s.seed;
    for (const auto& p : s.pursuers) add(p.id, agent_topics, o);
    for (const auto& e : s.evaders) add(e.id, agent_topics, o);
    r::WorldOptions wo;
    wo.episodes = 1;
    wo.seed = s.seed;
    wo.use_leases = false;
    world_bus = hub.connect(world_topics);
    attacker = hub.connect({});
    world = std::make_unique<r::WorldServer>(scenario, wo, *world_bus, nullptr);
    world->start({});
  }
  void add(std::uint32_t id, d::TopicSet t, const r::AgentNodeOptions& o) {
    buses.push_back(hub.connect(t));
    nodes.push_back(std::make_unique<r::AgentNode>(scenario, id, o, *buses.back()));
  }
  void play(const std::function<void(const d::Message&, d::Bus&)>& attack) {
    for (int guard = 0; guard < 1000000 && !world->finished(); ++guard) {
      bool progress = false;
      for (std::size_t k = 0; k < nodes.size(); ++k)
        while (auto m = buses[k]->receive({})) {
          if (attack) attack(*m, *attacker);
          nodes[k]->handle(*m, {});
          progress = true;
        }
      while (auto m = world_bus->receive({})) {
        if (attack) attack(*m, *attacker);
        world->handle(*m, {});
        progress = true;
      }
      if (!progress) break;
    }
  }
  std::uint64_t agentRejections() const {
    std::uint64_t n = 0;
    for (const auto& node : nodes) n += node->rejectedMessages();
    return n;
  }

  w::Scenario scenario;
  w::GeodesicDistances distances;
  d::MemoryBusHub hub;
  std::vector<std::unique_ptr<d::Bus>> buses;
  std::vector<std::unique_ptr<r::AgentNode>> nodes;
  std::unique_ptr<d::Bus> world_bus, attacker;
  std::unique_ptr<r::WorldServer> world;
};

std::uint64_t cleanDigest(const w::Scenario& s) {
  Harness clean(s);
  clean.play(nullptr);
  EXPECT_TRUE(clean.world->finished());
  EXPECT_EQ(clean.world->rejectedMessages(), 0u);
  EXPECT_EQ(clean.agentRejections(), 0u);
  return clean.world->result().episodes.at(0).digest;
}

}  // namespace

TEST(UntrustedMessages, BadIntentsAreRefusedAndChangeNothing) {
  const w::Scenario s = paper();
  const std::uint64_t expected = cleanDigest(s);
  Harness run(s);
  int sent = 0;
  run.play([&](const d::Message& m, d::Bus& attacker) {
    const auto* state = std::get_if<d::WorldStateMsg>(&m);
    if (!state || state->tick == 0 || state->tick % 7 || sent >= 40) return;
    ++sent;
    // Each kind once per attacked tick: unknown agent, a past tick, a future tick, a move that is not one,
    // an evader claiming a role; they arrive before the honest intents.
    attacker.publish(d::MoveIntentMsg{999, state->episode, state->tick, 1, -1, false, 0, 0});
    attacker.publish(d::MoveIntentMsg{3, state->episode, state->tick - 1 > 0 ? state->tick - 2 : 0, 1, -1, false, 0, 0});
    attacker.publish(d::MoveIntentMsg{3, state->episode, state->tick + 5, 1, -1, false, 0, 0});
    attacker.publish(d::MoveIntentMsg{100, state->episode, state->tick, 9, -1, false, 0, 0});
    attacker.publish(d::MoveIntentMsg{101, state->episode, state->tick, 0, 7, true, 0.5, 0});
  });
  ASSERT_TRUE(run.world->finished());
  EXPECT_GT(sent, 5);
  EXPECT_GE(run.world->rejectedMessages(), static_cast<std::uint64_t>(4 * sent));
  EXPECT_EQ(run.world->result().episodes.at(0).digest, expected);
}

TEST(UntrustedMessages, ForgedCoalitionMessagesAreRefusedAndChangeNothing) {
  const w::Scenario s = paper();
  const std::uint64_t expected = cleanDigest(s);
  Harness run(s);
  bool attacked = false;
  run.play([&](const d::Message& m, d::Bus& attacker) {
    const auto* advert = std::get_if<d::SkillAdvertMsg>(&m);
    if (!advert || attacked) return;
    attacked = true;
    // Pursuer 9 "claims" to be next to every evader with a perfect record; an evader and an unknown id
    // take part in the protocol; a commit no view supports.
    d::SkillAdvertMsg lie = *advert;
    lie.agent_id = 9;
    lie.tasks_achieved = lie.tasks_affected = 50;
    lie.omega = 1.0;
    for (auto& dist : lie.distances) dist.distance = 0.0;
    attacker.publish(lie);
    d::SkillAdvertMsg from_evader = *advert;
    from_evader.agent_id = 100;
    attacker.publish(from_evader);
    d::SkillAdvertMsg unknown = *advert;
    unknown.agent_id = 4242;
    attacker.publish(unknown);
    attacker.publish(d::RoleCommitMsg{advert->epoch, 0, 5, 1, 2, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9}, 0.9});
  });
  ASSERT_TRUE(attacked);
  ASSERT_TRUE(run.world->finished());
  EXPECT_GE(run.agentRejections(), 3u);
  EXPECT_EQ(run.world->result().episodes.at(0).digest, expected);
}
