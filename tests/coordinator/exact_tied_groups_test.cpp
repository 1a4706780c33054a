// `exact` with many tied groups: its branch and bound returns the optimum with the tie rule of DESIGN §4 —
// the same coalition as `enumerate` and as a brute force over every coalition — on small random instances
// with overlapping, repeated and shared tied groups, and on a large instance it solves few assignments.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>

#include "print.hpp"
#include "pursuit/coordinator/coalition.hpp"
#include "pursuit/world/rng.hpp"

namespace proto = pursuit::protocol;
namespace c = pursuit::coordinator;
namespace w = pursuit::world;

namespace {

std::uint32_t below(w::Rng& rng, std::size_t n) { return rng.below(static_cast<std::uint32_t>(n)); }

std::vector<c::PursuerInput> randomPursuers(w::Rng& rng, int width, int height, bool ties) {
  std::vector<c::PursuerInput> pursuers;
  const std::uint32_t count = 6 + rng.below(5);
  std::uint32_t id = rng.below(3);
  for (std::uint32_t i = 0; i < count; ++i, id += 1 + rng.below(3)) {  // ids neither dense nor from 0
    const std::uint32_t ta = ties ? rng.below(2) * 2 : rng.below(12);
    pursuers.push_back({id,
                        {static_cast<int>(below(rng, width)), static_cast<int>(below(rng, height))},
                        ta ? rng.below(ta + 1) : 0,
                        ta});
  }
  for (std::size_t i = pursuers.size(); i > 1; --i) std::swap(pursuers[i - 1], pursuers[below(rng, i)]);
  return pursuers;
}

// The `required` pursuers nearest `e`: a group that is cheap to form, so its bonus competes with others.
std::vector<std::uint32_t> nearestMembers(const c::CoalitionProblem& p, const c::EvaderInput& e) {
  std::vector<c::PursuerInput> by_distance = p.pursuers;
  auto distance = [&](const c::PursuerInput& q) { return std::hypot(q.pos.x - e.pos.x, q.pos.y - e.pos.y); };
  std::stable_sort(by_distance.begin(), by_distance.end(),
                   [&](const auto& a, const auto& b) { return distance(a) < distance(b); });
  std::vector<std::uint32_t> members;
  for (std::uint32_t k = 0; k < e.required; ++k) members.push_back(by_distance[k].id);
  return members;
}

// Members for a tied group of `e`: random, the nearest, the members of a tied group of the same size (of
// another evader, or a duplicate that the caller retries), or those with one member swapped.
std::vector<std::uint32_t> tiedMembers(w::Rng& rng, const c::CoalitionProblem& p, const c::EvaderInput& e) {
  std::vector<const proto::TyingEntry*> same_size;
  for (const auto& t : p.tying)
    if (t.pursuers.size() == e.required) same_size.push_back(&t);
  std::vector<std::uint32_t> ids;
  for (const auto& q : p.pursuers) ids.push_back(q.id);
  std::vector<std::uint32_t> members;
  const std::uint32_t kind = rng.below(4);
  if (kind == 1) {
    members = nearestMembers(p, e);
  } else if (kind >= 2 && !same_size.empty()) {
    members = same_size[below(rng, same_size.size())]->pursuers;
    if (kind == 3) {  // overlapping: one member replaced by a pursuer outside the group
      std::vector<std::uint32_t> outside;
      for (std::uint32_t id : ids)
        if (std::find(members.begin(), members.end(), id) == members.end()) outside.push_back(id);
      if (!outside.empty()) members[below(rng, members.size())] = outside[below(rng, outside.size())];
    }
  } else {
    for (std::uint32_t k = 0; k < e.required; ++k) std::swap(ids[k], ids[k + below(rng, ids.size() - k)]);
    members.assign(ids.begin(), ids.begin() + e.required);
  }
  std::sort(members.begin(), members.end());
  return members;
}

c::CoalitionProblem smallInstance(std::uint64_t seed) {
  w::Rng rng(seed);
  c::CoalitionProblem p;
  // A small grid and few skill values give many equal scores; `alike` pursuers share two cells and one ω,
  // so whole coalitions tie, and the tie rule decides between tied groups of equal value.
  const std::uint32_t mode = rng.below(4);
  const bool alike = mode == 0, ties = mode <= 1;
  p.width = alike ? 2 : ties ? 3 + static_cast<int>(rng.below(3)) : 10 + static_cast<int>(rng.below(70));
  p.height = alike ? 1 : ties ? 3 + static_cast<int>(rng.below(3)) : 10 + static_cast<int>(rng.below(70));
  const double weights[] = {0.0, 1.0, 1.0, 2.0, 0.5};
  p.weights = {weights[rng.below(5)], weights[rng.below(5)], weights[rng.below(4) + 1]};
  if (p.weights.sum() == 0) p.weights.dist = 1;
  p.pursuers = randomPursuers(rng, p.width, p.height, ties);
  if (alike)
    for (auto& q : p.pursuers) q.tasks_achieved = q.tasks_affected = 0;
  const std::uint32_t evaders = 1 + rng.below(3);
  for (std::uint32_t j = 0; j < evaders; ++j)
    p.evaders.push_back({50 - 7 * j,
                         {static_cast<int>(below(rng, p.width)), static_cast<int>(below(rng, p.height))},
                         1 + rng.below(4)});
  const auto selected = c::selectEvaders(p);
  const std::uint32_t tied = selected.empty() ? 0 : rng.below(13);
  const double values[] = {0.3, 0.3, 0.5, 1.0, 0.1};
  // Duplicates (same evader and members) are drawn again, a few times.
  for (std::uint32_t attempt = 0; attempt < 3 * tied && p.tying.size() < tied; ++attempt) {
    const c::EvaderInput& e = selected[below(rng, selected.size())];
    const std::vector<std::uint32_t> members = tiedMembers(rng, p, e);
    const bool listed = std::any_of(p.tying.begin(), p.tying.end(), [&](const proto::TyingEntry& t) {
      return t.evader == e.id && t.pursuers == members;
    });
    const double value = alike                  ? 0.3 + 0.2 * rng.below(2)
                         : ties || rng.below(2) ? values[rng.below(5)]
                                                : rng.uniform();
    if (!listed) p.tying.push_back({e.id, members, value});
  }
  return p;
}

struct Optimum {
  std::int64_t score = 0;
  std::vector<c::Group> groups;
  int reached_by = 0;  // coalitions with that score
};

// Every coalition of the selected evaders, scored as the sum of its groups' pair terms and bonuses (each
// read from coalitionScore on a single pursuer or a single tied group); the best score, then the
// lexicographically smallest list of (evader id, sorted member ids).
class BruteForce {
 public:
  explicit BruteForce(const c::CoalitionProblem& p)
      : selected_(c::selectEvaders(p)), groups_(selected_.size()) {
    for (const auto& q : p.pursuers) ids_.push_back(q.id);
    std::sort(ids_.begin(), ids_.end());
    c::CoalitionProblem untied = p;
    untied.tying.clear();
    for (const auto& e : selected_) {
      pair_.emplace_back();
      for (std::uint32_t id : ids_) pair_.back().push_back(c::coalitionScore(untied, {{e.id, {id}}}));
    }
    bonus_.resize(selected_.size());
    for (const auto& t : p.tying)
      for (std::size_t j = 0; j < selected_.size(); ++j)
        if (selected_[j].id == t.evader)
          bonus_[j].emplace_back(mask(t.pursuers), c::coalitionScore(p, {{t.evader, t.pursuers}}) -
                                                       c::coalitionScore(untied, {{t.evader, t.pursuers}}));
  }

  Optimum run() {
    visit(0, 0, 0);
    return best_;
  }

 private:
  std::uint32_t mask(const std::vector<std::uint32_t>& members) const {
    std::uint32_t out = 0;
    for (std::uint32_t id : members)
      out |= 1u << (std::lower_bound(ids_.begin(), ids_.end(), id) - ids_.begin());
    return out;
  }

  std::vector<std::uint32_t> members(std::uint32_t mask) const {
    std::vector<std::uint32_t> out;
    for (std::size_t i = 0; i < ids_.size(); ++i)
      if (mask >> i & 1) out.push_back(ids_[i]);
    return out;
  }

  std::int64_t groupScore(std::size_t j, std::uint32_t mask) const {
    std::int64_t score = 0;
    for (std::size_t i = 0; i < ids_.size(); ++i)
      if (mask >> i & 1) score += pair_[j][i];
    for (const auto& [tied, bonus] : bonus_[j])
      if (tied == mask) score += bonus;
    return score;
  }

  void visit(std::size_t j, std::uint32_t used, std::int64_t score) {
    if (j == selected_.size()) {
      if (found_ && score == best_.score) ++best_.reached_by;
      if (!found_ || score > best_.score) best_.reached_by = 1;
      if (!found_ || score > best_.score || (score == best_.score && groups_ < best_members_)) {
        found_ = true;
        best_.score = score;
        best_members_ = groups_;
        best_.groups.clear();
        for (std::size_t k = 0; k < selected_.size(); ++k)
          best_.groups.push_back({selected_[k].id, groups_[k]});
      }
      return;
    }
    for (std::uint32_t mask = 0; mask < (1u << ids_.size()); ++mask) {
      if ((mask & used) || static_cast<std::uint32_t>(std::popcount(mask)) != selected_[j].required) continue;
      groups_[j] = members(mask);
      visit(j + 1, used | mask, score + groupScore(j, mask));
    }
  }

  std::vector<c::EvaderInput> selected_;
  std::vector<std::uint32_t> ids_;               // ascending
  std::vector<std::vector<std::int64_t>> pair_;  // per selected evader, per pursuer in ascending id
  using MaskBonus = std::pair<std::uint32_t, std::int64_t>;
  std::vector<std::vector<MaskBonus>> bonus_;                      // per selected evader: its tied groups
  std::vector<std::vector<std::uint32_t>> groups_, best_members_;  // member ids per selected evader
  bool found_ = false;
  Optimum best_;
};

bool sharesMember(const proto::TyingEntry& a, const proto::TyingEntry& b) {
  return std::any_of(a.pursuers.begin(), a.pursuers.end(), [&](std::uint32_t id) {
    return std::find(b.pursuers.begin(), b.pursuers.end(), id) != b.pursuers.end();
  });
}

}  // namespace

TEST(ExactTiedGroups, SameOptimumAsEnumerateAndBruteForce) {
  const auto exact = c::makeCoalitionSolver("exact");
  const auto enumerate = c::makeCoalitionSolver("enumerate");
  int compared = 0, many_tied = 0, overlapping = 0, shared_members = 0, tied_optimum = 0, equal_optima = 0;
  int branched = 0;
  for (std::uint64_t seed = 1; seed <= 4000; ++seed) {
    const c::CoalitionProblem p = smallInstance(seed);
    ASSERT_TRUE(c::validateProblem(p).ok()) << c::validateProblem(p).error().message;
    const auto a = exact->solve(p);
    const auto b = enumerate->solve(p);
    const Optimum brute = BruteForce(p).run();
    ASSERT_EQ(a.coalition.groups, brute.groups) << "seed " << seed;
    ASSERT_EQ(a.coalition.score, brute.score) << "seed " << seed;
    ASSERT_EQ(b.coalition.groups, brute.groups) << "seed " << seed;
    ASSERT_EQ(c::coalitionScore(p, brute.groups), brute.score) << "seed " << seed;
    ++compared;
    many_tied += p.tying.size() >= 8;
    bool overlap = false, shared = false;
    for (std::size_t k = 0; k < p.tying.size(); ++k)
      for (std::size_t l = k + 1; l < p.tying.size(); ++l) {
        overlap |= p.tying[k].evader == p.tying[l].evader && sharesMember(p.tying[k], p.tying[l]);
        shared |= p.tying[k].evader != p.tying[l].evader && p.tying[k].pursuers == p.tying[l].pursuers;
      }
    overlapping += overlap;
    shared_members += shared;
    equal_optima += brute.reached_by >= 2;
    tied_optimum += std::any_of(brute.groups.begin(), brute.groups.end(), [&](const c::Group& g) {
      return std::any_of(p.tying.begin(), p.tying.end(), [&](const proto::TyingEntry& t) {
        return t.evader == g.evader && t.pursuers == g.pursuers;
      });
    });
    branched += a.visited >= 3;
  }
  EXPECT_EQ(compared, 4000);
  // The generator covers what it is meant to (8 to 12 tied groups, tied groups of one evader sharing
  // members, of two evaders with the same members, optima that form tied groups, several coalitions at
  // the optimum), and the search really branches.
  EXPECT_GT(many_tied, 1000);
  EXPECT_GT(overlapping, 2000);
  EXPECT_GT(shared_members, 300);
  EXPECT_GT(tied_optimum, 3000);
  EXPECT_GT(equal_optima, 250);
  EXPECT_GT(branched, 2000);
}

TEST(ExactTiedGroups, EqualBonusesPickLexicographicallySmallestTiedGroup) {
  c::CoalitionProblem p;
  p.width = p.height = 3;
  for (std::uint32_t i = 0; i < 6; ++i) p.pursuers.push_back({i, {1, 1}, 0, 0});  // all alike
  p.evaders = {{0, {1, 1}, 2}, {1, {1, 1}, 2}};
  p.tying = {{1, {0, 1}, 0.5}, {0, {3, 4}, 0.5}, {0, {1, 5}, 0.5}, {0, {2, 3}, 0.5}, {1, {2, 4}, 0.5}};
  for (const char* name : {"exact", "enumerate"}) {
    const auto s = c::makeCoalitionSolver(name)->solve(p);
    ASSERT_EQ(s.coalition.groups.size(), 2u) << name;
    // Two bonuses at most; {1, 5} then {2, 4} is the smallest pair of disjoint tied groups.
    EXPECT_EQ(s.coalition.groups[0].pursuers, (std::vector<std::uint32_t>{1, 5})) << name;
    EXPECT_EQ(s.coalition.groups[1].pursuers, (std::vector<std::uint32_t>{2, 4})) << name;
  }
}

namespace {

// 200 pursuers and 50 evaders (Ψ = 3) on a 200×200 grid; 20 tied groups, half of them near their evader
// and half of random pursuers, values in [0.3, 1).
c::CoalitionProblem largeInstance() {
  w::Rng rng(2026);
  c::CoalitionProblem p;
  p.width = p.height = 200;
  for (std::uint32_t i = 0; i < 200; ++i) {
    const std::uint32_t ta = rng.below(30);
    p.pursuers.push_back({i,
                          {static_cast<int>(rng.below(200)), static_cast<int>(rng.below(200))},
                          ta ? rng.below(ta + 1) : 0,
                          ta});
  }
  for (std::uint32_t j = 0; j < 50; ++j)
    p.evaders.push_back({j, {static_cast<int>(rng.below(200)), static_cast<int>(rng.below(200))}, 3});
  while (p.tying.size() < 20) {
    const c::EvaderInput& e = p.evaders[rng.below(50)];
    std::vector<std::uint32_t> members = nearestMembers(p, e);
    if (p.tying.size() % 2) {
      members.clear();
      while (members.size() < 3) {
        const std::uint32_t id = rng.below(200);
        if (std::find(members.begin(), members.end(), id) == members.end()) members.push_back(id);
      }
    }
    std::sort(members.begin(), members.end());
    const bool listed = std::any_of(p.tying.begin(), p.tying.end(), [&](const proto::TyingEntry& t) {
      return t.evader == e.id && t.pursuers == members;
    });
    if (!listed) p.tying.push_back({e.id, members, 0.3 + 0.7 * rng.uniform()});
  }
  return p;
}

// The optimum when exactly the tied groups `fixed` are imposed and the rest is a plain assignment, as the
// former solver enumerated each subset of tied groups: scored with every bonus the result happens to earn.
std::int64_t subsetCase(const c::CoalitionProblem& p, const std::vector<const proto::TyingEntry*>& fixed) {
  c::CoalitionProblem rest = p;
  rest.tying.clear();
  for (const proto::TyingEntry* t : fixed) {
    std::erase_if(rest.evaders, [&](const c::EvaderInput& e) { return e.id == t->evader; });
    std::erase_if(rest.pursuers, [&](const c::PursuerInput& q) {
      return std::find(t->pursuers.begin(), t->pursuers.end(), q.id) != t->pursuers.end();
    });
  }
  std::vector<c::Group> groups = c::makeCoalitionSolver("exact")->solve(rest).coalition.groups;
  for (const proto::TyingEntry* t : fixed) groups.push_back({t->evader, t->pursuers});
  std::sort(groups.begin(), groups.end(),
            [](const c::Group& a, const c::Group& b) { return a.evader < b.evader; });
  return c::coalitionScore(p, groups);
}

}  // namespace

TEST(ExactTiedGroups, LargeInstanceSolvesFewAssignments) {
  const c::CoalitionProblem p = largeInstance();
  ASSERT_TRUE(c::validateProblem(p).ok()) << c::validateProblem(p).error().message;
  const auto s = c::makeCoalitionSolver("exact")->solve(p);
  // A coalition: every evader gets 3 distinct pursuers, none serves twice, and the score is its own.
  ASSERT_EQ(s.coalition.groups.size(), 50u);
  std::vector<std::uint32_t> used;
  for (const auto& g : s.coalition.groups) {
    EXPECT_EQ(g.pursuers.size(), 3u);
    used.insert(used.end(), g.pursuers.begin(), g.pursuers.end());
  }
  std::sort(used.begin(), used.end());
  EXPECT_EQ(std::adjacent_find(used.begin(), used.end()), used.end());
  EXPECT_EQ(s.coalition.score, c::coalitionScore(p, s.coalition.groups));
  // Far fewer assignments than the 2^20 subsets of tied groups, and branching did happen.
  EXPECT_LT(s.visited, 1000u);
  EXPECT_GT(s.visited, 1u);
  // At least as good as the cases of no tied group, of each tied group alone and of each compatible pair.
  EXPECT_GE(s.coalition.score, subsetCase(p, {}));
  int pairs = 0;
  for (const auto& t : p.tying) {
    EXPECT_GE(s.coalition.score, subsetCase(p, {&t})) << "tied group of evader " << t.evader;
    for (const auto& u : p.tying) {
      if (&u <= &t || u.evader == t.evader || sharesMember(t, u)) continue;
      EXPECT_GE(s.coalition.score, subsetCase(p, {&t, &u})) << "evaders " << t.evader << ", " << u.evader;
      ++pairs;
    }
  }
  EXPECT_GT(pairs, 100);
}
