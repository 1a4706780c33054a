#include "target_search.hpp"

#include <algorithm>
#include <cstdlib>

namespace pursuit::world::detail {
namespace {
constexpr std::uint32_t kSettled = 0x80000000u;
constexpr std::size_t kMinCapacity = 64;
constexpr int kNearGoal = 4;  // cells (Manhattan) from the open list's goal that need no re-ordering

// The heap's order: true when `a` comes after `b` (a larger f, or the same f and a shallower g).
bool after(const auto& a, const auto& b) { return a.f > b.f || (a.f == b.f && a.g < b.g); }

std::size_t hashOf(std::int32_t cell, std::size_t mask) {
  return (static_cast<std::uint32_t>(cell) * 0x9E3779B1u) & mask;
}
}  // namespace

void TargetSearch::reset(const PaddedGrid& grid, int target) {
  target_ = target;
  exhausted_ = false;
  if (keys_.size() < kMinCapacity) {
    keys_.assign(kMinCapacity, -1);
    values_.assign(kMinCapacity, kUnknown);
  } else {
    std::fill(keys_.begin(), keys_.end(), -1);
  }
  size_ = 0;
  open_.clear();
  goal_ = target;
  *slot(target) = 0;
  open_.push_back({heuristic(grid, target), 0, target});
}

std::uint32_t TargetSearch::find(int cell) const {
  const std::size_t mask = keys_.size() - 1;
  for (std::size_t i = hashOf(cell, mask);; i = (i + 1) & mask) {
    if (keys_[i] == cell) return values_[i];
    if (keys_[i] < 0) return kUnknown;
  }
}

std::uint32_t* TargetSearch::slot(int cell) {
  if (2 * (size_ + 1) > keys_.size()) grow();
  const std::size_t mask = keys_.size() - 1;
  for (std::size_t i = hashOf(cell, mask);; i = (i + 1) & mask) {
    if (keys_[i] == cell) return &values_[i];
    if (keys_[i] < 0) {
      keys_[i] = cell;
      values_[i] = kUnknown;
      ++size_;
      return &values_[i];
    }
  }
}

void TargetSearch::grow() {
  std::vector<std::int32_t> keys(keys_.size() * 2, -1);
  std::vector<std::uint32_t> values(keys.size(), kUnknown);
  const std::size_t mask = keys.size() - 1;
  for (std::size_t k = 0; k < keys_.size(); ++k) {
    if (keys_[k] < 0) continue;
    std::size_t i = hashOf(keys_[k], mask);
    while (keys[i] >= 0) i = (i + 1) & mask;
    keys[i] = keys_[k];
    values[i] = values_[k];
  }
  keys_.swap(keys);
  values_.swap(values);
}

std::uint32_t TargetSearch::heuristic(const PaddedGrid& grid, int cell) const {
  const int dx = cell % grid.stride - goal_ % grid.stride;
  const int dy = cell / grid.stride - goal_ / grid.stride;
  return static_cast<std::uint32_t>(std::abs(dx) + std::abs(dy));
}

void TargetSearch::retarget(const PaddedGrid& grid, int goal) {
  goal_ = goal;
  for (Open& o : open_) o.f = o.g + heuristic(grid, o.cell);
  std::make_heap(open_.begin(), open_.end(), [](const Open& a, const Open& b) { return after(a, b); });
}

std::uint32_t TargetSearch::distanceFrom(const PaddedGrid& grid, int from) {
  if (const std::uint32_t known = find(from); known != kUnknown && (known & kSettled))
    return known & ~kSettled;
  if (exhausted_) return kUnknown;
  // Any consistent heuristic settles exact distances, so a cell near the goal the open list is ordered
  // towards is reached without ordering it again (a neighbour of the last cell asked, a member of its group).
  if (goal_ != from) {
    const int dx = from % grid.stride - goal_ % grid.stride, dy = from / grid.stride - goal_ / grid.stride;
    if (std::abs(dx) + std::abs(dy) > kNearGoal) retarget(grid, from);
  }
  const auto order = [](const Open& a, const Open& b) { return after(a, b); };
  const int offsets[4] = {-grid.stride, 1, grid.stride, -1};
  while (!open_.empty()) {
    std::pop_heap(open_.begin(), open_.end(), order);
    const Open e = open_.back();
    open_.pop_back();
    std::uint32_t* best = slot(e.cell);
    if ((*best & kSettled) || *best < e.g) continue;  // settled already, or a stale entry
    *best = e.g | kSettled;
    for (int off : offsets) {
      const int n = e.cell + off;
      if (grid.blocked[static_cast<std::size_t>(n)]) continue;
      const std::uint32_t g = e.g + 1;
      std::uint32_t* seen = slot(n);
      if (*seen != kUnknown && ((*seen & kSettled) || *seen <= g)) continue;
      *seen = g;
      open_.push_back({g + heuristic(grid, n), g, n});
      std::push_heap(open_.begin(), open_.end(), order);
    }
    if (e.cell == from) return e.g;
  }
  exhausted_ = true;
  return kUnknown;
}

std::size_t TargetSearch::bytes() const {
  return keys_.capacity() * sizeof(std::int32_t) + values_.capacity() * sizeof(std::uint32_t) +
         open_.capacity() * sizeof(Open);
}

}  // namespace pursuit::world::detail
