// Internal to coordinator/: the solver factories and helpers they share.
#pragma once

#include <memory>

#include "pursuit/coordinator/coalition.hpp"
#include "scoring.hpp"

namespace pursuit::coordinator::detail {

std::unique_ptr<CoalitionSolver> makeEnumerateSolver();
std::unique_ptr<CoalitionSolver> makeExactSolver();
std::unique_ptr<CoalitionSolver> makeAgrSolver();

CoalitionCount countCoalitions(const ScoredProblem& s);

}  // namespace pursuit::coordinator::detail
