// The solver factory and the Solution every solver returns.
#include "solvers.hpp"

namespace pursuit::coordinator::detail {

Solution solutionOf(const CoalitionProblem& problem, const ScoredProblem& s,
                    const std::vector<std::vector<int>>& groups, std::uint64_t visited) {
  std::vector<std::uint32_t> required;
  for (const auto& e : s.evaders) required.push_back(e.required);
  Solution out;
  out.coalition = makeCoalition(problem, s, groups);
  out.coalitions = coalitionCount(s.pursuers.size(), required);
  out.visited = visited;
  return out;
}

}  // namespace pursuit::coordinator::detail

namespace pursuit::coordinator {

std::unique_ptr<CoalitionSolver> makeCoalitionSolver(std::string_view name) {
  if (name == "exact") return detail::makeExactSolver();
  if (name == "enumerate") return detail::makeEnumerateSolver();
  if (name == "agr") return detail::makeAgrSolver();
  return nullptr;
}

}  // namespace pursuit::coordinator
