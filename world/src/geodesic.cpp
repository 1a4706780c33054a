#include "pursuit/world/geodesic.hpp"

#include <algorithm>
#include <cassert>

namespace pursuit::world {

GeodesicDistances::GeodesicDistances(const Grid& grid, std::size_t max_fields)
    : grid_(grid),
      max_fields_(max_fields == 0 ? static_cast<std::size_t>(grid.cellCount()) : max_fields),
      fields_(static_cast<std::size_t>(grid.cellCount())) {
  assert(grid.cellCount() < kNone);
}

int GeodesicDistances::distance(Cell from, Cell to) {
  if (grid_.isObstacle(from) || grid_.isObstacle(to)) return kUnreachable;
  const std::uint16_t d = fieldTo(to)[grid_.index(from)];
  return d == kNone ? kUnreachable : d;
}

const std::vector<std::uint16_t>& GeodesicDistances::fieldTo(Cell target) {
  assert(grid_.inside(target));
  auto& slot = fields_[grid_.index(target)];
  if (!slot) {
    if (cached_ >= max_fields_) {  // bounded memory: start the cache afresh
      for (auto& f : fields_) f.reset();
      cached_ = 0;
    }
    slot = std::make_unique<std::vector<std::uint16_t>>();
    compute(target, *slot);
    ++cached_;
  }
  return *slot;
}

void GeodesicDistances::precomputeAll() {
  if (max_fields_ < static_cast<std::size_t>(grid_.cellCount())) return;
  for (int i = 0; i < grid_.cellCount(); ++i)
    if (!grid_.isObstacle(grid_.cellAt(i))) fieldTo(grid_.cellAt(i));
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
