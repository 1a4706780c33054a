// `exact`: without Tying, TSD(coalition) is a sum of (pursuer, evader) terms, so the optimum is a capacitated
// assignment. Tying adds a bonus b_t to a coalition whose group for evader j_t is exactly G_t: a branch and
// bound over the tied groups (DESIGN §4).
//
// A node fixes some tied groups (the group of j_t is exactly G_t: j_t and G_t leave the assignment, their
// pair terms and b_t are counted), excludes others (the group of j_t is not G_t), and spreads the bonus of
// every other tied group that can still be earned: b_t in integer parts over G_t summing to b_t exactly,
// each pair (i, j) credited the largest part that a spread group of j containing i gives it. The node's
// bound is the fixed part plus the optimum of that assignment.
// Why the search returns the optimum with the tie rule:
// 1. The bound is >= the true score of every coalition consistent with the node: such a coalition is a
//    feasible assignment, and if its group for j is a tied group that pays (one that is spread: not
//    excluded, not ruled out by a fixed group), its pairs are credited at least that group's parts, which
//    sum to the bonus; credits are >= 0.
// 2. The two children (fix t / exclude t) cover every coalition consistent with their parent, and their
//    bounds do not exceed it (they remove options or lower weights).
// 3. Every node's assignment is a real coalition; its true score (which also counts a group tied by
//    accident) is offered to the incumbent: higher score, or equal score and lexicographically smaller,
//    wins. When the bound exceeds that true score, some evader's group is credited more than it earns, and
//    a spread tied group of that evader, other than its group, is credited part of its bonus there: the
//    node branches on it. A node that is not branched has a bound its own coalition reaches.
// 4. A node is dropped only when its bound < the best score, or bound == best score and its assignment
//    (the lexicographically smallest of the relaxation's optima, capacitated_assignment.hpp) is not smaller
//    than the incumbent: a consistent coalition with the best score is one of those optima, so it is not
//    smaller either. Hence the node holding the optimum C* is never dropped while the incumbent differs
//    from C*; the depth is at most the number of tied groups, and the search ends with C*.
// Each child is warm-started from its parent's assignment: restore the parent's flow and potentials, make
// the change, and repair with one shortest path per pursuer it displaced.
#include <algorithm>
#include <memory>
#include <optional>

#include "capacitated_assignment.hpp"
#include "solvers.hpp"

namespace pursuit::coordinator::detail {
namespace {

enum class TieState : char {
  kSpread,    // its bonus is spread over its members' pairs
  kFixed,     // the group of its evader is exactly its members
  kExcluded,  // the group of its evader is not its members: the bonus is no longer credited
  kOut,       // a fixed group takes its evader or one of its members: it cannot be earned
};

struct Node {
  CapacitatedAssignment::Snapshot assignment;
  std::vector<TieState> ties;            // per tied group
  std::int64_t fixed_value = 0;          // pair terms and bonuses of the fixed groups
  std::int64_t bound = 0;                // >= the true score of every coalition consistent with the node
  std::int64_t score = 0;                // the true score of `groups`
  std::vector<std::vector<int>> groups;  // the node's coalition: fixed groups and the assignment
  std::uint64_t number = 0;  // evaluation order, so that equal bounds expand the same way anywhere
};

// b_t over the members: equal parts, the first b_t mod |G_t| members one unit more.
std::vector<std::int64_t> spreadBonus(const TiedGroup& t) {
  const auto size = static_cast<std::int64_t>(t.members.size());
  std::vector<std::int64_t> parts(t.members.size(), t.bonus / size);
  for (std::int64_t k = 0; k < t.bonus % size; ++k) ++parts[static_cast<std::size_t>(k)];
  return parts;
}

bool shareMember(const std::vector<int>& a, const std::vector<int>& b) {
  for (int i : a)
    for (int k : b)
      if (i == k) return true;
  return false;
}

class BranchAndBound {
 public:
  explicit BranchAndBound(const ScoredProblem& s) : s_(s), assignment_(rootWeights(), capacities()) {}

  void run() {
    auto root = std::make_unique<Node>();
    root->ties.assign(s_.tied.size(), TieState::kSpread);
    evaluate(*root);
    push(std::move(root));
    while (!open_.empty()) {  // best bound first
      std::pop_heap(open_.begin(), open_.end(), expandsAfter);
      std::unique_ptr<Node> node = std::move(open_.back());
      open_.pop_back();
      if (cannotWin(*node)) continue;  // the incumbent improved since the node was made
      const std::optional<std::size_t> t = unearnedGroup(*node);
      if (!t) continue;  // not reached: a node whose bound is earned is the incumbent, which cannot win
      push(fixChild(*node, *t));
      push(excludeChild(*node, *t));
    }
  }

  std::uint64_t visited = 0;
  std::vector<std::vector<int>> best;

 private:
  std::vector<std::vector<std::int64_t>> rootWeights() {
    for (const TiedGroup& t : s_.tied) spread_.push_back(spreadBonus(t));
    const std::vector<TieState> all_spread(s_.tied.size(), TieState::kSpread);
    std::vector<std::vector<std::int64_t>> weight = s_.pair;
    for (const TiedGroup& t : s_.tied)
      for (int i : t.members) weight[t.evader][i] = s_.pair[t.evader][i] + credit(all_spread, t.evader, i);
    return weight;
  }

  // The largest part of a spread tied group of evader j containing pursuer i; 0 when there is none.
  std::int64_t credit(const std::vector<TieState>& ties, int j, int i) const {
    std::int64_t largest = 0;
    for (std::size_t t = 0; t < s_.tied.size(); ++t) {
      const TiedGroup& g = s_.tied[t];
      if (ties[t] != TieState::kSpread || g.evader != j) continue;
      const auto at = std::lower_bound(g.members.begin(), g.members.end(), i);
      if (at != g.members.end() && *at == i) largest = std::max(largest, spread_[t][at - g.members.begin()]);
    }
    return largest;
  }

  // tied[t] stops being spread: each member's pair drops to the largest part the other spread groups give it.
  void stopSpreading(std::vector<TieState>& ties, std::size_t t, TieState state) {
    const TiedGroup& g = s_.tied[t];
    std::vector<std::int64_t> before;
    for (int i : g.members) before.push_back(credit(ties, g.evader, i));
    ties[t] = state;
    for (std::size_t k = 0; k < g.members.size(); ++k)
      assignment_.lowerWeight(g.evader, g.members[k], before[k] - credit(ties, g.evader, g.members[k]));
  }

  std::vector<int> capacities() const {
    std::vector<int> capacity;
    for (const auto& e : s_.evaders) capacity.push_back(static_cast<int>(e.required));
    return capacity;
  }

  // The order of open_: the higher bound first, then the earlier node.
  static bool expandsAfter(const std::unique_ptr<Node>& a, const std::unique_ptr<Node>& b) {
    return a->bound < b->bound || (a->bound == b->bound && a->number > b->number);
  }

  // Keeps a node that may still win, with the assignment just optimized for it.
  void push(std::unique_ptr<Node> node) {
    if (cannotWin(*node)) return;
    node->assignment = assignment_.save();
    open_.push_back(std::move(node));
    std::push_heap(open_.begin(), open_.end(), expandsAfter);
  }

  // The group of tied[t]'s evader is exactly its members.
  std::unique_ptr<Node> fixChild(const Node& parent, std::size_t t) {
    auto child = std::make_unique<Node>(Node{{}, parent.ties, parent.fixed_value, 0, 0, {}});
    assignment_.restore(parent.assignment);
    const TiedGroup& g = s_.tied[t];
    child->fixed_value += g.bonus;
    for (int i : g.members) child->fixed_value += s_.pair[g.evader][i];
    assignment_.removeEvader(g.evader);
    for (int i : g.members) assignment_.removePursuer(i);
    child->ties[t] = TieState::kFixed;
    for (std::size_t u = 0; u < s_.tied.size(); ++u) {
      if (child->ties[u] != TieState::kSpread) continue;
      if (s_.tied[u].evader == g.evader)
        child->ties[u] = TieState::kOut;  // its evader left the assignment
      else if (shareMember(s_.tied[u].members, g.members))
        stopSpreading(child->ties, u, TieState::kOut);
    }
    assignment_.reoptimize();
    evaluate(*child);
    return child;
  }

  // The group of tied[t]'s evader is not its members: its bonus is no longer credited.
  std::unique_ptr<Node> excludeChild(const Node& parent, std::size_t t) {
    auto child = std::make_unique<Node>(Node{{}, parent.ties, parent.fixed_value, 0, 0, {}});
    assignment_.restore(parent.assignment);
    stopSpreading(child->ties, t, TieState::kExcluded);
    assignment_.reoptimize();
    evaluate(*child);
    return child;
  }

  // Reads the assignment just optimized for `node` and offers its coalition to the incumbent.
  void evaluate(Node& node) {
    node.number = ++visited;
    node.groups.assign(s_.evaders.size(), {});
    for (std::size_t t = 0; t < s_.tied.size(); ++t)
      if (node.ties[t] == TieState::kFixed) node.groups[s_.tied[t].evader] = s_.tied[t].members;
    const std::vector<int>& owner = assignment_.owner();
    for (std::size_t i = 0; i < owner.size(); ++i)
      if (owner[i] >= 0) node.groups[owner[i]].push_back(static_cast<int>(i));  // ascending already
    node.bound = node.fixed_value + assignment_.value();
    node.score = 0;  // the true score: a group tied by accident counts its bonus too
    for (std::size_t j = 0; j < node.groups.size(); ++j) {
      for (int i : node.groups[j]) node.score += s_.pair[j][i];
      node.score += s_.tyingBonus(static_cast<int>(j), node.groups[j]);
    }
    if (!found_ || node.score > best_score_ || (node.score == best_score_ && lexLess(node.groups, best))) {
      found_ = true;
      best_score_ = node.score;
      best = node.groups;
    }
  }

  // No coalition consistent with the node scores more than the incumbent, nor as much and smaller.
  bool cannotWin(const Node& node) const {
    return node.bound < best_score_ || (node.bound == best_score_ && !lexLess(node.groups, best));
  }

  // A spread tied group to branch on: among the evaders whose group is credited more than it earns, the
  // spread group, other than that group, credited the largest part of its bonus there. None when every
  // credit is earned.
  std::optional<std::size_t> unearnedGroup(const Node& node) const {
    std::optional<std::size_t> chosen;
    std::int64_t largest = 0;
    std::vector<char> seen(s_.evaders.size(), 0);
    for (std::size_t t = 0; t < s_.tied.size(); ++t) {
      const int j = s_.tied[t].evader;
      if (node.ties[t] != TieState::kSpread || seen[j]) continue;
      seen[j] = 1;
      if (!overCredited(node, j)) continue;
      for (std::size_t u = t; u < s_.tied.size(); ++u) {
        const TiedGroup& g = s_.tied[u];
        if (node.ties[u] != TieState::kSpread || g.evader != j || g.members == node.groups[j]) continue;
        const std::int64_t part = creditedPart(node.groups[j], u);
        if (part > largest) {
          largest = part;
          chosen = u;
        }
      }
    }
    return chosen;
  }

  bool overCredited(const Node& node, int j) const {
    std::int64_t credited = 0, earned = 0;
    for (int i : node.groups[j]) credited += credit(node.ties, j, i);
    for (std::size_t t = 0; t < s_.tied.size(); ++t)
      if (node.ties[t] == TieState::kSpread && s_.tied[t].evader == j && s_.tied[t].members == node.groups[j])
        earned = s_.tied[t].bonus;
    return credited > earned;
  }

  // The parts of tied[t] over the members of `group` that belong to it.
  std::int64_t creditedPart(const std::vector<int>& group, std::size_t t) const {
    const TiedGroup& g = s_.tied[t];
    std::int64_t part = 0;
    for (std::size_t k = 0; k < g.members.size(); ++k)
      if (std::binary_search(group.begin(), group.end(), g.members[k])) part += spread_[t][k];
    return part;
  }

  const ScoredProblem& s_;
  std::vector<std::vector<std::int64_t>> spread_;  // per tied group, per member
  CapacitatedAssignment assignment_;
  std::vector<std::unique_ptr<Node>> open_;  // nodes that may still win, a heap ordered by expandsAfter
  bool found_ = false;
  std::int64_t best_score_ = 0;
};

}  // namespace

std::unique_ptr<CoalitionSolver> makeExactSolver() {
  return std::make_unique<SearchSolver<BranchAndBound>>("exact");
}

}  // namespace pursuit::coordinator::detail
