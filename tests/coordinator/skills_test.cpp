// The equations of DESIGN §4 against hand-computed values.
#include "pursuit/coordinator/skills.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "pursuit/coordinator/tying_table.hpp"

namespace c = pursuit::coordinator;

TEST(ProcessingDegree, IsRatioWithFloorAndDefault) {
  EXPECT_DOUBLE_EQ(c::pursuerProcessingDegree(0, 0), 0.1);  // ta = 0
  EXPECT_DOUBLE_EQ(c::pursuerProcessingDegree(3, 4), 0.75);
  EXPECT_DOUBLE_EQ(c::pursuerProcessingDegree(0, 3), 0.1);   // floor
  EXPECT_DOUBLE_EQ(c::pursuerProcessingDegree(1, 20), 0.1);  // 0.05 → floor
  EXPECT_DOUBLE_EQ(c::pursuerProcessingDegree(2, 2), 1.0);
}

TEST(TaskProcessingDegree, IsMeanOfMembers) {  // eq. (1)
  const std::vector<double> omegas{0.75, 0.2, 1.0, 0.5};
  EXPECT_DOUBLE_EQ(c::taskProcessingDegree(omegas), (0.75 + 0.2 + 1.0 + 0.5) / 4);
  EXPECT_DOUBLE_EQ(c::taskProcessingDegree({}), 0.0);
}

TEST(AverageGoalDistance, IsMeanEuclidean) {  // eq. (2)
  const std::vector<c::Cell> members{{0, 0}, {3, 4}, {6, 8}};
  EXPECT_DOUBLE_EQ(c::averageGoalDistance(members, {0, 0}), (0 + 5 + 10) / 3.0);
  EXPECT_DOUBLE_EQ(c::goalDistanceScore(5.0, 10.0), 0.5);
  EXPECT_DOUBLE_EQ(c::goalDistanceScore(0.0, 10.0), 1.0);
}

TEST(TaskAcquaintance, FirstCaptureSetsY2ThenAddsY1UpToOne) {  // eq. (3)
  EXPECT_DOUBLE_EQ(c::updatedTaskAcquaintance(0.0, 0.1, 0.3), 0.3);
  EXPECT_DOUBLE_EQ(c::updatedTaskAcquaintance(0.3, 0.1, 0.3), 0.4);
  EXPECT_DOUBLE_EQ(c::updatedTaskAcquaintance(0.95, 0.1, 0.3), 1.0);
  EXPECT_DOUBLE_EQ(c::updatedTaskAcquaintance(1.0, 0.1, 0.3), 1.0);
}

TEST(TaskSkillDegree, IsWeightedMean) {  // eq. (5)
  EXPECT_DOUBLE_EQ(c::taskSkillDegree(0.6, 0.9, 0.3, {1, 1, 1}), 0.6);
  EXPECT_DOUBLE_EQ(c::taskSkillDegree(0.6, 0.9, 0.3, {2, 1, 0}), (1.2 + 0.9) / 3);
}

TEST(CoalitionCount, MatchesEquationFour) {  // eq. (4)
  const std::vector<std::uint32_t> two_fours{4, 4};
  EXPECT_EQ(c::coalitionCount(10, two_fours).exact, 3150u);  // C(10,4)·C(6,4)
  EXPECT_NEAR(c::coalitionCount(10, two_fours).log10, std::log10(3150.0), 1e-12);
  const std::vector<std::uint32_t> one{3};
  EXPECT_EQ(c::coalitionCount(5, one).exact, 10u);
  EXPECT_EQ(c::coalitionCount(7, {}).exact, 1u);
  const std::vector<std::uint32_t> mixed{1, 2, 3};  // 8!/(2!·1!·2!·3!) = 1680
  EXPECT_EQ(c::coalitionCount(8, mixed).exact, 1680u);
  std::vector<std::uint32_t> many(250, 4);
  const auto huge = c::coalitionCount(1000, many);
  EXPECT_FALSE(huge.fits_uint64);
  EXPECT_GT(huge.log10, 2000.0);
  EXPECT_TRUE(std::isfinite(huge.log10));
}

TEST(ScoreUnits, RoundToNanoUnits) {
  EXPECT_EQ(c::toScoreUnits(0.5176105449795461), 517610545);
  EXPECT_EQ(c::toScoreUnits(1e-10), 0);
  EXPECT_EQ(c::toScoreUnits(-0.25), -250000000);
}

TEST(TyingTable, RemembersExactMemberSetsPerEvader) {
  c::TyingTable table(0.1, 0.3);
  EXPECT_EQ(table.value(1, {5, 6, 7, 9}), 0.0);
  table.recordCapture(1, {9, 7, 6, 5});
  EXPECT_DOUBLE_EQ(table.value(1, {5, 6, 7, 9}), 0.3);
  table.recordCapture(1, {5, 6, 7, 9});
  EXPECT_DOUBLE_EQ(table.value(1, {6, 5, 9, 7}), 0.4);
  EXPECT_EQ(table.value(0, {5, 6, 7, 9}), 0.0);  // another task
  EXPECT_EQ(table.value(1, {5, 6, 7, 8}), 0.0);  // another group
  ASSERT_EQ(table.entries().size(), 1u);
  EXPECT_EQ(table.entries()[0].pursuers, (std::vector<std::uint32_t>{5, 6, 7, 9}));
}
