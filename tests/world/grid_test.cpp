// Grid, GeodesicDistances and Rng (DESIGN §3): geometry, BFS distances, deterministic random numbers.
#include "pursuit/world/grid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <ostream>
#include <set>
#include <vector>

#include "print.hpp"
#include "pursuit/world/geodesic.hpp"
#include "pursuit/world/rng.hpp"

namespace {
namespace w = pursuit::world;
using w::Action;
using w::Cell;

// ---- Grid -------------------------------------------------------------------------------------------

TEST(Grid, InsideCoversExactlyTheCells) {
  const w::Grid grid(5, 4);
  EXPECT_EQ(grid.cellCount(), 20);
  EXPECT_TRUE(grid.inside({0, 0}));
  EXPECT_TRUE(grid.inside({4, 3}));
  EXPECT_FALSE(grid.inside({5, 0}));
  EXPECT_FALSE(grid.inside({0, 4}));
  EXPECT_FALSE(grid.inside({-1, 0}));
  EXPECT_FALSE(grid.inside({0, -1}));
}

TEST(Grid, OutsideCountsAsObstacle) {
  const w::Grid grid(3, 3);
  EXPECT_FALSE(grid.isObstacle({1, 1}));
  EXPECT_TRUE(grid.isObstacle({-1, 1}));
  EXPECT_TRUE(grid.isObstacle({3, 1}));
  EXPECT_TRUE(grid.isObstacle({1, -1}));
  EXPECT_TRUE(grid.isObstacle({1, 3}));
  EXPECT_EQ(grid.obstacleCount(), 0);  // outside cells are not counted
}

TEST(Grid, SetObstacleMarksAndClearsOneCell) {
  w::Grid grid(4, 3);
  grid.setObstacle({2, 1}, true);
  EXPECT_TRUE(grid.isObstacle({2, 1}));
  EXPECT_FALSE(grid.isObstacle({1, 2}));  // not transposed
  EXPECT_EQ(grid.obstacleCount(), 1);
  EXPECT_EQ(grid.cells()[6], 1);  // row-major: y * width + x = 1 * 4 + 2
  grid.setObstacle({2, 1}, false);
  EXPECT_FALSE(grid.isObstacle({2, 1}));
  EXPECT_EQ(grid.obstacleCount(), 0);
}

TEST(Grid, IndexAndCellAtAreInverse) {
  const w::Grid grid(7, 5);
  EXPECT_EQ(grid.index({3, 2}), 17);
  EXPECT_EQ(grid.cellAt(17), (Cell{3, 2}));
  for (int i = 0; i < grid.cellCount(); ++i) EXPECT_EQ(grid.index(grid.cellAt(i)), i);
}

TEST(Grid, MaxDistanceIsTheDiagonal) {
  EXPECT_DOUBLE_EQ(w::Grid(80, 80).maxDistance(), std::sqrt(79.0 * 79.0 + 79.0 * 79.0));
  EXPECT_DOUBLE_EQ(w::Grid(4, 5).maxDistance(), 5.0);  // sqrt(3^2 + 4^2)
  EXPECT_DOUBLE_EQ(w::Grid(1, 1).maxDistance(), 0.0);
}

TEST(Grid, EuclideanDistance) {
  EXPECT_DOUBLE_EQ(w::euclideanDistance({0, 0}, {3, 4}), 5.0);
  EXPECT_DOUBLE_EQ(w::euclideanDistance({2, 7}, {2, 7}), 0.0);
  EXPECT_DOUBLE_EQ(w::euclideanDistance({1, 1}, {0, 0}), std::sqrt(2.0));
}

TEST(Grid, StepMovesOneCellWithYToTheSouth) {
  const Cell c{3, 3};
  EXPECT_EQ(w::step(c, Action::kStay), (Cell{3, 3}));
  EXPECT_EQ(w::step(c, Action::kNorth), (Cell{3, 2}));
  EXPECT_EQ(w::step(c, Action::kEast), (Cell{4, 3}));
  EXPECT_EQ(w::step(c, Action::kSouth), (Cell{3, 4}));
  EXPECT_EQ(w::step(c, Action::kWest), (Cell{2, 3}));
  EXPECT_EQ(w::step({0, 0}, Action::kNorth), (Cell{0, -1}));  // no clamping: the caller checks
}

TEST(Grid, NeighboursAreNorthEastSouthWestAndMatchStep) {
  const Cell c{2, 5};
  const auto n = w::neighbours(c);
  EXPECT_EQ(n[0], (Cell{2, 4}));
  EXPECT_EQ(n[1], (Cell{3, 5}));
  EXPECT_EQ(n[2], (Cell{2, 6}));
  EXPECT_EQ(n[3], (Cell{1, 5}));
  for (std::size_t k = 0; k < w::kMoves.size(); ++k) EXPECT_EQ(n[k], w::step(c, w::kMoves[k]));
}

TEST(Grid, ActionWireValuesAndNames) {
  EXPECT_EQ(static_cast<int>(Action::kStay), 0);
  EXPECT_EQ(static_cast<int>(Action::kNorth), 1);
  EXPECT_EQ(static_cast<int>(Action::kEast), 2);
  EXPECT_EQ(static_cast<int>(Action::kSouth), 3);
  EXPECT_EQ(static_cast<int>(Action::kWest), 4);
  EXPECT_EQ(w::actionName(Action::kStay), "stay");
  EXPECT_EQ(w::actionName(Action::kNorth), "north");
  EXPECT_EQ(w::actionName(Action::kEast), "east");
  EXPECT_EQ(w::actionName(Action::kSouth), "south");
  EXPECT_EQ(w::actionName(Action::kWest), "west");
}

// ---- GeodesicDistances ------------------------------------------------------------------------------

TEST(Geodesic, OpenGridIsManhattan) {
  const w::Grid grid(6, 5);
  w::GeodesicDistances d(grid);
  for (int a = 0; a < grid.cellCount(); ++a)
    for (int b = 0; b < grid.cellCount(); ++b) {
      const Cell p = grid.cellAt(a), q = grid.cellAt(b);
      ASSERT_EQ(d.distance(p, q), std::abs(p.x - q.x) + std::abs(p.y - q.y))
          << "from (" << p.x << "," << p.y << ") to (" << q.x << "," << q.y << ")";
    }
}

TEST(Geodesic, GoesAroundAWall) {
  // 5x5, wall at x = 2 for y = 0..3; the only gap is (2, 4).
  w::Grid grid(5, 5);
  for (int y = 0; y <= 3; ++y) grid.setObstacle({2, y}, true);
  w::GeodesicDistances d(grid);
  EXPECT_EQ(d.distance({0, 0}, {4, 0}), 12);  // 4 down, 4 across, 4 up
  EXPECT_EQ(d.distance({4, 0}, {0, 0}), 12);  // symmetric
  EXPECT_EQ(d.distance({1, 3}, {3, 3}), 4);   // (1,3) (1,4) (2,4) (3,4) (3,3)
  EXPECT_EQ(d.distance({0, 4}, {4, 4}), 4);   // straight through the gap
  const auto& field = d.fieldTo({4, 0});
  EXPECT_EQ(field[grid.index({4, 0})], 0);
  EXPECT_EQ(field[grid.index({1, 0})], 11);
}

TEST(Geodesic, UnreachableAndObstacleCells) {
  // 5x3, a full wall at x = 2 splits the grid.
  w::Grid grid(5, 3);
  for (int y = 0; y < 3; ++y) grid.setObstacle({2, y}, true);
  w::GeodesicDistances d(grid);
  EXPECT_EQ(d.distance({0, 0}, {4, 0}), w::GeodesicDistances::kUnreachable);
  EXPECT_EQ(d.distance({4, 2}, {1, 1}), w::GeodesicDistances::kUnreachable);
  EXPECT_EQ(d.distance({0, 0}, {2, 1}), w::GeodesicDistances::kUnreachable);   // target is an obstacle
  EXPECT_EQ(d.distance({2, 1}, {0, 0}), w::GeodesicDistances::kUnreachable);   // source is an obstacle
  EXPECT_EQ(d.distance({0, 0}, {-1, 0}), w::GeodesicDistances::kUnreachable);  // outside
  EXPECT_EQ(d.distance({0, 0}, {1, 2}), 3);                                    // same side still works
  EXPECT_EQ(d.distance({3, 1}, {3, 1}), 0);
  EXPECT_EQ(d.fieldTo({0, 0})[grid.index({4, 0})], 0xFFFF);
}

TEST(Geodesic, BoundedCacheStillReturnsCorrectValues) {
  w::Grid grid(8, 6);
  for (int y = 1; y < 6; ++y) grid.setObstacle({4, y}, true);  // wall with a gap at the top
  w::GeodesicDistances bounded(grid, 2);
  w::GeodesicDistances unbounded(grid);
  const std::vector<Cell> targets{{0, 0}, {7, 5}, {3, 3}, {5, 2}, {0, 0}, {7, 5}, {1, 4}, {3, 3}};
  for (int round = 0; round < 3; ++round)
    for (Cell t : targets)
      for (int i = 0; i < grid.cellCount(); ++i) {
        const Cell from = grid.cellAt(i);
        ASSERT_EQ(bounded.distance(from, t), unbounded.distance(from, t));
      }
  EXPECT_EQ(bounded.distance({3, 5}, {5, 5}), 12);  // up 5, across 2 at y = 0, down 5
}

// ---- Rng ---------------------------------------------------------------------------------------------

TEST(Rng, SplitMix64MatchesTheReferenceSequence) {
  std::uint64_t state = 0;  // reference values of SplitMix64 seeded with 0
  EXPECT_EQ(w::splitMix64(state), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(w::splitMix64(state), 0x6E789E6AA1B965F4ULL);
  EXPECT_EQ(w::splitMix64(state), 0x06C45D188009454FULL);
}

TEST(Rng, SameSeedSameSequence) {
  w::Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const std::uint64_t x = a.next();
    ASSERT_EQ(x, b.next());
    differs |= (x != c.next());
  }
  EXPECT_TRUE(differs);
}

TEST(Rng, BelowStaysInRangeAndCoversIt) {
  w::Rng rng(7);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(rng.below(1), 0u);
  for (std::uint32_t n : {2u, 3u, 5u, 7u, 1000u, 0xFFFFFFFFu}) {
    for (int i = 0; i < 2000; ++i) ASSERT_LT(rng.below(n), n) << "n = " << n;
  }
  std::vector<int> hits(5, 0);
  for (int i = 0; i < 5000; ++i) ++hits[rng.below(5)];
  for (int h : hits) EXPECT_GT(h, 800);  // expected 1000 each
}

TEST(Rng, UniformIsInUnitInterval) {
  w::Rng rng(99);
  double sum = 0;
  for (int i = 0; i < 10000; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / 10000, 0.5, 0.02);
}

TEST(Rng, DeriveSeedDiffersPerStreamAndIsDeterministic) {
  std::set<std::uint64_t> seeds;
  for (std::uint64_t stream = 0; stream < 200; ++stream) seeds.insert(w::deriveSeed(7, stream));
  EXPECT_EQ(seeds.size(), 200u);
  EXPECT_EQ(w::deriveSeed(7, 3), w::deriveSeed(7, 3));
  EXPECT_NE(w::deriveSeed(7, 3), w::deriveSeed(8, 3));
  // Different streams give different sequences.
  w::Rng a(w::deriveSeed(7, 0)), b(w::deriveSeed(7, 1));
  EXPECT_NE(a.next(), b.next());
}

}  // namespace
