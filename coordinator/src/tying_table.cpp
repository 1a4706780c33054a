#include "pursuit/coordinator/tying_table.hpp"

#include <algorithm>

namespace pursuit::coordinator {

double TyingTable::value(std::uint32_t evader, std::vector<std::uint32_t> members) const {
  std::sort(members.begin(), members.end());
  auto it = values_.find({evader, members});
  return it == values_.end() ? 0.0 : it->second;
}

void TyingTable::recordCapture(std::uint32_t evader, std::vector<std::uint32_t> members) {
  std::sort(members.begin(), members.end());
  double& tying = values_[{evader, std::move(members)}];
  tying = updatedTaskAcquaintance(tying, y1_, y2_);
}

std::vector<TyingEntry> TyingTable::entries() const {
  std::vector<TyingEntry> out;
  for (const auto& [key, v] : values_)
    if (v > 0) out.push_back(TyingEntry{key.first, key.second, v});
  return out;
}

}  // namespace pursuit::coordinator
