#include "capacitated_assignment.hpp"

#include <algorithm>
#include <cassert>
#include <functional>
#include <limits>

namespace pursuit::coordinator::detail {
namespace {

constexpr std::int64_t kInf = std::numeric_limits<std::int64_t>::max() / 4;

}  // namespace

// The network: a source (implicit) feeds evader j up to capacity[j] units, evader j → pursuer i costs
// top − weight[j][i], pursuer → sink costs 0, every pursuer edge carries at most one unit. Every solution
// sends the same number of units, so the constant top does not move the optimum. Invariant between calls:
// every residual edge has a reduced cost >= 0 under potential_, so the flow is optimal once nothing is in
// excess or in deficit, and each repair is a shortest path from an excess to a deficit.
CapacitatedAssignment::CapacitatedAssignment(std::vector<std::vector<std::int64_t>> weight,
                                             std::vector<int> capacity)
    : weight_(std::move(weight)),
      m_(static_cast<int>(weight_.size())),
      n_(m_ ? static_cast<int>(weight_[0].size()) : 0),
      sink_(m_ + n_),
      capacity_(std::move(capacity)),
      owner_(static_cast<std::size_t>(n_), -1),
      load_(static_cast<std::size_t>(m_), 0),
      deficit_(static_cast<std::size_t>(n_), 0),
      removed_(static_cast<std::size_t>(n_), 0),
      potential_(static_cast<std::size_t>(m_ + n_ + 1), 0) {
  for (const auto& row : weight_)
    for (std::int64_t v : row) top_ = std::max(top_, v);
  for (int c : capacity_) sink_excess_ -= c;
  reoptimize();
}

void CapacitatedAssignment::lowerWeight(int evader, int pursuer, std::int64_t amount) {
  assert(amount >= 0);
  if (amount == 0) return;
  weight_[evader][pursuer] -= amount;
  lowered_.push_back({evader, pursuer, amount});
  // A used edge must keep a reduced cost <= 0; one that became too dear gives its pursuer back.
  if (owner_[pursuer] == evader && reduced(evader, pursuer) > 0) unassign(pursuer);
}

void CapacitatedAssignment::removeEvader(int evader) {
  for (int i = 0; i < n_; ++i)
    if (owner_[i] == evader) unassign(i);
  sink_excess_ += capacity_[evader];
  capacity_[evader] = 0;
}

void CapacitatedAssignment::removePursuer(int pursuer) {
  if (owner_[pursuer] >= 0) unassign(pursuer);
  if (deficit_[pursuer]) --sink_excess_;  // its unit no longer reaches the sink
  deficit_[pursuer] = 0;
  removed_[pursuer] = 1;
}

// The pursuer leaves its evader but keeps its unit towards the sink: the evader is in excess, the pursuer
// in deficit, and no residual edge gets a negative reduced cost.
void CapacitatedAssignment::unassign(int i) {
  --load_[owner_[i]];
  owner_[i] = -1;
  deficit_[i] = 1;
}

void CapacitatedAssignment::reoptimize() {
  for (int source = nextSource(); source >= 0; source = nextSource()) augmentFrom(source);
  lexicographicPass();
}

std::int64_t CapacitatedAssignment::value() const {
  std::int64_t total = 0;
  for (int i = 0; i < n_; ++i)
    if (owner_[i] >= 0) total += weight_[owner_[i]][i];
  return total;
}

CapacitatedAssignment::Snapshot CapacitatedAssignment::save() const {
  return {lowered_, owner_, load_, capacity_, deficit_, removed_, potential_, sink_excess_};
}

void CapacitatedAssignment::restore(const Snapshot& s) {
  for (const auto& l : lowered_) weight_[l.evader][l.pursuer] += l.amount;
  lowered_ = s.lowered;
  for (const auto& l : lowered_) weight_[l.evader][l.pursuer] -= l.amount;
  owner_ = s.owner;
  load_ = s.load;
  capacity_ = s.capacity;
  deficit_ = s.deficit;
  removed_ = s.removed;
  potential_ = s.potential;
  sink_excess_ = s.sink_excess;
}

// Excess: an evader short of its capacity (evaders first, in index order), else the sink when more units
// reach it than the capacities require. -1 when the flow is balanced.
int CapacitatedAssignment::nextSource() const {
  for (int j = 0; j < m_; ++j)
    if (load_[j] < capacity_[j]) return j;
  return sink_excess_ > 0 ? sink_ : -1;
}

bool CapacitatedAssignment::isTarget(int v) const {
  if (v == sink_) return sink_excess_ < 0;
  return isPursuerNode(v) && deficit_[v - m_];
}

// Dijkstra on reduced costs from one excess node to the nearest deficit, then potentials += min(dist,
// reach), which keeps every residual reduced cost >= 0 and makes the path's edges zero. Labels above the
// length of a path already seen to a target (`reach_bound_`) are not recorded: such nodes would be settled
// after the target, and their potential moves by reach either way.
void CapacitatedAssignment::augmentFrom(int source) {
  const auto nodes = static_cast<std::size_t>(m_ + n_ + 1);
  dist_.assign(nodes, kInf);
  parent_.assign(nodes, -1);
  done_.assign(nodes, 0);
  heap_.clear();
  reach_bound_ = kInf;
  relax(source, 0, -1);
  int target = -1;
  while (target < 0) {
    assert(!heap_.empty());
    std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
    const auto [d, u] = heap_.back();
    heap_.pop_back();
    if (done_[u] || d != dist_[u]) continue;
    done_[u] = 1;
    if (isTarget(u))
      target = u;
    else if (u < m_)
      relaxFromEvader(u, d);
    else if (u == sink_)
      relaxFromSink(d);
    else
      relaxFromPursuer(u - m_, d);
  }
  const std::int64_t reach = dist_[target];
  for (std::size_t v = 0; v < nodes; ++v) potential_[v] += std::min(dist_[v], reach);
  applyPath(source, target);
}

void CapacitatedAssignment::relax(int v, std::int64_t d, int from) {
  if (d > reach_bound_ || d >= dist_[v]) return;
  dist_[v] = d;
  parent_[v] = from;
  heap_.emplace_back(d, v);
  std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
  if (isTarget(v)) {
    reach_bound_ = std::min(reach_bound_, d);
  } else if (isPursuerNode(v) && owner_[v - m_] < 0 && sink_excess_ < 0) {  // a free pursuer: the sink next
    reach_bound_ = std::min(reach_bound_, d + potential_[v] - potential_[sink_]);
  }
}

// The hot loop. A settled pursuer needs no test: with reduced costs >= 0 its label cannot improve.
void CapacitatedAssignment::relaxFromEvader(int u, std::int64_t d) {
  const std::vector<std::int64_t>& row = weight_[u];
  const std::int64_t base = d + top_ + potential_[u];
  for (int i = 0; i < n_; ++i) {
    if (removed_[i] || owner_[i] == u) continue;
    relax(pursuerNode(i), base - row[i] - potential_[pursuerNode(i)], u);
  }
}

// A pursuer in deficit is a target, so it is never relaxed from.
void CapacitatedAssignment::relaxFromPursuer(int i, std::int64_t d) {
  if (owner_[i] >= 0)
    relax(owner_[i], d - reduced(owner_[i], i), pursuerNode(i));  // leaves its evader
  else
    relax(sink_, d + potential_[pursuerNode(i)] - potential_[sink_], pursuerNode(i));
}

void CapacitatedAssignment::relaxFromSink(std::int64_t d) {
  for (int q = 0; q < n_; ++q) {  // a pursuer gives its sink unit back
    const int v = pursuerNode(q);
    if (!done_[v] && !removed_[q] && holdsSinkUnit(q)) relax(v, d + potential_[sink_] - potential_[v], sink_);
  }
}

// Sends one unit along the search tree's path, edge by edge from the source.
void CapacitatedAssignment::applyPath(int source, int target) {
  path_.clear();
  for (int v = target; v >= 0; v = parent_[v]) path_.push_back(v);
  std::reverse(path_.begin(), path_.end());
  for (std::size_t k = 0; k + 1 < path_.size(); ++k) {
    const int u = path_[k], v = path_[k + 1];
    if (u < m_) {  // evader → pursuer: the pursuer joins it
      owner_[v - m_] = u;
      deficit_[v - m_] = 0;
    } else if (u == sink_) {  // the pursuer's sink unit goes back; it leaves its evader on the next edge
      deficit_[v - m_] = 0;
    } else if (v < m_ && owner_[u - m_] == v) {  // reached from the sink, the pursuer leaves its evader
      owner_[u - m_] = -1;
    }
  }
  if (source < m_)
    ++load_[source];
  else
    --sink_excess_;
  if (target == sink_) ++sink_excess_;
}

// Among all optima, fix evader by evader the smallest member ids: a member i of evader j is kept when a
// cycle of zero reduced cost brings it in without touching what is already fixed. Removed pursuers count
// as fixed, so no cycle passes through them. Such a cycle lies in one strongly connected component of the
// zero-cost residual graph; rotating a cycle only reverses zero-cost edges and fixing only removes edges,
// so the components computed once at the start rule out most searches (Dijkstra leaves many zero edges).
void CapacitatedAssignment::lexicographicPass() {
  bool components_known = false;
  auto sameComponent = [&](int j, int i) {
    if (!components_known) findZeroCostComponents();
    components_known = true;
    return component_[j] == component_[pursuerNode(i)];
  };
  fixed_ = removed_;
  closed_.assign(static_cast<std::size_t>(m_), 0);
  for (int j = 0; j < m_; ++j) {
    int kept = 0;
    for (int i = 0; i < n_ && kept < capacity_[j]; ++i) {
      if (fixed_[i]) continue;
      if (owner_[i] == j || (reduced(j, i) == 0 && sameComponent(j, i) && rotateIn(j, i))) {
        fixed_[i] = 1;
        ++kept;
      }
    }
    closed_[j] = 1;
  }
}

// The next residual edge of zero reduced cost out of u, scanning from `cursor` on; -1 when none is left.
int CapacitatedAssignment::nextZeroEdge(int u, int& cursor) const {
  if (u < m_) {
    while (cursor < n_) {
      const int q = cursor++;
      if (!removed_[q] && owner_[q] != u && reduced(u, q) == 0) return pursuerNode(q);
    }
    return -1;
  }
  if (u == sink_) {
    while (cursor < n_) {
      const int q = cursor++;
      if (owner_[q] >= 0 && potential_[pursuerNode(q)] == potential_[sink_]) return pursuerNode(q);
    }
    return -1;
  }
  if (cursor++ > 0) return -1;  // a pursuer has one edge out: back from its evader, or to the sink
  const int q = u - m_;
  if (owner_[q] >= 0) return reduced(owner_[q], q) == 0 ? owner_[q] : -1;
  return !removed_[q] && potential_[u] == potential_[sink_] ? sink_ : -1;
}

// Strongly connected components of the zero-cost residual graph (Tarjan, iterative) into component_.
void CapacitatedAssignment::findZeroCostComponents() {
  const auto nodes = static_cast<std::size_t>(m_ + n_ + 1);
  index_.assign(nodes, -1);
  low_.assign(nodes, 0);
  component_.assign(nodes, -1);
  cursor_.assign(nodes, 0);
  stack_.clear();
  path_.clear();
  int counter = 0, components = 0;
  auto enter = [&](int v) {
    index_[v] = low_[v] = counter++;
    stack_.push_back(v);
    path_.push_back(v);
  };
  for (int root = 0; root < static_cast<int>(nodes); ++root) {
    if (index_[root] >= 0) continue;
    enter(root);
    while (!path_.empty()) {
      const int u = path_.back();
      const int v = nextZeroEdge(u, cursor_[u]);
      if (v >= 0) {
        if (index_[v] < 0)
          enter(v);
        else if (component_[v] < 0)
          low_[u] = std::min(low_[u], index_[v]);  // v is still on the stack
        continue;
      }
      path_.pop_back();
      if (!path_.empty()) low_[path_.back()] = std::min(low_[path_.back()], low_[u]);
      if (low_[u] != index_[u]) continue;
      for (int w = -1; w != u;) {
        w = stack_.back();
        stack_.pop_back();
        component_[w] = components;
      }
      ++components;
    }
  }
}

// Searches the zero-cost residual graph for a path from pursuer i back to evader j (through the sink
// or other evaders) and, when found, applies the cycle j→i→…→j.
bool CapacitatedAssignment::rotateIn(int j, int i) {
  std::vector<int>& parent = search_parent_;
  std::vector<int>& queue = stack_;  // free once the components are known
  parent.assign(static_cast<std::size_t>(m_ + n_ + 1), -2);
  queue.assign(1, pursuerNode(i));
  parent[pursuerNode(i)] = j;
  int last = -1;  // the member of j that leaves
  for (std::size_t head = 0; head < queue.size() && last < 0; ++head) {
    const int u = queue[head];
    auto visit = [&](int v) {
      if (parent[v] == -2) {
        parent[v] = u;
        queue.push_back(v);
      }
    };
    if (u == sink_) {
      for (int q = 0; q < n_; ++q)
        if (owner_[q] >= 0 && !fixed_[q] && potential_[pursuerNode(q)] == potential_[sink_])
          visit(pursuerNode(q));
    } else if (u < m_) {
      for (int q = 0; q < n_; ++q)
        if (owner_[q] != u && !fixed_[q] && reduced(u, q) == 0) visit(pursuerNode(q));
    } else {
      const int q = u - m_;
      const int k = owner_[q];
      if (k < 0) {
        if (potential_[u] == potential_[sink_]) visit(sink_);
      } else if (!fixed_[q] && !closed_[k] && reduced(k, q) == 0) {  // cancelling costs nothing
        if (k == j)
          last = u;
        else
          visit(k);
      }
    }
  }
  if (last < 0) return false;
  // Apply along the path: an evader→pursuer step gives the pursuer to that evader, sink→pursuer frees it.
  for (int v = last; v != pursuerNode(i); v = parent[v]) {
    const int from = parent[v];
    if (v >= m_ && v < sink_) owner_[v - m_] = (from == sink_) ? -1 : from;
  }
  owner_[i] = j;
  return true;
}

}  // namespace pursuit::coordinator::detail
