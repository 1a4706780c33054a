// Nothing on the wire is trusted (issue: DDS processes, item 9): the world and the agents refuse bad
// intents and coalition messages, log them, and play on exactly as if they had never been sent.
#include <gtest/gtest.h>

#include <functional>

#include "../fixtures/in_process_run.hpp"
#include "../fixtures/paper_scenario.hpp"

namespace proto = pursuit::protocol;
namespace d = pursuit::dds;
namespace r = pursuit::runtime;
namespace w = pursuit::world;

namespace {

w::Scenario paper() { return pursuit::testing::paperScenario("shortest"); }

// The world and every agent over one in-memory hub, plus an attacker endpoint that may publish anything.
// `attack` runs before each message reaches the world's or the agents' side.
struct Harness : pursuit::testing::InProcessRun {
  explicit Harness(const w::Scenario& s) : InProcessRun(s), distances(scenario.grid) {
    d::TopicSet agent_topics, world_topics;
    for (proto::Topic t : {proto::Topic::kMap, proto::Topic::kState, proto::Topic::kAdvert,
                           proto::Topic::kProposal, proto::Topic::kCommit})
      agent_topics.add(t);
    world_topics.add(proto::Topic::kIntent).add(proto::Topic::kCommit).add(proto::Topic::kMap);
    r::AgentNodeOptions o;
    o.heartbeats = false;
    o.shared = &distances;
    o.seed = s.seed;
    for (const auto& p : s.pursuers) addAgent(p.id, agent_topics, o);
    for (const auto& e : s.evaders) addAgent(e.id, agent_topics, o);
    r::WorldOptions wo;
    wo.episodes = 1;
    wo.seed = s.seed;
    wo.use_leases = false;
    attacker = hub.connectUnchecked({});  // writes what the IDL forbids, as a stranger can
    startWorld(wo, world_topics, {});
  }
  void play(const std::function<void(const proto::Message&, d::Bus&)>& attack) {
    pursuit::testing::PumpOptions how;
    how.pass = [&](const proto::Message& m) {
      if (attack) attack(m, *attacker);
      return true;
    };
    how.done = [&] { return world->finished(); };
    pump({}, how);
  }
  std::uint64_t agentRejections() const {
    std::uint64_t n = 0;
    for (const auto& node : nodes) n += node->rejectedMessages();
    return n;
  }
  // Refusals of every agent for `reason`.
  std::uint64_t agentRejections(const std::string& reason) const {
    std::uint64_t n = 0;
    for (const auto& node : nodes)
      if (auto it = node->refusals().byReason().find(reason); it != node->refusals().byReason().end())
        n += it->second;
    return n;
  }

  w::GeodesicDistances distances;
  std::unique_ptr<d::Bus> attacker;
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
  run.play([&](const proto::Message& m, d::Bus& attacker) {
    const auto* state = std::get_if<proto::WorldStateMsg>(&m);
    if (!state || state->tick == 0 || state->tick % 7 || sent >= 40) return;
    ++sent;
    // Each kind once per attacked tick: unknown agent, a past tick, a future tick, a move that is not one,
    // an evader claiming a role; they arrive before the honest intents.
    (void)attacker.publish(proto::MoveIntentMsg{999, state->episode, state->tick, 1, -1, false, 0, 0});
    (void)attacker.publish(proto::MoveIntentMsg{3, state->episode, state->tick - 1 > 0 ? state->tick - 2 : 0,
                                                1, -1, false, 0, 0});
    (void)attacker.publish(proto::MoveIntentMsg{3, state->episode, state->tick + 5, 1, -1, false, 0, 0});
    (void)attacker.publish(proto::MoveIntentMsg{100, state->episode, state->tick, 9, -1, false, 0, 0});
    (void)attacker.publish(proto::MoveIntentMsg{101, state->episode, state->tick, 0, 7, true, 0.5, 0});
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
  run.play([&](const proto::Message& m, d::Bus& attacker) {
    const auto* advert = std::get_if<proto::SkillAdvertMsg>(&m);
    if (!advert || attacked) return;
    attacked = true;
    // Pursuer 9 "claims" to be next to every evader with a perfect record; an evader and an unknown id
    // take part in the protocol; a commit no view supports.
    proto::SkillAdvertMsg lie = *advert;
    lie.agent_id = 9;
    lie.tasks_achieved = lie.tasks_affected = 50;
    lie.omega = 1.0;
    for (auto& dist : lie.distances) dist.distance = 0.0;
    (void)attacker.publish(lie);
    proto::SkillAdvertMsg from_evader = *advert;
    from_evader.agent_id = 100;
    (void)attacker.publish(from_evader);
    proto::SkillAdvertMsg unknown = *advert;
    unknown.agent_id = 4242;
    (void)attacker.publish(unknown);
    (void)attacker.publish(
        proto::RoleCommitMsg{advert->epoch, 0, 5, 1, 2, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9}, 0.9});
  });
  ASSERT_TRUE(attacked);
  ASSERT_TRUE(run.world->finished());
  EXPECT_GE(run.agentRejections(), 3u);
  EXPECT_EQ(run.world->result().episodes.at(0).digest, expected);
}

namespace {

// Plays the run, calling `attack` once for each fifth tick's state (the first 20 of them), however many
// readers see that state; returns how many ticks were attacked.
int attackEveryFifthTick(Harness& run,
                         const std::function<void(const proto::WorldStateMsg*, d::Bus&)>& attack) {
  int attacked = 0;
  std::uint32_t last = 0;
  run.play([&](const proto::Message& m, d::Bus& attacker) {
    const auto* state = std::get_if<proto::WorldStateMsg>(&m);
    if (!state || state->tick == 0 || state->tick % 5 || state->tick == last || attacked >= 20) return;
    last = state->tick;
    ++attacked;
    attack(state, attacker);
  });
  return attacked;
}

}  // namespace

// World samples from a participant that is not the run's world (DESIGN §7, issue: hostile input): a forged
// state that moves every pursuer, a forged "run over", and a second world's map and state. Every agent
// refuses them; the world reports the second world; the run plays as if they had never been sent.
TEST(UntrustedMessages, WorldSamplesFromAStrangerAreRefusedAndChangeNothing) {
  const w::Scenario s = paper();
  const std::uint64_t expected = cleanDigest(s);
  Harness run(s);
  const int attacked = attackEveryFifthTick(run, [&](const proto::WorldStateMsg* state, d::Bus& attacker) {
    proto::WorldStateMsg forged = *state;
    forged.tick += 1;
    for (auto& a : forged.agents) a.x = static_cast<std::int16_t>(a.x > 0 ? a.x - 1 : a.x + 1);
    (void)attacker.publish(forged);
    proto::WorldStateMsg over = *state;
    over.phase = proto::Phase::kRunOver;
    (void)attacker.publish(over);
    proto::GridMapMsg second;
    second.width = static_cast<std::uint16_t>(run.scenario.grid.width());
    second.height = static_cast<std::uint16_t>(run.scenario.grid.height());
    second.cells = run.scenario.grid.cells();
    second.scenario = run.scenario.name;
    second.coalition = "yamam";
    second.planner = "shortest";
    second.run_id = 77;
    (void)attacker.publish(second);
  });
  ASSERT_TRUE(run.world->finished());
  EXPECT_GE(attacked, 10);
  // Every agent refused every attack (the last one may still be queued when the run ends).
  const auto agents = run.nodes.size();
  const auto forged = run.agentRejections("a world state from a participant that is not the run's world");
  EXPECT_GE(forged, 2 * agents * (attacked - 1));
  EXPECT_LE(forged, 2 * agents * attacked);
  const auto maps = run.agentRejections("the map of a second world on the domain");
  EXPECT_GE(maps, agents * (attacked - 1));
  EXPECT_LE(maps, agents * attacked);
  ASSERT_EQ(run.world->result().other_worlds.size(), 1u);  // reported once, counted every time
  EXPECT_EQ(run.world->result().other_worlds[0].run_id, 77u);
  EXPECT_GE(run.world->result().refused.world.at("the map of another world on the domain"),
            static_cast<std::uint64_t>(attacked - 1));
  EXPECT_EQ(run.world->result().episodes.at(0).digest, expected);
  for (const auto& node : run.nodes) EXPECT_FALSE(node->failed()) << node->failure();
}

// Samples the IDL does not allow are refused where they are read, not converted: an unknown phase is not
// "run over", a sequence over its bound is not cut, `played` is 0 or 1. The agents count them in their
// intents, and the world's results carry the counts.
TEST(UntrustedMessages, MalformedSamplesAreRefusedNotConverted) {
  const w::Scenario s = paper();
  const std::uint64_t expected = cleanDigest(s);
  Harness run(s);
  const int attacked = attackEveryFifthTick(run, [&](const proto::WorldStateMsg* state, d::Bus& attacker) {
    proto::WorldStateMsg bad = *state;
    bad.phase = static_cast<proto::Phase>(7);
    (void)attacker.publish(bad);
    bad = *state;
    bad.captured.assign(proto::bounds::kAgentIds + 1, 100);
    (void)attacker.publish(bad);
    (void)attacker.publish(proto::MoveIntentMsg{3, state->episode, state->tick, 1, -1, 7, 0.5, 0});
  });
  ASSERT_TRUE(run.world->finished());
  EXPECT_GE(attacked, 10);
  const auto states = run.agentRejections("a malformed pursuit/world/state sample");
  EXPECT_GE(states, 2 * run.nodes.size() * (attacked - 1));
  EXPECT_LE(states, 2 * run.nodes.size() * attacked);
  EXPECT_GE(run.world->result().refused.world.at("a malformed pursuit/agent/intent sample"),
            static_cast<std::uint64_t>(attacked - 1));
  std::uint64_t reported = 0;  // by the agents' intents, as the results record them
  for (const auto& [agent, n] : run.world->result().refused.agents) reported += n;
  EXPECT_GT(reported, 0u);
  EXPECT_EQ(run.world->result().episodes.at(0).digest, expected);
}
