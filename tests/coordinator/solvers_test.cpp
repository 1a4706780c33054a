// The solvers on the worked example of DESIGN §4, the AGR baseline, evader selection and validation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "print.hpp"
#include "pursuit/coordinator/coalition.hpp"

namespace c = pursuit::coordinator;

namespace {

c::CoalitionProblem workedExample() {
  c::CoalitionProblem p;
  p.pursuers = {{0, {2, 3}, 3, 4},    {1, {10, 70}, 0, 0}, {2, {40, 40}, 1, 5}, {3, {79, 0}, 2, 2},
                {4, {20, 20}, 5, 10}, {5, {60, 15}, 0, 3}, {6, {33, 61}, 4, 6}, {7, {70, 70}, 1, 1},
                {8, {5, 45}, 0, 0},   {9, {50, 50}, 2, 7}};
  p.evaders = {{0, {15, 15}, 4}, {1, {65, 60}, 4}};
  return p;
}

std::vector<c::Group> groups(
    std::initializer_list<std::pair<std::uint32_t, std::vector<std::uint32_t>>> list) {
  std::vector<c::Group> out;
  for (const auto& [e, m] : list) out.push_back({e, m});
  return out;
}

}  // namespace

TEST(WorkedExample, WithoutTying) {
  for (const char* name : {"exact", "enumerate"}) {
    const auto s = c::makeCoalitionSolver(name)->solve(workedExample());
    EXPECT_EQ(s.coalition.groups, groups({{0, {0, 2, 4, 8}}, {1, {3, 6, 7, 9}}})) << name;
    EXPECT_NEAR(s.coalition.tsd, 0.440907, 5e-7) << name;
    EXPECT_EQ(s.coalitions.exact, 3150u);
  }
  EXPECT_EQ(c::makeCoalitionSolver("enumerate")->solve(workedExample()).visited, 3150u);
}

TEST(WorkedExample, WithTying) {
  c::CoalitionProblem p = workedExample();
  p.tying = {{1, {5, 6, 7, 9}, 0.5}};
  for (const char* name : {"exact", "enumerate"}) {
    const auto s = c::makeCoalitionSolver(name)->solve(p);
    EXPECT_EQ(s.coalition.groups, groups({{0, {0, 2, 3, 4}}, {1, {5, 6, 7, 9}}})) << name;
    EXPECT_NEAR(s.coalition.tsd, 0.517611, 5e-7) << name;
  }
  // The groups' own TSD: 0.443627 and 0.591594.
  EXPECT_NEAR(c::coalitionTaskSkillDegree(p, groups({{0, {0, 2, 3, 4}}})), 0.443627, 5e-7);
  EXPECT_NEAR(c::coalitionTaskSkillDegree(p, groups({{1, {5, 6, 7, 9}}})), 0.591594, 5e-7);
}

TEST(Agr, NearestEvaderWithFreeSlotInIdOrder) {
  const auto s = c::makeCoalitionSolver("agr")->solve(workedExample());
  // Distances to (e0, e1): 0: 17.7/85.0 → e0; 1: 55.2/55.9 → e0; 2: 35.4/32.0 → e1; 3: 65.7/61.6 → e1;
  // 4: 7.1/60.2 → e0; 5: 45.0/45.3 → e0 (now full); 6: 49.4/32.0 → e1; 7: 77.8/11.2 → e1 (now full); 8, 9
  // out.
  EXPECT_EQ(s.coalition.groups, groups({{0, {0, 1, 4, 5}}, {1, {2, 3, 6, 7}}}));
}

TEST(Agr, TieGoesToLowerEvaderIdAndSurplusStaysOut) {
  c::CoalitionProblem p;
  p.width = p.height = 11;
  p.pursuers = {{0, {5, 5}, 0, 0}, {1, {0, 0}, 0, 0}, {2, {10, 10}, 0, 0}};
  p.evaders = {{7, {5, 8}, 1}, {3, {5, 2}, 1}};  // both at distance 3 from pursuer 0
  const auto s = c::makeCoalitionSolver("agr")->solve(p);
  // 0 ties → the lower id 3; 1 is nearer to 3, which is full, so it joins 7; 2 finds no free slot.
  EXPECT_EQ(s.coalition.groups, groups({{3, {0}}, {7, {1}}}));
}

TEST(Selection, SkipsEvaderThatDoesNotFitAndTriesTheNext) {
  c::CoalitionProblem p;
  p.pursuers = {
      {0, {0, 0}, 0, 0}, {1, {1, 0}, 0, 0}, {2, {2, 0}, 0, 0}, {3, {3, 0}, 0, 0}, {4, {4, 0}, 0, 0}};
  p.evaders = {{10, {5, 5}, 3}, {11, {6, 6}, 3}, {12, {7, 7}, 2}};
  const auto selected = c::selectEvaders(p);
  ASSERT_EQ(selected.size(), 2u);
  EXPECT_EQ(selected[0].id, 10u);
  EXPECT_EQ(selected[1].id, 12u);
  for (const char* name : {"exact", "enumerate", "agr"}) {
    const auto s = c::makeCoalitionSolver(name)->solve(p);
    ASSERT_EQ(s.coalition.groups.size(), 2u) << name;
    EXPECT_EQ(s.coalition.groups[1].evader, 12u) << name;
    EXPECT_EQ(s.coalitions.exact, 10u) << name;  // C(5,3)·C(2,2)
  }
}

TEST(Solvers, NoEvaderFitsGivesEmptyCoalition) {
  c::CoalitionProblem p;
  p.pursuers = {{0, {0, 0}, 0, 0}};
  p.evaders = {{1, {3, 3}, 2}};
  for (const char* name : {"exact", "enumerate", "agr"}) {
    const auto s = c::makeCoalitionSolver(name)->solve(p);
    EXPECT_TRUE(s.coalition.groups.empty()) << name;
    EXPECT_EQ(s.coalition.tsd, 0.0) << name;
  }
}

TEST(Solvers, UnknownNameGivesNull) { EXPECT_EQ(c::makeCoalitionSolver("greedy"), nullptr); }

TEST(Validation, NamesTheBadField) {
  auto expectError = [](c::CoalitionProblem p, const std::string& needle) {
    const pursuit::Status valid = c::validateProblem(p);
    ASSERT_FALSE(valid.ok()) << needle;
    EXPECT_NE(valid.error().message.find(needle), std::string::npos) << valid.error().message;
  };
  EXPECT_TRUE(c::validateProblem(workedExample()).ok());
  auto p = workedExample();
  p.pursuers[3].id = 2;
  expectError(p, "pursuers[3].id");
  p = workedExample();
  p.pursuers[1].tasks_achieved = 5;
  expectError(p, "pursuers[1].tasks_achieved");
  p = workedExample();
  p.pursuers[0].pos = {80, 3};
  expectError(p, "pursuers[0]");
  p = workedExample();
  p.evaders[1].pos = {-1, 0};
  expectError(p, "evaders[1]");
  p = workedExample();
  p.evaders[1].id = 0;
  expectError(p, "evaders[1].id");
  p = workedExample();
  p.evaders[0].required = 0;
  expectError(p, "evaders[0].required");
  p = workedExample();
  p.tying = {{1, {5, 6, 7}, 0.5}};
  expectError(p, "tying[0].pursuers");
  p.tying = {{1, {5, 6, 7, 42}, 0.5}};
  expectError(p, "unknown pursuer id 42");
  p.tying = {{9, {5, 6, 7, 8}, 0.5}};
  expectError(p, "tying[0].evader");
  p.tying = {{1, {5, 6, 7, 8}, 1.5}};
  expectError(p, "tying[0].value");
  p.tying = {{1, {5, 6, 6, 8}, 0.5}};
  expectError(p, "twice");
  p.tying = {{1, {5, 6, 7, 8}, 0.5}, {1, {8, 7, 6, 5}, 0.2}};
  expectError(p, "tying[1]");
  p = workedExample();
  p.weights = {0, 0, 0};
  expectError(p, "weights");
  p.weights = {-1, 1, 1};
  expectError(p, "weights.omega");
}

// The integer score that chooses the coalition and the TSD of eq. (5) are one formula (DESIGN §4): on random
// instances, with and without Tying, every coalition's score is the sum of its groups' TSD in units of
// 1e-9, up to the rounding of each of its terms (one per member and one per tied group).
TEST(Score, IsTheSumOfTheGroupsTaskSkillDegree) {
  std::mt19937_64 rng(20261214);
  auto uniform = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  for (int instance = 0; instance < 2000; ++instance) {
    c::CoalitionProblem p;
    p.width = uniform(1, 90);
    p.height = uniform(1, 90);
    p.weights = {uniform(0, 4) * 0.5, uniform(0, 4) * 0.5, uniform(1, 4) * 0.5};
    const int pursuers = uniform(2, 9);
    for (int i = 0; i < pursuers; ++i) {
      const auto affected = static_cast<std::uint32_t>(uniform(0, 6));
      p.pursuers.push_back({static_cast<std::uint32_t>(i * 3),
                            {uniform(0, p.width - 1), uniform(0, p.height - 1)},
                            static_cast<std::uint32_t>(uniform(0, static_cast<int>(affected))),
                            affected});
    }
    const auto psi = static_cast<std::uint32_t>(uniform(1, pursuers / 2));
    p.evaders = {{5, {uniform(0, p.width - 1), uniform(0, p.height - 1)}, psi},
                 {9, {uniform(0, p.width - 1), uniform(0, p.height - 1)}, psi}};
    if (instance % 3 == 0) p.pursuers[0].pos = p.evaders[0].pos;  // a pursuer on the evader's cell
    std::vector<std::uint32_t> ids;
    for (const auto& q : p.pursuers) ids.push_back(q.id);
    std::shuffle(ids.begin(), ids.end(), rng);
    std::vector<c::Group> g = {{5, {ids.begin(), ids.begin() + psi}},
                               {9, {ids.begin() + psi, ids.begin() + 2 * psi}}};
    for (auto& group : g) std::sort(group.pursuers.begin(), group.pursuers.end());
    if (instance % 2 == 0) p.tying.push_back({9, g[1].pursuers, uniform(0, 10) / 10.0});
    ASSERT_TRUE(c::validateProblem(p).ok()) << c::validateProblem(p).error().message;
    const double tsd_sum = c::coalitionTaskSkillDegree(p, g) * static_cast<double>(g.size());
    ASSERT_TRUE(std::isfinite(tsd_sum)) << "grid " << p.width << "x" << p.height;
    const double terms = 2.0 * psi + 1;
    EXPECT_NEAR(static_cast<double>(c::coalitionScore(p, g)) * 1e-9, tsd_sum, (terms * 0.5 + 1) * 1e-9)
        << "instance " << instance << ", grid " << p.width << "x" << p.height;
  }
}

// A 1 × 1 grid (D_max = 0) has every pursuer on the evader's cell: DistScore is 1, not 0/0, in the score
// and in the TSD alike, and the solvers agree.
TEST(Score, OneByOneGridHasNoZeroOverZero) {
  c::CoalitionProblem p;
  p.width = p.height = 1;
  p.pursuers = {{0, {0, 0}, 1, 2}, {1, {0, 0}, 0, 0}};
  p.evaders = {{7, {0, 0}, 2}};
  ASSERT_TRUE(c::validateProblem(p).ok());
  for (const char* name : {"exact", "enumerate"}) {
    const auto s = c::makeCoalitionSolver(name)->solve(p);
    ASSERT_EQ(s.coalition.groups.size(), 1u) << name;
    // TSD = (η1 · (0.5 + 0.1) / 2 + η2 · 1 + η3 · 0) / 3
    EXPECT_NEAR(s.coalition.tsd, (0.3 + 1.0) / 3.0, 1e-12) << name;
    EXPECT_EQ(s.coalition.score, c::coalitionScore(p, s.coalition.groups)) << name;
    EXPECT_NEAR(static_cast<double>(s.coalition.score) * 1e-9, s.coalition.tsd, 2e-9) << name;
  }
}
