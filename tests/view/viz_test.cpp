// The channel feed (ChannelFeed): the sample's CDR on its topic's channel every time; after a map and a
// state the grid (its cell codes), the scene (agents coloured by group, capture slots, obstacles) and the
// metrics, each with the fields its JSON Schema requires; the grid and the scene at most one per period but
// always at the run's end; each event told once; and what one state costs.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "pursuit/view/cdr.hpp"
#include "pursuit/view/channels.hpp"

namespace pursuit::view {
namespace {

namespace proto = pursuit::protocol;
using nlohmann::json;

constexpr std::uint64_t kT0 = 1'700'000'000'123'456'789ull;
constexpr std::uint64_t kMs = 1'000'000;

proto::GridMapMsg tinyMap() {
  proto::GridMapMsg m;
  m.width = 4;
  m.height = 3;
  m.cells = {0, 0, 1, 1, 0, 0, 0, 0, 1, 0, 0, 0};
  m.scenario = "tiny";
  m.coalition = "yamam";
  return m;
}

proto::WorldStateMsg stateOf(std::uint32_t tick, std::vector<proto::AgentPoseMsg> agents) {
  proto::WorldStateMsg s;
  s.episode = 1;
  s.tick = tick;
  s.task_epoch = 1;
  s.omega = 0.25;
  s.agents = std::move(agents);
  return s;
}

const proto::AgentPoseMsg kPursuer1{1, 0, 0, 0, 9}, kPursuer2{2, 0, 1, 1, -1}, kEvader9{9, 1, 3, 2, -1};

std::vector<std::uint8_t> fromBase64(const std::string& text) {
  const std::string digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<std::uint8_t> out;
  unsigned bits = 0, count = 0;
  for (char c : text) {
    if (c == '=') break;
    bits = (bits << 6) | static_cast<unsigned>(digits.find(c));
    if ((count += 6) >= 8) out.push_back(static_cast<std::uint8_t>(bits >> (count -= 8)));
  }
  return out;
}

// Feeds the model and the feed together, as ViewFaces does, and keeps the messages of the last call.
struct Feeder {
  RunModel model{SourceKind::kDds, "domain 0"};
  ChannelFeed feed;
  std::vector<ChannelMessage> out;

  void take(const proto::Message& sample, std::uint64_t ns) {
    if (const auto* map = std::get_if<proto::GridMapMsg>(&sample)) model.onMap(*map);
    if (const auto* state = std::get_if<proto::WorldStateMsg>(&sample)) model.onState(*state, Clock::now());
    if (const auto* commit = std::get_if<proto::RoleCommitMsg>(&sample))
      model.onCommit(*commit, Clock::now());
    out.clear();
    feed.take(model, sample, ns, out);
  }
  std::vector<json> on(Derived derived) const {
    std::vector<json> list;
    for (const auto& m : out)
      if (m.channel == channelOf(derived)) list.push_back(json::parse(m.data));
    return list;
  }
};

// Every property its schema's top level requires is there.
void expectRequired(Derived derived, const json& message) {
  const json schema = json::parse(findChannel(channelOf(derived))->schema);
  for (const auto& key : schema["required"]) EXPECT_TRUE(message.contains(key)) << key << " in " << message;
}

TEST(ChannelFeed, TheSampleGoesOnItsTopicsChannelAsCdrEveryTime) {
  Feeder f;
  f.take(tinyMap(), kT0);
  ASSERT_FALSE(f.out.empty());
  EXPECT_EQ(f.out[0].channel, channelOf(proto::Topic::kMap));
  EXPECT_EQ(f.out[0].log_time_ns, kT0);
  const auto back = decodeCdr(proto::Topic::kMap, f.out[0].data);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(std::get<proto::GridMapMsg>(back.value()).cells, tinyMap().cells);
  f.take(proto::MoveIntentMsg{}, kT0 + 1);
  ASSERT_EQ(f.out.size(), 1u);
  EXPECT_EQ(f.out[0].channel, channelOf(proto::Topic::kIntent));
}

// A map of more runs of obstacles than the scene draws: no cubes, said once on /viz/events (the world
// repeats its map), and the grid still has every cell.
TEST(ChannelFeed, ABigMapIsLeftOutOfTheSceneOnceToldAndWholeInTheGrid) {
  proto::GridMapMsg big = tinyMap();
  big.width = big.height = 1024;
  big.cells.assign(1024 * 1024, 0);
  for (std::size_t i = 0; i < big.cells.size(); i += 3) big.cells[i] = 1;  // 349526 single-cell runs
  big.cells[0] = 0;  // (0, 0) is free: a pursuer stands there
  Feeder f;
  f.take(big, kT0);
  auto scene = f.on(Derived::kScene);
  ASSERT_EQ(scene.size(), 1u);
  EXPECT_EQ(scene[0]["entities"][0]["id"], "obstacles");
  EXPECT_TRUE(scene[0]["entities"][0]["cubes"].empty());
  const auto events = f.on(Derived::kEvents);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_NE(events[0]["message"].get<std::string>().find("more than the scene draws"), std::string::npos)
      << events[0];
  f.take(big, kT0 + kMs);  // the same run's map again: not told twice
  EXPECT_TRUE(f.on(Derived::kEvents).empty());
  f.take(stateOf(0, {kPursuer1}), kT0 + 2 * kMs);
  const auto grids = f.on(Derived::kGrid);
  ASSERT_EQ(grids.size(), 1u);
  const auto cells = fromBase64(grids[0]["data"]);
  ASSERT_EQ(cells.size(), 1024u * 1024u);
  EXPECT_EQ(cells[0], 3);  // the pursuer
  EXPECT_EQ(cells[3], 1);
  EXPECT_EQ(cells[4], 0);
}

TEST(ChannelFeed, AStateAfterAMapGivesTheGridTheSceneAndTheMetrics) {
  Feeder f;
  f.take(tinyMap(), kT0);
  const auto obstacles = f.on(Derived::kScene);
  ASSERT_EQ(obstacles.size(), 1u);
  EXPECT_EQ(obstacles[0]["deletions"][0]["type"], 1);  // a new map clears the scene
  EXPECT_EQ(obstacles[0]["entities"][0]["id"], "obstacles");
  EXPECT_EQ(obstacles[0]["entities"][0]["cubes"].size(), 2u);  // the run (2,0)-(3,0), and (0,2)
  EXPECT_TRUE(f.on(Derived::kGrid).empty());

  f.take(stateOf(0, {kPursuer1, kPursuer2, kEvader9}), kT0 + kMs);
  const auto grids = f.on(Derived::kGrid);
  ASSERT_EQ(grids.size(), 1u);
  const json& g = grids[0];
  expectRequired(Derived::kGrid, g);
  EXPECT_EQ(g["timestamp"], (json{{"sec", 1'700'000'000}, {"nsec", 124'456'789}}));
  EXPECT_EQ(g["frame_id"], "grid");
  EXPECT_EQ(g["column_count"], 4);
  EXPECT_EQ(g["row_stride"], 4);
  EXPECT_EQ(g["cell_stride"], 1);
  EXPECT_EQ(g["fields"][0], (json{{"name", "cell"}, {"offset", 0}, {"type", 1}}));
  EXPECT_EQ(fromBase64(g["data"]), (std::vector<std::uint8_t>{3, 0, 1, 1, 0, 4, 0, 0, 1, 0, 0, 2}));

  const auto scenes = f.on(Derived::kScene);
  ASSERT_EQ(scenes.size(), 1u);
  expectRequired(Derived::kScene, scenes[0]);
  const json& entities = scenes[0]["entities"];
  ASSERT_EQ(entities.size(), 3u);
  EXPECT_EQ(entities[0]["id"], "agents");
  ASSERT_EQ(entities[0]["cubes"].size(), 3u);
  EXPECT_EQ(entities[0]["cubes"][0]["color"], entities[0]["cubes"][2]["color"]);  // pursuer 1 and evader 9
  EXPECT_EQ(entities[0]["cubes"][1]["color"]["r"], 0.55);                         // a spare: grey
  EXPECT_EQ(entities[0]["cubes"][2]["pose"]["position"]["x"], 3.5);
  EXPECT_EQ(entities[0]["texts"][2]["text"], "E9");
  EXPECT_EQ(entities[1]["id"], "capture_slots");
  EXPECT_EQ(entities[1]["cubes"].size(), 2u);  // (2,2) and (3,1): the others off the grid
  EXPECT_LT(entities[1]["cubes"][0]["color"]["a"], 1.0);
  EXPECT_EQ(entities[2]["id"], "obstacles");  // in every update: the latched one is whole

  const auto metrics = f.on(Derived::kMetrics);
  ASSERT_EQ(metrics.size(), 1u);
  expectRequired(Derived::kMetrics, metrics[0]);
  EXPECT_EQ(metrics[0]["tick"], 0);
  EXPECT_EQ(metrics[0]["omega"], 0.25);
  EXPECT_EQ(metrics[0]["agents"], 3);
  EXPECT_TRUE(metrics[0]["agreement_latency_ms"].is_null());
}

TEST(ChannelFeed, TheGridAndTheSceneComeAtMostOncePerPeriodButAlwaysAtTheEnd) {
  Feeder f;
  f.take(tinyMap(), kT0);
  f.take(stateOf(0, {kPursuer1, kEvader9}), kT0 + kMs);
  EXPECT_EQ(f.on(Derived::kGrid).size(), 1u);
  f.take(stateOf(1, {kPursuer1, kEvader9}), kT0 + 2 * kMs);
  EXPECT_TRUE(f.on(Derived::kGrid).empty());
  EXPECT_TRUE(f.on(Derived::kScene).empty());
  EXPECT_EQ(f.on(Derived::kMetrics).size(), 1u);  // every state
  f.take(stateOf(2, {kPursuer1, kEvader9}), kT0 + kMs + ChannelFeed::kDerivedPeriodNs);
  EXPECT_EQ(f.on(Derived::kGrid).size(), 1u);
  auto over = stateOf(3, {kPursuer1, kEvader9});
  over.phase = proto::Phase::kRunOver;
  f.take(over, kT0 + 2 * kMs + ChannelFeed::kDerivedPeriodNs);
  EXPECT_EQ(f.on(Derived::kGrid).size(), 1u);
  EXPECT_EQ(f.on(Derived::kScene).size(), 1u);
}

TEST(ChannelFeed, EachEventIsToldOnce) {
  Feeder f;
  f.take(tinyMap(), kT0);
  f.take(stateOf(4, {kPursuer1, kPursuer2, kEvader9}), kT0 + kMs);
  EXPECT_TRUE(f.on(Derived::kEvents).empty());
  auto next = stateOf(5, {kPursuer1});
  next.captured = {9};
  f.take(next, kT0 + 2 * kMs);
  auto events = f.on(Derived::kEvents);
  ASSERT_EQ(events.size(), 2u);  // the capture and the loss of pursuer 2
  for (const auto& e : events) expectRequired(Derived::kEvents, e);
  EXPECT_EQ(events[0]["level"], 2);
  EXPECT_EQ(events[0]["name"], "pursuit view");
  EXPECT_EQ(events[0]["message"], "episode 1, tick 5: evader 9 captured at (3, 2)");
  EXPECT_EQ(events[1]["level"], 3);
  EXPECT_NE(events[1]["message"].get<std::string>().find("agent 2 lost"), std::string::npos);
  f.take(next, kT0 + 3 * kMs);  // the same state again
  EXPECT_TRUE(f.on(Derived::kEvents).empty());

  proto::RoleCommitMsg commit;
  commit.epoch = 1;
  commit.agent_id = 1;
  commit.view = {1};
  commit.tsd = 0.5;
  f.take(commit, kT0 + 4 * kMs);
  events = f.on(Derived::kEvents);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_NE(events[0]["message"].get<std::string>().find("task epoch 1 decided: TSD 0.500"),
            std::string::npos);
  f.take(commit, kT0 + 5 * kMs);
  EXPECT_TRUE(f.on(Derived::kEvents).empty());

  auto reopened = stateOf(6, {kPursuer1});
  reopened.task_epoch = 2;
  reopened.epoch_start_tick = 6;
  f.take(reopened, kT0 + 6 * kMs);
  events = f.on(Derived::kEvents);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0]["message"], "task epoch 2 reopened at tick 6");

  reopened.phase = proto::Phase::kRunOver;
  f.take(reopened, kT0 + 7 * kMs);
  events = f.on(Derived::kEvents);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0]["message"], f.model.statusText());
  f.take(reopened, kT0 + 8 * kMs);
  EXPECT_TRUE(f.on(Derived::kEvents).empty());
}

// The cost of one state: a 20×20 map, 8 pursuers and 2 evaders, a grid and a scene with every state
// (no throttling) and the metrics. Printed; bounded loosely so that a slow machine does not fail it.
TEST(ChannelFeed, OneStateCostsMicroseconds) {
  Feeder f;
  proto::GridMapMsg map;
  map.width = map.height = 20;
  map.cells.assign(400, 0);
  for (int i = 0; i < 400; i += 7) map.cells[i] = 1;
  f.take(map, kT0);
  std::vector<proto::AgentPoseMsg> agents;
  for (std::uint32_t i = 0; i < 10; ++i)
    agents.push_back({i, static_cast<std::uint8_t>(i >= 8), static_cast<std::int16_t>(1 + i),
                      static_cast<std::int16_t>(2 + i), i < 8 ? static_cast<std::int32_t>(8 + i % 2) : -1});
  constexpr int kStates = 20000;
  std::uint64_t drawn_ns = 0, plain_ns = 0;
  for (int round = 0; round < 2; ++round) {
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < kStates; ++i) {
      const auto state = stateOf(static_cast<std::uint32_t>(i), agents);
      f.out.clear();
      f.model.onState(state, Clock::now());
      // round 0: each state a period apart (all drawn); round 1: 1 µs apart (metrics only, mostly)
      const std::uint64_t step = round == 0 ? ChannelFeed::kDerivedPeriodNs : 1000;
      f.feed.take(f.model, state, kT0 + (round + 1) * 1'000'000'000'000ull + i * step, f.out);
    }
    const auto ns =
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - start);
    (round == 0 ? drawn_ns : plain_ns) = static_cast<std::uint64_t>(ns.count()) / kStates;
  }
  std::printf(
      "ChannelFeed::take per state (model update included): %llu ns with grid and scene, %llu ns without\n",
      static_cast<unsigned long long>(drawn_ns), static_cast<unsigned long long>(plain_ns));
  EXPECT_LT(drawn_ns, 200'000u);
}

}  // namespace
}  // namespace pursuit::view
