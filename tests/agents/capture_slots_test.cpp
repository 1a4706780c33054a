// Capture slots (DESIGN §6): the evader's free neighbours and their assignment within a group.
#include "pursuit/agents/capture_slots.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <ostream>
#include <vector>

#include "../world/print.hpp"

namespace {
namespace w = pursuit::world;
namespace ag = pursuit::agents;
using w::Cell;
using Cells = std::vector<Cell>;

// ---- captureSlots ----------------------------------------------------------------------------------

TEST(CaptureSlots, InTheOpenAllFourInOrderNorthEastSouthWest) {
  const w::Grid grid(5, 5);
  EXPECT_EQ(ag::captureSlots(grid, {2, 2}), (Cells{{2, 1}, {3, 2}, {2, 3}, {1, 2}}));
}

TEST(CaptureSlots, AgainstAWallThree) {
  const w::Grid grid(5, 5);
  EXPECT_EQ(ag::captureSlots(grid, {2, 0}), (Cells{{3, 0}, {2, 1}, {1, 0}}));  // no north
  EXPECT_EQ(ag::captureSlots(grid, {4, 2}), (Cells{{4, 1}, {4, 3}, {3, 2}}));  // no east
}

TEST(CaptureSlots, InACornerTwo) {
  const w::Grid grid(5, 5);
  EXPECT_EQ(ag::captureSlots(grid, {0, 0}), (Cells{{1, 0}, {0, 1}}));
  EXPECT_EQ(ag::captureSlots(grid, {4, 4}), (Cells{{4, 3}, {3, 4}}));
}

TEST(CaptureSlots, ObstaclesAreNotSlots) {
  w::Grid grid(5, 5);
  grid.setObstacle({2, 1}, true);
  grid.setObstacle({1, 2}, true);
  EXPECT_EQ(ag::captureSlots(grid, {2, 2}), (Cells{{3, 2}, {2, 3}}));
  const w::Grid single(1, 1);
  EXPECT_TRUE(ag::captureSlots(single, {0, 0}).empty());
}

// ---- assignCaptureSlots ------------------------------------------------------------------------------

TEST(AssignCaptureSlots, MinimizesTheTotalDistanceNotEachMembersOwn) {
  // 4x4 open, evader (1,1); slots N (1,0), E (2,1), S (1,2), W (0,1).
  // Member 0 at (2,2): N 3, E 1, S 1, W 3.  Member 1 at (3,1): N 3, E 1, S 3, W 3.
  // Member 0 taking E first (its first nearest) would leave member 1 at 3: total 4.
  // The optimum is member 0 -> S, member 1 -> E: total 2.
  const w::Grid grid(4, 4);
  w::GeodesicDistances distances(grid);
  const Cells slots = ag::captureSlots(grid, {1, 1});
  const Cells members{{2, 2}, {3, 1}};
  EXPECT_EQ(ag::assignCaptureSlots(members, slots, distances), (std::vector<int>{2, 1}));
}

TEST(AssignCaptureSlots, UsesGeodesicDistances) {
  // 4x4, evader (1,1), obstacle at (2,0). Member 0 at (3,0): geodesic N (1,0) 4 (round by (2,1)), E 2,
  // S 4, W 4; Manhattan would make N and E tie at 2. Member 1 at (1,3): N 3, E 3, S 1, W 3.
  // Geodesic optimum: 0 -> E, 1 -> S (total 3); by Manhattan the first optimum would be 0 -> N.
  w::Grid grid(4, 4);
  grid.setObstacle({2, 0}, true);
  w::GeodesicDistances distances(grid);
  const Cells slots = ag::captureSlots(grid, {1, 1});
  ASSERT_EQ(slots, (Cells{{1, 0}, {2, 1}, {1, 2}, {0, 1}}));
  EXPECT_EQ(distances.distance({3, 0}, {1, 0}), 4);
  EXPECT_EQ(ag::assignCaptureSlots(Cells{{3, 0}}, slots, distances), (std::vector<int>{1}));
  EXPECT_EQ(ag::assignCaptureSlots(Cells{{3, 0}, {1, 3}}, slots, distances), (std::vector<int>{1, 2}));
}

TEST(AssignCaptureSlots, TiesGoToTheFirstAssignmentInMemberSlotOrder) {
  // 4x4, evader (1,1). Member 0 at (3,0): N 2, E 2, S 4, W 4. Member 1 at (0,3): N 4, E 4, S 2, W 2.
  // Four assignments reach the optimum 4; the first is member 0 -> N (slot 0), member 1 -> S (slot 2).
  const w::Grid grid(4, 4);
  w::GeodesicDistances distances(grid);
  const Cells slots = ag::captureSlots(grid, {1, 1});
  EXPECT_EQ(ag::assignCaptureSlots(Cells{{3, 0}, {0, 3}}, slots, distances), (std::vector<int>{0, 2}));
  // Two members on the same cell and one slot: the first one gets it.
  const Cells corner = {{1, 0}};
  EXPECT_EQ(ag::assignCaptureSlots(Cells{{3, 3}, {3, 3}}, corner, distances), (std::vector<int>{0, -1}));
}

TEST(AssignCaptureSlots, SurplusMembersGetMinusOne) {
  // 4x4, evader in the corner (0,0): slots (1,0) and (0,1).
  // Member 0 (3,3): 5, 5.  Member 1 (2,0): 1, 3.  Member 2 (0,2): 3, 1.  Member 3 (3,0): 2, 4.
  // Best: 1 -> (1,0), 2 -> (0,1), total 2; members 0 and 3 go without.
  const w::Grid grid(4, 4);
  w::GeodesicDistances distances(grid);
  const Cells slots = ag::captureSlots(grid, {0, 0});
  const Cells members{{3, 3}, {2, 0}, {0, 2}, {3, 0}};
  const std::vector<int> assignment = ag::assignCaptureSlots(members, slots, distances);
  EXPECT_EQ(assignment, (std::vector<int>{-1, 0, 1, -1}));
  EXPECT_EQ(std::count(assignment.begin(), assignment.end(), -1), 2);
}

TEST(AssignCaptureSlots, FiveMembersFourSlotsExactlyOneWithout) {
  const w::Grid grid(7, 7);
  w::GeodesicDistances distances(grid);
  const Cells slots = ag::captureSlots(grid, {3, 3});
  // Four members next to their slot and one far away: the far one is the surplus.
  const Cells members{{3, 0}, {6, 3}, {3, 6}, {0, 3}, {6, 6}};
  EXPECT_EQ(ag::assignCaptureSlots(members, slots, distances), (std::vector<int>{0, 1, 2, 3, -1}));
  // Fewer members than slots: everybody gets a distinct slot.
  const std::vector<int> two = ag::assignCaptureSlots(Cells{{6, 6}, {0, 0}}, slots, distances);
  ASSERT_EQ(two.size(), 2u);
  EXPECT_GE(two[0], 0);
  EXPECT_GE(two[1], 0);
  EXPECT_NE(two[0], two[1]);
  // (6,6): E and S at 5; (0,0): N and W at 5. First optimum: 0 -> E (1), 1 -> N (0).
  EXPECT_EQ(two, (std::vector<int>{1, 0}));
}

// ---- captureTarget -----------------------------------------------------------------------------------

TEST(CaptureTarget, MembersWithASlotGetTheirSlot) {
  const w::Grid grid(4, 4);
  w::GeodesicDistances distances(grid);
  const Cells members{{3, 3}, {2, 0}, {0, 2}, {3, 0}};  // as in SurplusMembersGetMinusOne
  for (int m : {1, 2}) {
    const auto target = ag::captureTarget(members, m, {0, 0}, distances);
    ASSERT_TRUE(target.has_value());
    EXPECT_EQ(target->slot, m == 1 ? (Cell{1, 0}) : (Cell{0, 1}));
    EXPECT_FALSE(target->spare);
  }
}

TEST(CaptureTarget, MemberWithoutASlotHeadsForTheNearestSlot) {
  const w::Grid grid(4, 4);
  w::GeodesicDistances distances(grid);
  const Cells members{{3, 3}, {2, 0}, {0, 2}, {3, 0}};
  const auto spareSlot = [&](const Cells& cells, int m) {
    const auto target = ag::captureTarget(cells, m, {0, 0}, distances);
    EXPECT_TRUE(target.has_value() && target->spare) << "member " << m;
    return target ? target->slot : Cell{-1, -1};
  };
  EXPECT_EQ(spareSlot(members, 3), (Cell{1, 0}));  // 2 vs 4
  EXPECT_EQ(spareSlot(members, 0), (Cell{1, 0}));  // 5 vs 5: the first slot
  const Cells others{{3, 3}, {2, 0}, {0, 2}, {0, 3}};
  EXPECT_EQ(spareSlot(others, 3), (Cell{0, 1}));  // (0,3): 4 vs 2
}

TEST(CaptureTarget, NoFreeNeighbourGivesNothing) {
  w::Grid grid(3, 3);
  for (Cell c : w::neighbours({1, 1})) grid.setObstacle(c, true);
  w::GeodesicDistances distances(grid);
  EXPECT_FALSE(ag::captureTarget(Cells{{0, 0}}, 0, {1, 1}, distances).has_value());
}

}  // namespace
