// Tying memory (DESIGN §4): the experience of exact member sets on tasks, kept across episodes of a run.
// Owned by one thread; not thread-safe.
#pragma once

#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "pursuit/coordinator/coalition.hpp"

namespace pursuit::coordinator {

class TyingTable {
 public:
  TyingTable(double y1, double y2) : y1_(y1), y2_(y2) {}

  // Tying(G, j); 0 for a group that never captured j. `members` in any order.
  double value(std::uint32_t evader, std::vector<std::uint32_t> members) const;
  // Group `members` captured evader j: eq. (3).
  void recordCapture(std::uint32_t evader, std::vector<std::uint32_t> members);
  // Every non-zero entry, ascending (evader, members): the solvers' input.
  std::vector<TyingEntry> entries() const;

 private:
  double y1_, y2_;
  std::map<std::pair<std::uint32_t, std::vector<std::uint32_t>>, double> values_;
};

}  // namespace pursuit::coordinator
