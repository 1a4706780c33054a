#include "capacitated_assignment.hpp"

#include <algorithm>
#include <cassert>
#include <limits>
#include <queue>

namespace pursuit::coordinator::detail {
namespace {

constexpr std::int64_t kInf = std::numeric_limits<std::int64_t>::max() / 4;

// Nodes: evaders 0..m-1, pursuers m..m+n-1, the sink m+n. The source is implicit (it feeds evaders with
// capacity left). Edge costs are C − weight >= 0; every solution uses the same number of edges, so the
// constant does not move the optimum.
class Network {
 public:
  Network(const std::vector<std::vector<std::int64_t>>& weight, const std::vector<int>& capacity)
      : w_(weight), capacity_(capacity), m_(static_cast<int>(weight.size())),
        n_(m_ ? static_cast<int>(weight[0].size()) : 0), sink_(m_ + n_),
        potential_(static_cast<std::size_t>(m_ + n_ + 1), 0), owner_(static_cast<std::size_t>(n_), -1),
        load_(static_cast<std::size_t>(m_), 0) {
    for (const auto& row : w_)
      for (std::int64_t v : row) top_ = std::max(top_, v);
  }

  void solve() {
    int units = 0;
    for (int c : capacity_) units += c;
    for (int u = 0; u < units; ++u) augmentShortestPath();
    lexicographicPass();
  }

  AssignmentResult result() const {
    AssignmentResult r{owner_, 0};
    for (int i = 0; i < n_; ++i)
      if (owner_[i] >= 0) r.value += w_[owner_[i]][i];
    return r;
  }

 private:
  std::int64_t cost(int j, int i) const { return top_ - w_[j][i]; }
  int pursuerNode(int i) const { return m_ + i; }
  // Reduced cost of the evader→pursuer edge; zero on every edge some optimum may use.
  std::int64_t reduced(int j, int i) const { return cost(j, i) + potential_[j] - potential_[pursuerNode(i)]; }

  void augmentShortestPath() {
    const int nodes = m_ + n_ + 1;
    std::vector<std::int64_t> dist(static_cast<std::size_t>(nodes), kInf);
    std::vector<int> parent(static_cast<std::size_t>(nodes), -1);
    std::vector<char> done(static_cast<std::size_t>(nodes), 0);
    using Entry = std::pair<std::int64_t, int>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
    auto relax = [&](int v, std::int64_t d, int from) {
      if (d < dist[v]) {
        dist[v] = d;
        parent[v] = from;
        heap.emplace(d, v);
      }
    };
    for (int j = 0; j < m_; ++j)
      if (load_[j] < capacity_[j]) relax(j, -potential_[j], -1);
    while (!heap.empty()) {
      const auto [d, u] = heap.top();
      heap.pop();
      if (done[u] || d != dist[u]) continue;
      done[u] = 1;
      if (u == sink_) break;
      if (u < m_) {
        for (int i = 0; i < n_; ++i)
          if (owner_[i] != u) relax(pursuerNode(i), d + reduced(u, i), u);
      } else {
        const int i = u - m_;
        if (owner_[i] >= 0) relax(owner_[i], d - reduced(owner_[i], i), u);
        else relax(sink_, d + potential_[u] - potential_[sink_], u);
      }
    }
    assert(dist[sink_] < kInf);
    const std::int64_t reach = dist[sink_];
    for (int v = 0; v < nodes; ++v) potential_[v] += std::min(dist[v], reach);
    // Walk back: sink ← pursuer ← evader ← (pursuer moving on ← evader ...) ← source.
    int p = parent[sink_];
    while (true) {
      const int j = parent[p];
      owner_[p - m_] = j;
      if (parent[j] < 0) {
        ++load_[j];
        break;
      }
      p = parent[j];
    }
  }

  // Among all optima, fix evader by evader the smallest member ids: a member i of evader j is kept when a
  // cycle of zero reduced cost brings it in without touching what is already fixed.
  void lexicographicPass() {
    fixed_.assign(static_cast<std::size_t>(n_), 0);
    closed_.assign(static_cast<std::size_t>(m_), 0);
    for (int j = 0; j < m_; ++j) {
      int kept = 0;
      for (int i = 0; i < n_ && kept < capacity_[j]; ++i) {
        if (fixed_[i]) continue;
        if (owner_[i] == j || (reduced(j, i) == 0 && rotateIn(j, i))) {
          fixed_[i] = 1;
          ++kept;
        }
      }
      closed_[j] = 1;
    }
  }

  // Searches the zero-cost residual graph for a path from pursuer i back to evader j (through the sink
  // or other evaders) and, when found, applies the cycle j→i→…→j.
  bool rotateIn(int j, int i) {
    const int nodes = m_ + n_ + 1;
    std::vector<int> parent(static_cast<std::size_t>(nodes), -2);
    std::vector<int> queue{pursuerNode(i)};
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
          if (owner_[q] >= 0 && !fixed_[q] && potential_[pursuerNode(q)] == potential_[sink_]) visit(pursuerNode(q));
      } else if (u < m_) {
        for (int q = 0; q < n_; ++q)
          if (owner_[q] != u && !fixed_[q] && reduced(u, q) == 0) visit(pursuerNode(q));
      } else {
        const int q = u - m_;
        const int k = owner_[q];
        if (k < 0) {
          if (potential_[u] == potential_[sink_]) visit(sink_);
        } else if (!fixed_[q] && !closed_[k] && reduced(k, q) == 0) {  // cancelling costs nothing
          if (k == j) last = u;
          else visit(k);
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

  const std::vector<std::vector<std::int64_t>>& w_;
  const std::vector<int>& capacity_;
  int m_, n_, sink_;
  std::int64_t top_ = 0;
  std::vector<std::int64_t> potential_;
  std::vector<int> owner_;
  std::vector<int> load_;
  std::vector<char> fixed_;
  std::vector<char> closed_;
};

}  // namespace

AssignmentResult solveCapacitatedAssignment(const std::vector<std::vector<std::int64_t>>& weight,
                                            const std::vector<int>& capacity) {
  if (weight.empty()) return {};
  Network network(weight, capacity);
  network.solve();
  return network.result();
}

}  // namespace pursuit::coordinator::detail
