// `exact` returns the same coalition as `enumerate` (Algorithm 1): same groups, same score, same TSD, on
// seeded random instances that include tied groups, skipped evaders, zero weights and deliberate ties.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "print.hpp"
#include "pursuit/coordinator/coalition.hpp"
#include "pursuit/world/rng.hpp"

namespace proto = pursuit::protocol;
namespace c = pursuit::coordinator;
namespace w = pursuit::world;

namespace {

c::CoalitionProblem randomInstance(std::uint64_t seed) {
  w::Rng rng(seed);
  c::CoalitionProblem p;
  const bool ties = rng.below(3) == 0;  // a small grid and few skill values: many equal scores
  p.width = ties ? 3 + static_cast<int>(rng.below(3)) : 10 + static_cast<int>(rng.below(70));
  p.height = ties ? 3 + static_cast<int>(rng.below(3)) : 10 + static_cast<int>(rng.below(70));
  const double choices[] = {0.0, 1.0, 1.0, 2.0, 0.5};
  p.weights = {choices[rng.below(5)], choices[rng.below(5)], choices[rng.below(5)]};
  if (p.weights.sum() == 0) p.weights.dist = 1;
  const std::uint32_t pursuers = 1 + rng.below(9);
  for (std::uint32_t i = 0; i < pursuers; ++i) {
    const std::uint32_t ta = ties ? rng.below(2) * 2 : rng.below(12);
    const std::uint32_t ts = ta ? rng.below(ta + 1) : 0;
    // Ids are not in position order, nor dense.
    p.pursuers.push_back({3 * i + rng.below(3),
                          {static_cast<int>(rng.below(p.width)), static_cast<int>(rng.below(p.height))},
                          ts,
                          ta});
  }
  std::sort(p.pursuers.begin(), p.pursuers.end(), [](auto& a, auto& b) { return a.id < b.id; });
  for (std::size_t i = 1; i < p.pursuers.size(); ++i)  // keep ids unique
    p.pursuers[i].id = std::max(p.pursuers[i].id, p.pursuers[i - 1].id + 1);
  for (std::size_t i = p.pursuers.size(); i > 1; --i)  // input order is not id order
    std::swap(p.pursuers[i - 1], p.pursuers[rng.below(static_cast<std::uint32_t>(i))]);
  const std::uint32_t evaders = 1 + rng.below(4);
  for (std::uint32_t j = 0; j < evaders; ++j)
    p.evaders.push_back({100 + 7 * j,
                         {static_cast<int>(rng.below(p.width)), static_cast<int>(rng.below(p.height))},
                         1 + rng.below(4)});
  const auto selected = c::selectEvaders(p);
  const std::uint32_t tied = selected.empty() ? 0 : rng.below(5);
  for (std::uint32_t k = 0; k < tied; ++k) {
    const auto& e = selected[rng.below(static_cast<std::uint32_t>(selected.size()))];
    std::vector<std::uint32_t> ids;
    for (const auto& q : p.pursuers) ids.push_back(q.id);
    for (std::uint32_t i = 0; i < e.required; ++i)
      std::swap(ids[i], ids[i + rng.below(static_cast<std::uint32_t>(ids.size() - i))]);
    std::vector<std::uint32_t> members(ids.begin(), ids.begin() + e.required);
    std::sort(members.begin(), members.end());
    const bool duplicate = std::any_of(p.tying.begin(), p.tying.end(), [&](const proto::TyingEntry& t) {
      return t.evader == e.id && t.pursuers == members;
    });
    if (!duplicate) p.tying.push_back({e.id, members, ties ? 0.3 : rng.uniform()});
  }
  return p;
}

}  // namespace

TEST(ExactVsEnumerate, SameOptimumOnRandomInstances) {
  const auto exact = c::makeCoalitionSolver("exact");
  const auto enumerate = c::makeCoalitionSolver("enumerate");
  int with_tying = 0, with_skips = 0, with_ties = 0;
  for (std::uint64_t seed = 1; seed <= 3000; ++seed) {
    const c::CoalitionProblem p = randomInstance(seed);
    ASSERT_TRUE(c::validateProblem(p).ok()) << c::validateProblem(p).error().message;
    const auto a = exact->solve(p);
    const auto b = enumerate->solve(p);
    ASSERT_EQ(a.coalition.groups, b.coalition.groups) << "seed " << seed;
    ASSERT_EQ(a.coalition.score, b.coalition.score) << "seed " << seed;
    ASSERT_DOUBLE_EQ(a.coalition.tsd, b.coalition.tsd) << "seed " << seed;
    ASSERT_EQ(a.coalitions.exact, b.visited) << "seed " << seed;
    ASSERT_EQ(a.coalition.score, c::coalitionScore(p, a.coalition.groups));
    with_tying += !p.tying.empty();
    with_skips += c::selectEvaders(p).size() < p.evaders.size();
    with_ties += p.width <= 5;
  }
  // The generator really covers the cases it is meant to.
  EXPECT_GT(with_tying, 1000);
  EXPECT_GT(with_skips, 300);
  EXPECT_GT(with_ties, 700);
}

TEST(ExactVsEnumerate, AllEqualScoresPickLexicographicallySmallest) {
  c::CoalitionProblem p;
  p.width = p.height = 3;
  for (std::uint32_t i = 0; i < 6; ++i) p.pursuers.push_back({5 - i, {1, 1}, 0, 0});  // all alike
  p.evaders = {{1, {1, 1}, 2}, {0, {1, 1}, 3}};
  for (const char* name : {"exact", "enumerate"}) {
    const auto s = c::makeCoalitionSolver(name)->solve(p);
    ASSERT_EQ(s.coalition.groups.size(), 2u);
    EXPECT_EQ(s.coalition.groups[0].pursuers, (std::vector<std::uint32_t>{0, 1, 2})) << name;
    EXPECT_EQ(s.coalition.groups[1].pursuers, (std::vector<std::uint32_t>{3, 4})) << name;
  }
}
