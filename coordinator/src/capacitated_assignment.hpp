// Internal to coordinator/: the assignment core of the `exact` solver. Evaders take exactly capacity[j]
// pursuers, a pursuer serves at most one evader, the total integer weight is maximal, and among all maxima
// the lexicographically smallest (evader by evader, member ids ascending) is returned.
// Successive shortest paths with potentials on the evader/pursuer network, then a lexicographic pass over
// the zero-reduced-cost edges. The assignment can be changed (a weight lowered, an evader or a pursuer
// removed) and re-optimized from where it stands, which is how the branch and bound of `exact` warm-starts
// each child from its parent. Pure; one object per thread.
#pragma once

#include <cstdint>
#include <vector>

namespace pursuit::coordinator::detail {

class CapacitatedAssignment {
 public:
  // Everything the assignment is at one moment: `restore` brings it back (weights included).
  struct Snapshot {
    struct Lowering {
      int evader, pursuer;
      std::int64_t amount;
    };
    std::vector<Lowering> lowered;  // every lowerWeight since the constructor
    std::vector<int> owner, load, capacity;
    std::vector<char> deficit, removed;
    std::vector<std::int64_t> potential;
    int sink_excess = 0;
  };

  // weight[j][i] for evader j and pursuer i; the capacities sum to at most the number of pursuers. Solves.
  CapacitatedAssignment(std::vector<std::vector<std::int64_t>> weight, std::vector<int> capacity);

  // Changes; each leaves the assignment to repair with reoptimize().
  void lowerWeight(int evader, int pursuer, std::int64_t amount);  // amount >= 0
  void removeEvader(int evader);                                   // it takes no pursuer any more
  void removePursuer(int pursuer);                                 // it serves no evader any more
  // Back to an optimum with the tie rule, starting from the current assignment: one shortest path per
  // pursuer the changes displaced.
  void reoptimize();

  const std::vector<int>& owner() const { return owner_; }  // per pursuer: the evader it serves, or -1
  std::int64_t value() const;                               // total weight of the assignment

  Snapshot save() const;
  void restore(const Snapshot& snapshot);

 private:
  int pursuerNode(int i) const { return m_ + i; }
  bool isPursuerNode(int v) const { return v >= m_ && v < sink_; }
  std::int64_t cost(int j, int i) const { return top_ - weight_[j][i]; }
  // Reduced cost of the evader→pursuer edge; zero on every edge some optimum may use.
  std::int64_t reduced(int j, int i) const { return cost(j, i) + potential_[j] - potential_[pursuerNode(i)]; }
  bool holdsSinkUnit(int i) const { return owner_[i] >= 0 || deficit_[i]; }
  bool isTarget(int v) const;
  int nextSource() const;
  void augmentFrom(int source);
  void relaxFromEvader(int u, std::int64_t d);
  void relaxFromPursuer(int i, std::int64_t d);
  void relaxFromSink(std::int64_t d);
  void relax(int v, std::int64_t d, int from);
  void applyPath(int source, int target);
  void unassign(int i);
  void lexicographicPass();
  int nextZeroEdge(int u, int& cursor) const;
  void findZeroCostComponents();
  bool rotateIn(int j, int i);

  std::vector<std::vector<std::int64_t>> weight_;  // the constructor's, lowered by lowered_
  std::vector<Snapshot::Lowering> lowered_;
  int m_, n_, sink_;
  std::int64_t top_ = 0;  // edge costs are top_ − weight >= 0 (weights are only lowered)
  // The flow: owner_ per pursuer, load_ per evader; a pursuer in deficit_ still sends a unit to the sink but
  // receives none (its evader was removed, or its edge became too dear); sink_excess_ = units arriving at
  // the sink minus the units the capacities require.
  std::vector<int> capacity_, owner_, load_;
  std::vector<char> deficit_, removed_;  // removed_: per pursuer
  int sink_excess_ = 0;
  std::vector<std::int64_t> potential_;  // nodes: evaders 0..m-1, pursuers m..m+n-1, the sink m+n
  // Scratch of one search.
  std::vector<std::int64_t> dist_;
  std::int64_t reach_bound_ = 0;  // the length of a path found to a target
  std::vector<int> parent_;
  std::vector<char> done_, fixed_, closed_;
  std::vector<std::pair<std::int64_t, int>> heap_;
  std::vector<int> path_, search_parent_, component_, index_, low_, cursor_, stack_;  // stack_: also a queue
};

}  // namespace pursuit::coordinator::detail
