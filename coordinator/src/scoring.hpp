// Internal to coordinator/: an instance prepared for the solvers — pursuers and selected evaders in
// ascending id, the integer pair terms, and the usable tying bonuses.
#pragma once

#include <cstdint>
#include <vector>

#include "pursuit/coordinator/coalition.hpp"

namespace pursuit::coordinator::detail {

struct TiedGroup {
  int evader = 0;            // index into ScoredProblem::evaders
  std::vector<int> members;  // indices into ScoredProblem::pursuers, ascending
  std::int64_t bonus = 0;    // round(1e9 · TSD(0, 0, Tying)) = round(1e9 · η3 · Tying / Σ η)
};

struct ScoredProblem {
  std::vector<PursuerInput> pursuers;  // ascending id
  std::vector<EvaderInput> evaders;    // the selected ones, ascending id
  // pair[j][i]: round(1e9 · TSD(Ω = ω_i, DistScore_ij, Tying = 0) / Ψ_j), the member's share of TSD(G, j).
  std::vector<std::vector<std::int64_t>> pair;
  std::vector<TiedGroup> tied;  // bonus > 0 only, one per (evader, member set)

  std::int64_t tyingBonus(int evader, const std::vector<int>& members) const;
};

ScoredProblem prepare(const CoalitionProblem& problem);

// groups[j]: member indices of evader j, ascending. Builds the public Coalition (ids, tsd, score).
Coalition makeCoalition(const CoalitionProblem& problem, const ScoredProblem& scored,
                        const std::vector<std::vector<int>>& groups);

// True when a is lexicographically smaller (evader ascending, sorted members).
bool lexLess(const std::vector<std::vector<int>>& a, const std::vector<std::vector<int>>& b);

}  // namespace pursuit::coordinator::detail
