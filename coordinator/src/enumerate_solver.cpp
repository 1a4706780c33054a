// `enumerate`: Algorithm 1 of the paper — every coalition of eq. (4) is visited and scored; the first
// maximum met wins, and since coalitions are visited in lexicographic order that is the tie rule of DESIGN
// §4.
#include "scoring.hpp"
#include "solvers.hpp"

namespace pursuit::coordinator::detail {
namespace {

class Enumeration {
 public:
  explicit Enumeration(const ScoredProblem& s)
      : s_(s), used_(s.pursuers.size(), 0), groups_(s.evaders.size()) {}

  void run() { visitEvader(0, 0); }
  std::uint64_t visited = 0;
  std::int64_t best_score = 0;
  std::vector<std::vector<int>> best;

 private:
  void visitEvader(std::size_t j, std::int64_t score) {
    if (j == s_.evaders.size()) {
      ++visited;
      if (!found_ || score > best_score) {  // strictly greater: the first maximum stays
        found_ = true;
        best_score = score;
        best = groups_;
      }
      return;
    }
    choose(j, 0, score);
  }

  // Extends groups_[j] with members of index >= from, in ascending order (lexicographic enumeration).
  void choose(std::size_t j, std::size_t from, std::int64_t score) {
    auto& group = groups_[j];
    if (group.size() == s_.evaders[j].required) {
      visitEvader(j + 1, score + s_.tyingBonus(static_cast<int>(j), group));
      return;
    }
    const std::size_t missing = s_.evaders[j].required - group.size();
    for (std::size_t i = from; i + missing <= s_.pursuers.size(); ++i) {
      if (used_[i]) continue;
      used_[i] = 1;
      group.push_back(static_cast<int>(i));
      choose(j, i + 1, score + s_.pair[j][i]);
      group.pop_back();
      used_[i] = 0;
    }
  }

  const ScoredProblem& s_;
  bool found_ = false;
  std::vector<char> used_;
  std::vector<std::vector<int>> groups_;
};

}  // namespace

std::unique_ptr<CoalitionSolver> makeEnumerateSolver() {
  return std::make_unique<SearchSolver<Enumeration>>("enumerate");
}

}  // namespace pursuit::coordinator::detail
