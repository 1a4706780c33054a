// Evader policies (DESIGN §3): parsing, formatting, flee, random and their determinism.
#include "pursuit/world/evader_policy.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "print.hpp"

namespace {
namespace w = pursuit::world;
using w::Action;
using w::Cell;
using Kind = w::EvaderPolicy::Kind;

w::Agent pursuer(std::uint32_t id, int x, int y) { return {id, w::Role::kPursuer, {x, y}, true}; }
w::Agent evader(std::uint32_t id, int x, int y) { return {id, w::Role::kEvader, {x, y}, true}; }

w::EvaderPolicy policy(const std::string& text) {
  auto parsed = w::parseEvaderPolicy(text);
  EXPECT_TRUE(parsed.ok()) << text;
  return parsed.ok() ? parsed.value() : w::EvaderPolicy{};
}

// ---- parsing and formatting ------------------------------------------------------------------------

TEST(EvaderPolicyParse, AcceptsTheDocumentedForms) {
  EXPECT_EQ(policy("random").kind, Kind::kRandom);
  const auto flee = policy("flee");
  EXPECT_EQ(flee.kind, Kind::kFlee);
  EXPECT_DOUBLE_EQ(flee.flee_probability, 1.0);
  const auto p08 = policy("flee:0.8");
  EXPECT_EQ(p08.kind, Kind::kFlee);
  EXPECT_DOUBLE_EQ(p08.flee_probability, 0.8);
  EXPECT_DOUBLE_EQ(policy("flee:0").flee_probability, 0.0);
  EXPECT_EQ(policy("flee:0").kind, Kind::kFlee);
  EXPECT_DOUBLE_EQ(policy("flee:1").flee_probability, 1.0);
}

TEST(EvaderPolicyParse, RejectsBadTextWithAMessage) {
  for (const std::string bad : {"flee:1.5", "flee:-0.1", "flee:abc", "flee:", "run", "", "Flee", "flee:0.5x",
                                "flee:nan", "flee:inf", "flee: 0.5", "flee:0x.8", "flee:+0.5", "flee:1e"}) {
    const auto parsed = w::parseEvaderPolicy(bad);
    ASSERT_FALSE(parsed.ok()) << "accepted '" << bad << "'";
    EXPECT_NE(parsed.error().message.find("'" + bad + "'"), std::string::npos) << parsed.error().message;
    EXPECT_NE(parsed.error().message.find("random, flee, flee:p"), std::string::npos)
        << parsed.error().message;
  }
}

TEST(EvaderPolicyFormat, RoundTrips) {
  EXPECT_EQ(w::formatEvaderPolicy(policy("random")), "random");
  EXPECT_EQ(w::formatEvaderPolicy(policy("flee")), "flee");
  EXPECT_EQ(w::formatEvaderPolicy(policy("flee:1")), "flee");
  EXPECT_EQ(w::formatEvaderPolicy(policy("flee:0.8")), "flee:0.8");
  EXPECT_EQ(w::formatEvaderPolicy(policy("flee:0")), "flee:0");
  EXPECT_EQ(w::formatEvaderPolicy(policy("flee:0.1234567")), "flee:0.1234567");  // no digit lost
  for (const std::string text :
       {"random", "flee", "flee:0.8", "flee:0", "flee:0.25", "flee:0.05", "flee:0.1234567"}) {
    const w::EvaderPolicy once = policy(text);
    const w::EvaderPolicy twice = policy(w::formatEvaderPolicy(once));
    EXPECT_EQ(twice.kind, once.kind) << text;
    if (once.kind == Kind::kFlee) {
      EXPECT_DOUBLE_EQ(twice.flee_probability, once.flee_probability) << text;
    }
  }
}

// ---- flee ------------------------------------------------------------------------------------------

TEST(EvaderFlee, PicksTheUniqueBestActionAgainstTwoPursuers) {
  // 5x5 open, evader at (2,2), pursuers at (0,0) and (4,0). Nearest-pursuer distance after each action:
  // stay 4, north 3, east 3, south 5, west 3: south is the unique best.
  const w::Grid grid(5, 5);
  const w::Game game(grid, {pursuer(1, 0, 0), pursuer(2, 4, 0), evader(3, 2, 2)});
  w::GeodesicDistances distances(grid);
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    w::Rng rng(seed);
    EXPECT_EQ(w::chooseEvaderAction(game, 2, policy("flee"), rng, distances), Action::kSouth);
  }
}

TEST(EvaderFlee, UsesGeodesicNotManhattanDistance) {
  // 5x5, evader at (2,2), pursuer at (0,0), obstacle south of the evader.
  // stay 4, north 3, east 5, west 3 (south is blocked): east.
  w::Grid grid(5, 5);
  grid.setObstacle({2, 3}, true);
  const w::Game game(grid, {pursuer(1, 0, 0), evader(3, 2, 2)});
  w::GeodesicDistances distances(grid);
  w::Rng rng(5);
  EXPECT_EQ(w::chooseEvaderAction(game, 1, policy("flee"), rng, distances), Action::kEast);

  // 5x3, wall at x = 1 for y = 0..1, pursuer at (0,0), evader at (2,0); the way round goes via (1,2).
  // Geodesic: stay 6, east 7, south 5, so east is the unique best; by Manhattan east and south would tie.
  w::Grid walled(5, 3);
  walled.setObstacle({1, 0}, true);
  walled.setObstacle({1, 1}, true);
  const w::Game game2(walled, {pursuer(1, 0, 0), evader(3, 2, 0)});
  w::GeodesicDistances d2(walled);
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    w::Rng r(seed);
    EXPECT_EQ(w::chooseEvaderAction(game2, 1, policy("flee"), r, d2), Action::kEast) << "seed " << seed;
  }
}

TEST(EvaderFlee, NeverMovesIntoAnOccupiedCell) {
  // As above but another evader stands south of the evader: stay (4) is now the unique best.
  const w::Grid grid(5, 5);
  const w::Game game(grid, {pursuer(1, 0, 0), pursuer(2, 4, 0), evader(3, 2, 2), evader(4, 2, 3)});
  w::GeodesicDistances distances(grid);
  w::Rng rng(11);
  EXPECT_EQ(w::chooseEvaderAction(game, 2, policy("flee"), rng, distances), Action::kStay);
}

TEST(EvaderFlee, ChosenActionAlwaysMaximizesTheNearestPursuerDistance) {
  w::Grid grid(9, 7);
  for (int y = 1; y < 5; ++y) grid.setObstacle({4, y}, true);
  w::GeodesicDistances distances(grid);
  w::Rng placement(2024);
  w::Rng rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<int> free;
    for (int i = 0; i < grid.cellCount(); ++i)
      if (!grid.isObstacle(grid.cellAt(i))) free.push_back(i);
    std::vector<w::Agent> agents;
    for (std::uint32_t id = 0; id < 4; ++id) {
      const std::size_t k = placement.below(static_cast<std::uint32_t>(free.size()));
      const Cell c = grid.cellAt(free[k]);
      free.erase(free.begin() + static_cast<std::ptrdiff_t>(k));
      agents.push_back(id < 3 ? pursuer(id, c.x, c.y) : evader(id, c.x, c.y));
    }
    const w::Game game(grid, agents);
    auto nearest = [&](Cell from) {
      int best = std::numeric_limits<int>::max();
      for (int p = 0; p < 3; ++p) best = std::min(best, distances.distance(from, agents[p].pos));
      return best;
    };
    const Cell self = agents[3].pos;
    int best = nearest(self);
    for (Action a : w::kMoves)
      if (!game.blocked(w::step(self, a))) best = std::max(best, nearest(w::step(self, a)));
    const Action chosen = w::chooseEvaderAction(game, 3, policy("flee"), rng, distances);
    ASSERT_FALSE(chosen != Action::kStay && game.blocked(w::step(self, chosen)));
    EXPECT_EQ(nearest(w::step(self, chosen)), best) << "trial " << trial;
  }
}

// ---- random and determinism ----------------------------------------------------------------------------

TEST(EvaderRandom, OnlyLegalActionsAndAllOfThem) {
  // Evader at (1,1) of 4x4: obstacle north, pursuer east, evader south; only stay and west are legal.
  w::Grid grid(4, 4);
  grid.setObstacle({1, 0}, true);
  const w::Game game(grid, {pursuer(1, 2, 1), evader(2, 1, 1), evader(3, 1, 2)});
  w::GeodesicDistances distances(grid);
  w::Rng rng(17);
  std::map<Action, int> counts;
  for (int i = 0; i < 1000; ++i) ++counts[w::chooseEvaderAction(game, 1, policy("random"), rng, distances)];
  EXPECT_EQ(counts.size(), 2u);
  EXPECT_GT(counts[Action::kStay], 400);  // expected 500 each
  EXPECT_GT(counts[Action::kWest], 400);
  EXPECT_EQ(counts.count(Action::kNorth) + counts.count(Action::kEast) + counts.count(Action::kSouth), 0u);
}

TEST(EvaderRandom, FleeZeroIsUniformOverLegalActions) {
  // The flee-optimal action here is south (see PicksTheUniqueBestActionAgainstTwoPursuers);
  // flee:0 must ignore it and spread evenly over the five legal actions.
  const w::Grid grid(5, 5);
  const w::Game game(grid, {pursuer(1, 0, 0), pursuer(2, 4, 0), evader(3, 2, 2)});
  w::GeodesicDistances distances(grid);
  w::Rng rng(23);
  std::map<Action, int> counts;
  for (int i = 0; i < 5000; ++i) ++counts[w::chooseEvaderAction(game, 2, policy("flee:0"), rng, distances)];
  ASSERT_EQ(counts.size(), 5u);
  for (auto [action, n] : counts) EXPECT_NEAR(n, 1000, 150) << w::actionName(action);
}

TEST(EvaderRandom, FleeHalfMixesFleeAndRandom) {
  // flee:0.5 picks south with probability 0.5 + 0.5/5 = 0.6.
  const w::Grid grid(5, 5);
  const w::Game game(grid, {pursuer(1, 0, 0), pursuer(2, 4, 0), evader(3, 2, 2)});
  w::GeodesicDistances distances(grid);
  w::Rng rng(29);
  int south = 0;
  for (int i = 0; i < 5000; ++i)
    south += w::chooseEvaderAction(game, 2, policy("flee:0.5"), rng, distances) == Action::kSouth;
  EXPECT_NEAR(south, 3000, 200);
}

// Plays `ticks` ticks where the evader follows `p` (pursuers stay) and returns its actions.
std::vector<Action> playEvader(const std::string& p, std::uint64_t seed, int ticks) {
  w::Grid grid(8, 8);
  grid.setObstacle({3, 3}, true);
  grid.setObstacle({4, 3}, true);
  w::Game game(grid, {pursuer(1, 0, 0), pursuer(2, 7, 7), evader(3, 4, 4)});
  w::GeodesicDistances distances(grid);
  w::Rng rng(seed);
  std::vector<Action> out;
  for (int t = 0; t < ticks; ++t) {
    const Action a = w::chooseEvaderAction(game, 2, policy(p), rng, distances);
    out.push_back(a);
    (void)game.applyTick(std::vector<Action>{Action::kStay, Action::kStay, a});
  }
  return out;
}

TEST(EvaderDeterminism, SameSeedSameSequence) {
  for (const std::string p : {"random", "flee:0.5"}) {
    const auto first = playEvader(p, 99, 100);
    EXPECT_EQ(first, playEvader(p, 99, 100)) << p;
    EXPECT_NE(first, playEvader(p, 100, 100)) << p;
  }
}

}  // namespace
