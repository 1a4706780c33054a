// The goal-directed distance searches (world/geodesic.hpp, world/src/target_search.hpp) against plain
// breadth-first fields: the same exact values in any order of queries, within the memory budget, on grids
// beyond the 16-bit fields.
#include <gtest/gtest.h>

#include <algorithm>
#include <deque>
#include <vector>

#include "pursuit/world/geodesic.hpp"
#include "pursuit/world/rng.hpp"

namespace w = pursuit::world;
using w::Cell;

namespace {

w::Grid randomGrid(int width, int height, double share, std::uint64_t seed) {
  w::Grid grid(width, height);
  w::Rng rng(seed);
  for (int i = 0; i < grid.cellCount(); ++i)
    if (rng.uniform() < share) grid.setObstacle(grid.cellAt(i), true);
  return grid;
}

// Distances from every cell to `target` by a plain breadth-first search (-1: unreachable or an obstacle).
std::vector<int> breadthFirst(const w::Grid& grid, Cell target) {
  std::vector<int> d(static_cast<std::size_t>(grid.cellCount()), -1);
  if (grid.isObstacle(target)) return d;
  std::deque<Cell> queue{target};
  d[grid.index(target)] = 0;
  while (!queue.empty()) {
    const Cell c = queue.front();
    queue.pop_front();
    for (Cell n : w::neighbours(c))
      if (!grid.isObstacle(n) && d[grid.index(n)] < 0) {
        d[grid.index(n)] = d[grid.index(c)] + 1;
        queue.push_back(n);
      }
  }
  return d;
}

int expected(const std::vector<int>& field, const w::Grid& grid, Cell from) {
  const int d = grid.isObstacle(from) ? -1 : field[grid.index(from)];
  return d < 0 ? w::GeodesicDistances::kUnreachable : d;
}

}  // namespace

TEST(GeodesicSearch, EqualsBreadthFirstInAnyOrderOfQueries) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const w::Grid grid = randomGrid(37, 29, 0.25, seed);  // walls enough for detours and closed pockets
    w::GeodesicDistances d(grid);
    w::Rng rng(seed * 101);
    std::vector<Cell> targets;
    for (int k = 0; k < 12; ++k)
      targets.push_back(grid.cellAt(static_cast<int>(rng.below(grid.cellCount()))));
    std::vector<std::vector<int>> fields;
    for (Cell t : targets) fields.push_back(breadthFirst(grid, t));
    // Interleaved queries: each search resumes towards a new cell many times.
    for (int q = 0; q < 20000; ++q) {
      const std::size_t k = rng.below(static_cast<std::uint32_t>(targets.size()));
      const Cell from = grid.cellAt(static_cast<int>(rng.below(grid.cellCount())));
      ASSERT_EQ(d.distance(from, targets[k]), expected(fields[k], grid, from))
          << "seed " << seed << " from (" << from.x << "," << from.y << ") to (" << targets[k].x << ","
          << targets[k].y << ")";
    }
    EXPECT_GT(d.searchedTargets(), 0u);
  }
}

TEST(GeodesicSearch, ABudgetOfOneSearchStillAnswersExactly) {
  const w::Grid grid = randomGrid(30, 30, 0.2, 9);
  w::GeodesicDistances tight(grid, 0, 1);  // every new target drops the others' searches
  w::GeodesicDistances few(grid, 3);       // three targets at most
  w::Rng rng(5);
  for (int q = 0; q < 3000; ++q) {
    const Cell to = grid.cellAt(static_cast<int>(rng.below(grid.cellCount())));
    const Cell from = grid.cellAt(static_cast<int>(rng.below(grid.cellCount())));
    const int want = expected(breadthFirst(grid, to), grid, from);
    ASSERT_EQ(tight.distance(from, to), want);
    ASSERT_EQ(few.distance(from, to), want);
    ASSERT_LE(few.searchedTargets(), 3u);
    ASSERT_EQ(tight.searchedTargets(), 1u);
  }
}

TEST(GeodesicSearch, MemoryStaysWithinTheBudget) {
  const w::Grid grid = randomGrid(200, 200, 0.08, 4);
  constexpr std::size_t kBudget = 2u << 20;
  w::GeodesicDistances d(grid, 0, kBudget);
  w::Rng rng(8);
  for (int q = 0; q < 400; ++q) {
    const Cell to = grid.cellAt(static_cast<int>(rng.below(grid.cellCount())));
    const Cell from = grid.cellAt(static_cast<int>(rng.below(grid.cellCount())));
    d.distance(from, to);
    // One search may exceed the budget alone (it is always kept); with two or more, they fit.
    if (d.searchedTargets() > 1) {
      ASSERT_LE(d.searchBytes(), kBudget);
    }
  }
}

TEST(GeodesicSearch, DistancesBeyondSixteenBits) {
  // A serpentine of 400 × 400 cells: the far end of its path is more than 65,535 cells away.
  const int n = 400;
  w::Grid grid(n, n);
  for (int y = 1; y < n; y += 2)
    for (int x = 0; x < n; ++x)
      if (x != ((y / 2) % 2 == 0 ? n - 1 : 0)) grid.setObstacle({x, y}, true);
  w::GeodesicDistances d(grid);
  const Cell start{0, 0};
  const std::vector<int> field = breadthFirst(grid, start);
  const int far = static_cast<int>(std::max_element(field.begin(), field.end()) - field.begin());
  ASSERT_GT(field[far], 65535);
  EXPECT_EQ(d.distance(grid.cellAt(far), start), field[far]);
  EXPECT_EQ(d.distance({5, 0}, start), 5);
}
