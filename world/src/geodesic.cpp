#include "pursuit/world/geodesic.hpp"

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

void GeodesicDistances::compute(Cell target, std::vector<std::uint16_t>& field) const {
  field.assign(static_cast<std::size_t>(grid_.cellCount()), kNone);
  if (grid_.isObstacle(target)) return;
  std::vector<int> queue;
  queue.reserve(static_cast<std::size_t>(grid_.cellCount()));
  const int start = grid_.index(target);
  field[start] = 0;
  queue.push_back(start);
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const Cell c = grid_.cellAt(queue[head]);
    const std::uint16_t next = static_cast<std::uint16_t>(field[queue[head]] + 1);
    for (Cell n : neighbours(c)) {
      if (grid_.isObstacle(n)) continue;
      const int i = grid_.index(n);
      if (field[i] != kNone) continue;
      field[i] = next;
      queue.push_back(i);
    }
  }
}

}  // namespace pursuit::world
