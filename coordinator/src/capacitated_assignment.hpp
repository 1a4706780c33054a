// Internal to coordinator/: the assignment core of the `exact` solver. Evaders take exactly capacity[j]
// pursuers, a pursuer serves at most one evader, the total integer weight is maximal, and among all maxima
// the lexicographically smallest (evader by evader, member ids ascending) is returned.
// Successive shortest paths with potentials on the evader/pursuer network, then a lexicographic pass over
// the zero-reduced-cost edges. Pure; any thread.
#pragma once

#include <cstdint>
#include <vector>

namespace pursuit::coordinator::detail {

struct AssignmentResult {
  std::vector<int> owner;  // per pursuer: the evader it serves, or -1
  std::int64_t value = 0;  // total weight
};

// weight[j][i] for evader j and pursuer i; capacities must sum to at most the number of pursuers.
AssignmentResult solveCapacitatedAssignment(const std::vector<std::vector<std::int64_t>>& weight,
                                            const std::vector<int>& capacity);

}  // namespace pursuit::coordinator::detail
