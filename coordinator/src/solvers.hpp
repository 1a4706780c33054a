// Internal to coordinator/: the solver factories and what they share: the Solution of the groups a solver
// found, and the one solver shape of `enumerate` and `exact` (prepare the instance, run a search over it).
#pragma once

#include <memory>
#include <string_view>

#include "pursuit/coordinator/coalition.hpp"
#include "scoring.hpp"

namespace pursuit::coordinator::detail {

std::unique_ptr<CoalitionSolver> makeEnumerateSolver();
std::unique_ptr<CoalitionSolver> makeExactSolver();
std::unique_ptr<CoalitionSolver> makeAgrSolver();

// groups[j]: member indices of evader j of `s`, ascending; `visited`: the coalitions the solver scored.
Solution solutionOf(const CoalitionProblem& problem, const ScoredProblem& s,
                    const std::vector<std::vector<int>>& groups, std::uint64_t visited);

// A solver that runs one Search over the prepared instance: Search(const ScoredProblem&), run(), then its
// `best` groups and the number it `visited`.
template <typename Search>
class SearchSolver final : public CoalitionSolver {
 public:
  explicit SearchSolver(std::string_view name) : name_(name) {}
  std::string_view name() const override { return name_; }
  Solution solve(const CoalitionProblem& problem) const override {
    const ScoredProblem s = prepare(problem);
    Search search(s);
    search.run();
    return solutionOf(problem, s, search.best, search.visited);
  }

 private:
  std::string_view name_;  // a literal
};

}  // namespace pursuit::coordinator::detail
