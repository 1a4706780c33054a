// Game (DESIGN §3): the capture rule, the move order and its refusals, leaving the grid, the digest.
#include "pursuit/world/game.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <ostream>
#include <vector>

#include "print.hpp"
#include "pursuit/world/grid.hpp"

namespace {
namespace w = pursuit::world;
using w::Action;
using w::Cell;
using Ids = std::vector<std::uint32_t>;

w::Agent pursuer(std::uint32_t id, int x, int y) { return {id, w::Role::kPursuer, {x, y}, true}; }
w::Agent evader(std::uint32_t id, int x, int y) { return {id, w::Role::kEvader, {x, y}, true}; }
Cell posOf(const w::Game& g, std::uint32_t id) { return g.agents()[g.indexOf(id)].pos; }
bool activeOf(const w::Game& g, std::uint32_t id) { return g.agents()[g.indexOf(id)].active; }

constexpr Action S = Action::kStay, N = Action::kNorth, E = Action::kEast, So = Action::kSouth,
                 W = Action::kWest;

// ---- the capture rule ----------------------------------------------------------------------------------

TEST(GameCapture, AgainstTheGridEdgeWithThreePursuers) {
  const w::Grid grid(5, 5);
  // Evader 10 on the top edge; pursuer 3 closes the last gap from the south.
  w::Game game(grid, {pursuer(1, 1, 0), pursuer(2, 3, 0), pursuer(3, 2, 2), evader(10, 2, 0)});
  EXPECT_FALSE(game.surrounded({2, 0}));
  // The evader tries to flee north (off the grid): its action must be ignored, not refused.
  const std::vector<Action> actions{S, S, N, N};
  const w::TickReport report = game.applyTick(actions);
  EXPECT_EQ(report.captured, (Ids{10}));
  EXPECT_TRUE(report.refused.empty());
  EXPECT_FALSE(activeOf(game, 10));
  EXPECT_EQ(game.activeEvaders(), 0);
  EXPECT_FALSE(game.occupied({2, 0}));  // left the grid at the end of the tick
  EXPECT_EQ(posOf(game, 3), (Cell{2, 1}));
}

TEST(GameCapture, InACornerWithTwoPursuers) {
  const w::Grid grid(4, 4);
  w::Game game(grid, {pursuer(1, 1, 0), pursuer(2, 0, 1), evader(5, 0, 0)});
  EXPECT_TRUE(game.surrounded({0, 0}));
  const w::TickReport report = game.applyTick(std::vector<Action>{S, S, S});
  EXPECT_EQ(report.captured, (Ids{5}));
}

TEST(GameCapture, BesideAnObstacle) {
  w::Grid grid(5, 5);
  grid.setObstacle({2, 1}, true);
  w::Game game(grid, {pursuer(1, 1, 2), pursuer(2, 3, 2), pursuer(3, 2, 3), evader(9, 2, 2)});
  EXPECT_TRUE(game.blocksCapture({2, 1}));
  EXPECT_TRUE(game.surrounded({2, 2}));
  EXPECT_EQ(game.applyTick(std::vector<Action>{S, S, S, S}).captured, (Ids{9}));
}

TEST(GameCapture, InTheOpenNeedsFourPursuers) {
  const w::Grid grid(5, 5);
  w::Game three(grid, {pursuer(1, 2, 1), pursuer(2, 3, 2), pursuer(3, 2, 3), evader(9, 2, 2)});
  EXPECT_FALSE(three.surrounded({2, 2}));
  EXPECT_TRUE(three.applyTick(std::vector<Action>{S, S, S, S}).captured.empty());
  EXPECT_TRUE(activeOf(three, 9));

  w::Game four(grid,
               {pursuer(1, 2, 1), pursuer(2, 3, 2), pursuer(3, 2, 3), pursuer(4, 1, 2), evader(9, 2, 2)});
  EXPECT_TRUE(four.surrounded({2, 2}));
  EXPECT_EQ(four.applyTick(std::vector<Action>{S, S, S, S, S}).captured, (Ids{9}));
}

TEST(GameCapture, AnotherEvaderDoesNotBlockCapture) {
  const w::Grid grid(4, 4);
  // Corner evader 5 with a pursuer east and another evader south.
  w::Game game(grid, {pursuer(1, 1, 0), evader(5, 0, 0), evader(6, 0, 1)});
  EXPECT_TRUE(game.blocked({0, 1}));         // a move there is refused ...
  EXPECT_FALSE(game.blocksCapture({0, 1}));  // ... but it does not count towards a capture
  EXPECT_FALSE(game.surrounded({0, 0}));
  const w::TickReport report = game.applyTick(std::vector<Action>{S, S, S});
  EXPECT_TRUE(report.captured.empty());
  EXPECT_EQ(game.activeEvaders(), 2);
}

TEST(GameCapture, CapturedEvaderIsGoneNextTick) {
  const w::Grid grid(4, 4);
  w::Game game(grid, {pursuer(1, 1, 0), pursuer(2, 0, 1), evader(5, 0, 0)});
  ASSERT_EQ(game.applyTick(std::vector<Action>{S, S, E}).captured, (Ids{5}));
  EXPECT_FALSE(game.blocked({0, 0}));
  // Next tick: its action is ignored (no refusal, no move) and a pursuer may enter its old cell.
  const w::TickReport report = game.applyTick(std::vector<Action>{W, S, So});
  EXPECT_TRUE(report.refused.empty());
  EXPECT_TRUE(report.captured.empty());
  EXPECT_EQ(posOf(game, 1), (Cell{0, 0}));
  EXPECT_EQ(posOf(game, 5), (Cell{0, 0}));  // the inactive evader keeps its last position
  EXPECT_FALSE(activeOf(game, 5));
}

// ---- move order and refusals -----------------------------------------------------------------------------

TEST(GameMoves, LowerIdCannotEnterTheCellAHigherIdIsLeaving) {
  const w::Grid grid(5, 5);
  w::Game game(grid, {pursuer(1, 1, 2), pursuer(2, 2, 2)});
  const w::TickReport report = game.applyTick(std::vector<Action>{E, E});
  EXPECT_EQ(report.refused, (Ids{1}));  // 2 still stood on (2,2) when 1 moved
  EXPECT_EQ(posOf(game, 1), (Cell{1, 2}));
  EXPECT_EQ(posOf(game, 2), (Cell{3, 2}));
}

TEST(GameMoves, HigherIdMayEnterTheCellALowerIdLeft) {
  const w::Grid grid(5, 5);
  w::Game game(grid, {pursuer(1, 2, 2), pursuer(2, 1, 2)});
  const w::TickReport report = game.applyTick(std::vector<Action>{E, E});
  EXPECT_TRUE(report.refused.empty());
  EXPECT_EQ(posOf(game, 1), (Cell{3, 2}));
  EXPECT_EQ(posOf(game, 2), (Cell{2, 2}));
}

TEST(GameMoves, SameTargetGoesToTheLowerId) {
  const w::Grid grid(5, 5);
  w::Game game(grid, {pursuer(1, 1, 2), pursuer(2, 3, 2)});
  const w::TickReport report = game.applyTick(std::vector<Action>{E, W});
  EXPECT_EQ(report.refused, (Ids{2}));
  EXPECT_EQ(posOf(game, 1), (Cell{2, 2}));
  EXPECT_EQ(posOf(game, 2), (Cell{3, 2}));
}

TEST(GameMoves, EvadersMoveAfterPursuers) {
  const w::Grid grid(6, 5);
  // Pursuer 1 tries the cell evader 3 is leaving: refused. Evader 4 enters the cell pursuer 2 left: fine.
  w::Game game(grid, {pursuer(1, 1, 1), pursuer(2, 2, 3), evader(3, 2, 1), evader(4, 1, 3)});
  const w::TickReport report = game.applyTick(std::vector<Action>{E, E, E, E});
  EXPECT_EQ(report.refused, (Ids{1}));
  EXPECT_EQ(posOf(game, 1), (Cell{1, 1}));
  EXPECT_EQ(posOf(game, 2), (Cell{3, 3}));
  EXPECT_EQ(posOf(game, 3), (Cell{3, 1}));
  EXPECT_EQ(posOf(game, 4), (Cell{2, 3}));
}

TEST(GameMoves, EvaderCannotEnterTheCellAPursuerJustTook) {
  const w::Grid grid(5, 5);
  w::Game game(grid, {pursuer(1, 1, 2), evader(2, 3, 2)});
  const w::TickReport report = game.applyTick(std::vector<Action>{E, W});
  EXPECT_EQ(report.refused, (Ids{2}));
  EXPECT_EQ(posOf(game, 1), (Cell{2, 2}));
  EXPECT_EQ(posOf(game, 2), (Cell{3, 2}));
}

TEST(GameMoves, OffGridAndObstacleMovesAreRefused) {
  w::Grid grid(3, 3);
  grid.setObstacle({1, 1}, true);
  w::Game game(grid, {pursuer(1, 0, 0), pursuer(2, 2, 2), evader(3, 1, 0), evader(4, 0, 2)});
  // 1 north off the grid, 2 east off the grid, 3 south into the obstacle, 4 west off the grid.
  const w::TickReport report = game.applyTick(std::vector<Action>{N, E, So, W});
  EXPECT_EQ(report.refused, (Ids{1, 2, 3, 4}));
  EXPECT_EQ(posOf(game, 1), (Cell{0, 0}));
  EXPECT_EQ(posOf(game, 2), (Cell{2, 2}));
  EXPECT_EQ(posOf(game, 3), (Cell{1, 0}));
  EXPECT_EQ(posOf(game, 4), (Cell{0, 2}));
  EXPECT_EQ(game.tick(), 1u);
}

TEST(GameMoves, OccupancyFollowsTheAgents) {
  const w::Grid grid(3, 3);
  w::Game game(grid, {pursuer(4, 0, 0), evader(7, 2, 2)});
  EXPECT_EQ(game.indexOf(4), 0);
  EXPECT_EQ(game.indexOf(7), 1);
  EXPECT_EQ(game.indexOf(5), -1);
  EXPECT_TRUE(game.occupied({0, 0}));
  EXPECT_FALSE(game.occupied({-1, 0}));
  (void)game.applyTick(std::vector<Action>{So, N});
  EXPECT_FALSE(game.occupied({0, 0}));
  EXPECT_TRUE(game.occupied({0, 1}));
  EXPECT_TRUE(game.occupied({2, 1}));
  EXPECT_FALSE(game.occupied({2, 2}));
}

// ---- digest -------------------------------------------------------------------------------------------

// FNV-1a as documented in game.hpp: tick, then id, x | y << 32, active of each agent, 8 bytes little end
// first.
std::uint64_t referenceDigest(std::uint64_t h, std::uint64_t tick, const std::vector<w::Agent>& agents) {
  auto mix = [&h](std::uint64_t v) {
    for (int b = 0; b < 8; ++b) {
      h ^= (v >> (8 * b)) & 0xFF;
      h *= 0x100000001b3ULL;
    }
  };
  mix(tick);
  for (const w::Agent& a : agents) {
    mix(a.id);
    mix(static_cast<std::uint32_t>(a.pos.x) |
        (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a.pos.y)) << 32));
    mix(a.active ? 1 : 0);
  }
  return h;
}

TEST(GameDigest, FollowsTheDocumentedLayout) {
  const w::Grid grid(4, 4);
  std::vector<w::Agent> agents{pursuer(1, 0, 0), evader(2, 3, 3)};
  w::Game game(grid, agents);
  std::uint64_t expected = referenceDigest(0xcbf29ce484222325ULL, 0, agents);
  EXPECT_EQ(game.digest(), expected);
  (void)game.applyTick(std::vector<Action>{E, N});
  agents[0].pos = {1, 0};
  agents[1].pos = {3, 2};
  expected = referenceDigest(expected, 1, agents);
  EXPECT_EQ(game.digest(), expected);
}

TEST(GameDigest, SameMovesSameDigestDifferentMovesDifferentDigest) {
  const w::Grid grid(6, 6);
  const std::vector<w::Agent> start{pursuer(1, 0, 0), pursuer(2, 5, 0), evader(3, 3, 3)};
  w::Game a(grid, start), b(grid, start), c(grid, start);
  EXPECT_EQ(a.digest(), b.digest());
  const std::vector<std::vector<Action>> moves{{E, So, N}, {So, W, W}, {E, S, So}};
  for (const auto& m : moves) {
    (void)a.applyTick(m);
    (void)b.applyTick(m);
    EXPECT_EQ(a.digest(), b.digest());
  }
  (void)c.applyTick(moves[0]);
  (void)c.applyTick(moves[1]);
  (void)c.applyTick(std::vector<Action>{E, S, N});  // differs from moves[2] in the evader's move only
  EXPECT_NE(a.digest(), c.digest());
}

TEST(GameDigest, ChangesEveryTickEvenWhenNothingMoves) {
  const w::Grid grid(3, 3);
  w::Game game(grid, {pursuer(1, 1, 1)});
  std::uint64_t last = game.digest();
  for (int t = 1; t <= 5; ++t) {
    (void)game.applyTick(std::vector<Action>{S});
    EXPECT_EQ(game.tick(), static_cast<std::uint32_t>(t));
    EXPECT_NE(game.digest(), last) << "tick " << t;
    last = game.digest();
  }
}

}  // namespace
