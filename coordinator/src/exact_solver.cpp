// `exact`: without Tying, TSD(coalition) is a sum of (pursuer, evader) terms, so the optimum is a capacitated
// assignment. Tying adds a bonus to a few exact groups: every compatible subset of the tied groups is fixed
// in turn, the rest is assigned, and the best (then lexicographically smallest) coalition is kept (DESIGN §4).
#include "capacitated_assignment.hpp"
#include "solvers.hpp"

namespace pursuit::coordinator::detail {
namespace {

class TiedCases {
 public:
  // `unconstrained`: the assignment with nothing fixed, which is also the case of the empty subset.
  TiedCases(const ScoredProblem& s, const AssignmentResult& unconstrained)
      : s_(s), unconstrained_(unconstrained), evader_fixed_(s.evaders.size(), 0), pursuer_fixed_(s.pursuers.size(), 0) {}

  // Visits every compatible subset of s.tied (distinct evaders, disjoint members).
  void run(std::size_t k, std::int64_t bonus) {
    if (k == s_.tied.size()) {
      solveCase(bonus);
      return;
    }
    run(k + 1, bonus);
    const TiedGroup& t = s_.tied[k];
    if (evader_fixed_[t.evader]) return;
    for (int i : t.members)
      if (pursuer_fixed_[i]) return;
    chosen_.push_back(k);
    evader_fixed_[t.evader] = 1;
    for (int i : t.members) pursuer_fixed_[i] = 1;
    run(k + 1, bonus + t.bonus);
    for (int i : t.members) pursuer_fixed_[i] = 0;
    evader_fixed_[t.evader] = 0;
    chosen_.pop_back();
  }

  std::uint64_t visited = 0;
  bool found = false;
  std::int64_t best_score = 0;
  std::vector<std::vector<int>> best;

 private:
  void solveCase(std::int64_t bonus) {
    // Fixing groups can only lower the pair sum, so this case cannot beat the best so far.
    if (found && unconstrained_.value + bonus < best_score) return;
    std::vector<int> free_evaders, free_pursuers;
    for (std::size_t j = 0; j < s_.evaders.size(); ++j)
      if (!evader_fixed_[j]) free_evaders.push_back(static_cast<int>(j));
    for (std::size_t i = 0; i < s_.pursuers.size(); ++i)
      if (!pursuer_fixed_[i]) free_pursuers.push_back(static_cast<int>(i));
    AssignmentResult r = unconstrained_;
    if (!chosen_.empty()) {
      std::vector<std::vector<std::int64_t>> weight(free_evaders.size(),
                                                    std::vector<std::int64_t>(free_pursuers.size()));
      std::vector<int> capacity;
      for (std::size_t a = 0; a < free_evaders.size(); ++a) {
        capacity.push_back(static_cast<int>(s_.evaders[free_evaders[a]].required));
        for (std::size_t b = 0; b < free_pursuers.size(); ++b)
          weight[a][b] = s_.pair[free_evaders[a]][free_pursuers[b]];
      }
      r = solveCapacitatedAssignment(weight, capacity);
    }
    std::vector<std::vector<int>> groups(s_.evaders.size());
    for (std::size_t k : chosen_) groups[s_.tied[k].evader] = s_.tied[k].members;
    for (std::size_t b = 0; b < r.owner.size(); ++b)
      if (r.owner[b] >= 0) groups[free_evaders[r.owner[b]]].push_back(free_pursuers[b]);  // ascending already
    ++visited;
    std::int64_t score = 0;  // the true score: a group tied by accident counts its bonus too
    for (std::size_t j = 0; j < groups.size(); ++j) {
      for (int i : groups[j]) score += s_.pair[j][i];
      score += s_.tyingBonus(static_cast<int>(j), groups[j]);
    }
    if (!found || score > best_score || (score == best_score && lexLess(groups, best))) {
      found = true;
      best_score = score;
      best = std::move(groups);
    }
  }

  const ScoredProblem& s_;
  const AssignmentResult& unconstrained_;
  std::vector<char> evader_fixed_, pursuer_fixed_;
  std::vector<std::size_t> chosen_;
};

class ExactSolver final : public CoalitionSolver {
 public:
  std::string_view name() const override { return "exact"; }
  Solution solve(const CoalitionProblem& problem) const override {
    const ScoredProblem s = prepare(problem);
    std::vector<int> capacity;
    for (const auto& e : s.evaders) capacity.push_back(static_cast<int>(e.required));
    const AssignmentResult unconstrained = solveCapacitatedAssignment(s.pair, capacity);
    TiedCases cases(s, unconstrained);
    cases.run(0, 0);
    Solution out;
    out.coalition = makeCoalition(problem, s, cases.best);
    out.coalitions = countCoalitions(s);
    out.visited = cases.visited;
    return out;
  }
};

}  // namespace

std::unique_ptr<CoalitionSolver> makeExactSolver() { return std::make_unique<ExactSolver>(); }

}  // namespace pursuit::coordinator::detail
