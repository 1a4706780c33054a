// `agr`: the baseline of the paper's reference [15], which has no access mechanism — pursuers in ascending id
// each join the group of the nearest selected evader (Euclidean; ties: the lower evader id) with a free slot.
#include "solvers.hpp"

namespace pursuit::coordinator::detail {
namespace {

class AgrSolver final : public CoalitionSolver {
 public:
  std::string_view name() const override { return "agr"; }
  Solution solve(const CoalitionProblem& problem) const override {
    const ScoredProblem s = prepare(problem);
    std::vector<std::vector<int>> groups(s.evaders.size());
    for (std::size_t i = 0; i < s.pursuers.size(); ++i) {
      int nearest = -1;
      long long nearest_sq = 0;
      for (std::size_t j = 0; j < s.evaders.size(); ++j) {
        if (groups[j].size() >= s.evaders[j].required) continue;
        const long long dx = s.pursuers[i].pos.x - s.evaders[j].pos.x;
        const long long dy = s.pursuers[i].pos.y - s.evaders[j].pos.y;
        const long long sq = dx * dx + dy * dy;  // exact, so ties are ties
        if (nearest < 0 || sq < nearest_sq) {
          nearest = static_cast<int>(j);
          nearest_sq = sq;
        }
      }
      if (nearest >= 0) groups[nearest].push_back(static_cast<int>(i));
    }
    return solutionOf(problem, s, groups, 1);
  }
};

}  // namespace

std::unique_ptr<CoalitionSolver> makeAgrSolver() { return std::make_unique<AgrSolver>(); }

}  // namespace pursuit::coordinator::detail
