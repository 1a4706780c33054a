// Getting into a run (DESIGN §7): an agent takes the world's seed and method from its map or refuses to
// join naming the difference; `--id auto` claimers that hear the same announcements take distinct ids.
#include "pursuit/runtime/joining.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "../fixtures/paper_scenario.hpp"
#include "pursuit/world/scenario_description.hpp"

namespace proto = pursuit::protocol;
namespace r = pursuit::runtime;
namespace w = pursuit::world;
using std::chrono::milliseconds;

namespace {

w::Scenario paper() { return pursuit::testing::paperScenario(); }

proto::GridMapMsg mapOf(const w::Scenario& s, std::uint64_t seed, const std::string& coalition) {
  proto::GridMapMsg m;
  m.scenario = s.name;
  m.seed = seed;
  m.coalition = coalition;
  m.scenario_text = w::scenarioText(s);
  m.scenario_digest = w::scenarioDigest(s);
  return m;
}

proto::AgentStatusMsg claimOf(std::uint64_t nonce, w::Role role) {
  proto::AgentStatusMsg m;
  m.agent_id = proto::kClaimKey;
  m.role = static_cast<std::uint8_t>(role);
  m.nonce = nonce;
  m.stage = proto::AgentStage::kClaiming;
  return m;
}

proto::AgentStatusMsg holderOf(std::uint32_t id, std::uint64_t nonce) {
  proto::AgentStatusMsg m;
  m.agent_id = id;
  m.nonce = nonce;
  m.stage = proto::AgentStage::kWaitingForWorld;
  return m;
}

}  // namespace

TEST(SettingsFromWorld, TakesTheWorldsSeedAndMethod) {
  const w::Scenario s = paper();
  auto got = r::settingsFromWorld(s, mapOf(s, 11, "agr"), std::nullopt, "");
  ASSERT_TRUE(got.ok()) << got.error().message;
  EXPECT_EQ(got.value().seed, 11u);
  EXPECT_EQ(got.value().coalition, "agr");
  EXPECT_TRUE(got.value().notes.empty());
}

TEST(SettingsFromWorld, AnExplicitSeedWinsWithAWarning) {
  const w::Scenario s = paper();
  auto got = r::settingsFromWorld(s, mapOf(s, 11, "yamam"), 5, "");
  ASSERT_TRUE(got.ok());
  EXPECT_EQ(got.value().seed, 5u);
  ASSERT_EQ(got.value().notes.size(), 1u);
  EXPECT_NE(got.value().notes[0].find("--seed 5 here, the world's run has seed 11"), std::string::npos);
  EXPECT_TRUE(r::settingsFromWorld(s, mapOf(s, 11, "yamam"), 11, "").value().notes.empty());
}

TEST(SettingsFromWorld, ADifferentMethodRefuses) {
  const w::Scenario s = paper();
  auto got = r::settingsFromWorld(s, mapOf(s, 7, "yamam"), std::nullopt, "agr");
  ASSERT_FALSE(got.ok());
  EXPECT_NE(got.error().message.find("--coalition agr here, but the world runs yamam"), std::string::npos);
  EXPECT_TRUE(r::settingsFromWorld(s, mapOf(s, 7, "yamam"), std::nullopt, "yamam").ok());
}

// The planner is the world's, like the method (the paper's pairing runs one scenario file with two
// planners): an agent takes it, and one told another planner refuses, naming both.
TEST(SettingsFromWorld, TakesTheWorldsPlannerAndRefusesAnother) {
  const w::Scenario s = paper();  // qlearning
  proto::GridMapMsg map = mapOf(s, 7, "agr");
  map.planner = "shortest";
  auto got = r::settingsFromWorld(s, map, std::nullopt, "");
  ASSERT_TRUE(got.ok()) << got.error().message;
  EXPECT_EQ(got.value().planner, "shortest");
  EXPECT_TRUE(r::settingsFromWorld(s, map, std::nullopt, "", "shortest").ok());
  auto refused = r::settingsFromWorld(s, map, std::nullopt, "", "qlearning");
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("--planner qlearning here, but the world runs shortest"),
            std::string::npos)
      << refused.error().message;
  map.planner.clear();  // a map without one: the scenario's
  EXPECT_EQ(r::settingsFromWorld(s, map, std::nullopt, "").value().planner, s.planner.kind);
}

TEST(SettingsFromWorld, ADifferentScenarioRefusesNamingTheDifference) {
  const w::Scenario ours = paper();
  w::Scenario theirs = ours;
  theirs.episodes.max_ticks = 500;
  auto got = r::settingsFromWorld(ours, mapOf(theirs, 7, "yamam"), std::nullopt, "");
  ASSERT_FALSE(got.ok());
  EXPECT_NE(got.error().message.find("episodes.max_ticks: 1000 here, 500 in the world's"), std::string::npos)
      << got.error().message;
}

TEST(IdClaim, AloneTakesTheLowestFreeId) {
  const w::Scenario s = paper();
  const r::Clock::time_point t0{};
  r::IdClaim claim(s, w::Role::kPursuer, 42, {}, t0);
  claim.handle(holderOf(0, 7), t0 + milliseconds(1500));    // pursuer 0 already runs
  claim.handle(holderOf(100, 8), t0 + milliseconds(1500));  // an evader: not a pursuer id
  auto first = claim.poll(t0);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->agent_id, proto::kClaimKey);
  EXPECT_EQ(first->stage, proto::AgentStage::kClaiming);
  EXPECT_FALSE(claim.poll(t0 + milliseconds(1999)) && claim.id());
  claim.poll(t0 + milliseconds(2000));
  ASSERT_TRUE(claim.id());
  EXPECT_EQ(*claim.id(), 1u);
}

TEST(IdClaim, ClaimersThatHearEachOtherTakeDistinctIdsInNonceOrder) {
  const w::Scenario s = paper();
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<std::uint64_t> nonces;
    while (nonces.size() < s.pursuers.size()) nonces.push_back(rng() | 1);
    const r::Clock::time_point t0{};
    std::vector<r::IdClaim> claims;
    for (std::uint64_t n : nonces) claims.emplace_back(s, w::Role::kPursuer, n, r::IdClaimOptions{}, t0);
    for (auto& c : claims)
      for (std::uint64_t n : nonces) c.handle(claimOf(n, w::Role::kPursuer), t0 + milliseconds(1500));
    std::set<std::uint32_t> ids;
    for (auto& c : claims) {
      c.poll(t0 + milliseconds(2000));
      ASSERT_TRUE(c.id()) << c.error();
      ids.insert(*c.id());
    }
    EXPECT_EQ(ids.size(), s.pursuers.size());
    const auto lowest = std::min_element(nonces.begin(), nonces.end()) - nonces.begin();
    EXPECT_EQ(*claims[static_cast<std::size_t>(lowest)].id(), 0u);
  }
}

TEST(IdClaim, AClaimerThatTookItsIdIsNotCountedTwice) {
  const w::Scenario s = paper();
  const r::Clock::time_point t0{};
  r::IdClaim late(s, w::Role::kPursuer, 50, {}, t0);
  late.handle(claimOf(10, w::Role::kPursuer), t0 + milliseconds(1200));  // a claimer with a lower nonce ...
  late.handle(holderOf(0, 10), t0 + milliseconds(1900));                 // ... that then took pursuer 0
  late.poll(t0 + milliseconds(2000));
  ASSERT_TRUE(late.id());
  EXPECT_EQ(*late.id(), 1u);
}

TEST(IdClaim, OtherRolesAndStaleClaimsDoNotCount) {
  const w::Scenario s = paper();
  const r::Clock::time_point t0{};
  r::IdClaim claim(s, w::Role::kEvader, 50, {}, t0);
  claim.handle(claimOf(1, w::Role::kPursuer), t0 + milliseconds(1900));  // another role
  claim.handle(claimOf(2, w::Role::kEvader), t0);                        // gone: older than the lease
  claim.poll(t0 + milliseconds(2000));
  ASSERT_TRUE(claim.id());
  EXPECT_EQ(*claim.id(), 100u);
}

TEST(IdClaim, NoFreeIdIsAnError) {
  const w::Scenario s = paper();
  const r::Clock::time_point t0{};
  r::IdClaim claim(s, w::Role::kEvader, 50, {}, t0);
  claim.handle(holderOf(100, 1), t0 + milliseconds(1500));
  claim.handle(claimOf(3, w::Role::kEvader), t0 + milliseconds(1500));
  claim.poll(t0 + milliseconds(2000));
  EXPECT_FALSE(claim.id());
  EXPECT_NE(claim.error().find(
                "no free evader id: the scenario has 2, 1 are taken and 1 other claimers come first"),
            std::string::npos)
      << claim.error();
}

TEST(IdClaim, AClaimThatArrivesAfterItsSendersHeartbeatIsStale) {
  const w::Scenario s = paper();
  const r::Clock::time_point t0{};
  r::IdClaim claim(s, w::Role::kPursuer, 50, {}, t0);
  claim.handle(holderOf(0, 10), t0 + milliseconds(1800));                 // nonce 10 holds pursuer 0 ...
  claim.handle(claimOf(10, w::Role::kPursuer), t0 + milliseconds(1900));  // ... its last claim comes after
  claim.poll(t0 + milliseconds(2000));
  ASSERT_TRUE(claim.id());
  EXPECT_EQ(*claim.id(), 1u);  // not 2: nonce 10 counts once, as the holder of 0
}

// Two claimers that did not hear each other took one id; the one that gave it up claims again and, even
// when the holder is not heard during the new claim, does not take that id a second time.
TEST(IdClaim, AnExcludedIdIsNeverTakenAgain) {
  const w::Scenario s = paper();
  const r::Clock::time_point t0{};
  r::IdClaim claim(s, w::Role::kEvader, 50, {}, t0);
  claim.exclude(100);
  claim.poll(t0 + milliseconds(2000));
  ASSERT_TRUE(claim.id());
  EXPECT_EQ(*claim.id(), 101u);

  r::IdClaim none(s, w::Role::kEvader, 50, {}, t0);
  none.exclude(100);
  none.exclude(101);
  none.poll(t0 + milliseconds(2000));
  EXPECT_FALSE(none.id());
  EXPECT_NE(none.error().find("no free evader id: the scenario has 2, 2 are taken"), std::string::npos)
      << none.error();
}

// A claimer that joins a running world (a restarted container): the agents send no status during a run,
// and the ids on the grid in the world's latest state are taken; an id that left the grid (a lost agent)
// is free again.
TEST(IdClaim, IdsOnTheGridOfTheLatestWorldStateAreTaken) {
  const w::Scenario s = paper();
  const r::Clock::time_point t0{};
  auto stateWith = [](std::vector<std::uint32_t> pursuers) {
    proto::WorldStateMsg st;
    for (std::uint32_t id : pursuers) st.agents.push_back({id, 0, 1, 1, -1});
    st.agents.push_back({0, 1, 2, 2, -1});  // an evader with a pursuer's number does not count
    return st;
  };
  r::IdClaim claim(s, w::Role::kPursuer, 7, {}, t0);
  claim.handle(stateWith({0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
  claim.handle(stateWith({0, 1, 3, 4, 5, 6, 7, 8}));  // 2 and 9 lost: only the latest state counts
  claim.poll(t0 + milliseconds(2000));
  ASSERT_TRUE(claim.id());
  EXPECT_EQ(*claim.id(), 2u);

  r::IdClaim full(s, w::Role::kPursuer, 7, {}, t0);
  full.handle(stateWith({0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
  full.poll(t0 + milliseconds(2000));
  EXPECT_FALSE(full.id());
  EXPECT_NE(full.error().find("no free pursuer id: the scenario has 10, 10 are taken"), std::string::npos)
      << full.error();
}
