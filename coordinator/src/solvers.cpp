#include "solvers.hpp"

namespace pursuit::coordinator::detail {

CoalitionCount countCoalitions(const ScoredProblem& s) {
  std::vector<std::uint32_t> required;
  for (const auto& e : s.evaders) required.push_back(e.required);
  return coalitionCount(s.pursuers.size(), required);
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
