#include "pursuit/world/geodesic.hpp"

#include <algorithm>
#include <cassert>

namespace pursuit::world {

GeodesicDistances::GeodesicDistances(const Grid& grid, std::size_t max_fields)
    : grid_(grid),
      max_fields_(max_fields == 0 ? static_cast<std::size_t>(grid.cellCount()) : max_fields),
      fields_(static_cast<std::size_t>(grid.cellCount())),
      last_used_(static_cast<std::size_t>(grid.cellCount()), 0) {
  assert(grid.cellCount() < kNone);
}

int GeodesicDistances::distance(Cell from, Cell to) {
  if (grid_.isObstacle(from) || grid_.isObstacle(to)) return kUnreachable;
  const std::uint16_t d = fieldTo(to)[grid_.index(from)];
  return d == kNone ? kUnreachable : d;
}

const std::vector<std::uint16_t>& GeodesicDistances::fieldTo(Cell target) {
  assert(grid_.inside(target));
  const int index = grid_.index(target);
  auto& slot = fields_[index];
  last_used_[index] = ++clock_;
  if (!slot) {
    std::unique_ptr<std::vector<std::uint16_t>> reuse;
    if (cached_ >= max_fields_) {  // bounded memory: the least recently used field makes room
      std::size_t oldest = 0;
      std::uint64_t age = UINT64_MAX;
      for (std::size_t i = 0; i < fields_.size(); ++i)
        if (fields_[i] && static_cast<int>(i) != index && last_used_[i] < age) {
          age = last_used_[i];
          oldest = i;
        }
      reuse = std::move(fields_[oldest]);
      --cached_;
    }
    slot = reuse ? std::move(reuse) : std::make_unique<std::vector<std::uint16_t>>();
    compute(target, *slot);
    ++cached_;
  }
  return *slot;
}

void GeodesicDistances::precomputeAll() {
  if (max_fields_ < static_cast<std::size_t>(grid_.cellCount())) return;
  for (int i = 0; i < grid_.cellCount(); ++i)
    if (!grid_.isObstacle(grid_.cellAt(i))) fieldTo(grid_.cellAt(i));
  complete_ = true;
}

std::vector<std::uint16_t> GeodesicDistances::nearestOf(const std::vector<Cell>& sources) const {
  std::vector<std::uint16_t> field(static_cast<std::size_t>(grid_.cellCount()), kNone);
  std::vector<int> queue;
  queue.reserve(static_cast<std::size_t>(grid_.cellCount()));
  for (Cell s : sources) {
    if (grid_.isObstacle(s) || field[grid_.index(s)] == 0) continue;
    field[grid_.index(s)] = 0;
    queue.push_back(grid_.index(s));
  }
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const Cell c = grid_.cellAt(queue[head]);
    const auto next = static_cast<std::uint16_t>(field[queue[head]] + 1);
    for (Cell n : neighbours(c)) {
      if (grid_.isObstacle(n)) continue;
      const int i = grid_.index(n);
      if (field[i] != kNone) continue;
      field[i] = next;
      queue.push_back(i);
    }
  }
  return field;
}

void GeodesicDistances::compute(Cell target, std::vector<std::uint16_t>& field) const {
  // Breadth-first search over a copy of the grid with a blocked border, so that a neighbour is an index
  // offset and needs no bounds check.
  const int w = grid_.width(), h = grid_.height(), stride = w + 2;
  if (padded_.empty()) {
    padded_.assign(static_cast<std::size_t>(stride) * (h + 2), 1);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) padded_[(y + 1) * stride + x + 1] = grid_.isObstacle({x, y}) ? 1 : 0;
  }
  field.assign(static_cast<std::size_t>(grid_.cellCount()), kNone);
  if (grid_.isObstacle(target)) return;
  std::vector<std::uint16_t> dist(padded_.size(), kNone);
  queue_.resize(static_cast<std::size_t>(grid_.cellCount()));
  const int offsets[4] = {-stride, 1, stride, -1};
  std::size_t head = 0, tail = 0;
  const int start = (target.y + 1) * stride + target.x + 1;
  dist[start] = 0;
  queue_[tail++] = start;
  while (head < tail) {
    const int c = queue_[head++];
    const std::uint16_t next = static_cast<std::uint16_t>(dist[c] + 1);
    for (int k = 0; k < 4; ++k) {
      const int n = c + offsets[k];
      if (padded_[n] || dist[n] != kNone) continue;
      dist[n] = next;
      queue_[tail++] = n;
    }
  }
  for (int y = 0; y < h; ++y)
    std::copy_n(dist.begin() + (y + 1) * stride + 1, w, field.begin() + static_cast<std::ptrdiff_t>(y) * w);
}

}  // namespace pursuit::world
