// Private to world/: the exact geodesic distances to one target cell, found by a resumable A* search
// from the target (GeodesicDistances keeps one per target it was asked about). Each query for a cell
// searches only until that cell is settled, towards it (Manhattan heuristic, consistent on a 4-connected
// grid, so that every settled distance is exact, whatever the order of the queries); later queries resume
// the same search. Memory grows with the cells searched, not with the grid. One thread.
#pragma once

#include <cstdint>
#include <vector>

namespace pursuit::world::detail {

// The grid with a blocked border, so that a neighbour is an index offset and needs no bounds check.
struct PaddedGrid {
  int width = 0;                      // of the grid
  int stride = 0;                     // width + 2
  std::vector<std::uint8_t> blocked;  // (width + 2) × (height + 2), 1 = obstacle or border
  int index(int x, int y) const { return (y + 1) * stride + x + 1; }
};

class TargetSearch {
 public:
  static constexpr std::uint32_t kUnknown = 0xFFFFFFFF;

  // Starts over towards `target` (a padded index of a free cell); keeps the buffers' capacity.
  void reset(const PaddedGrid& grid, int target);
  // The exact distance from padded index `from` (a free cell) to the target, or kUnknown when no path exists.
  std::uint32_t distanceFrom(const PaddedGrid& grid, int from);
  int target() const { return target_; }
  std::size_t bytes() const;  // memory held

 private:
  struct Open {
    std::uint32_t f;
    std::uint32_t g;
    std::int32_t cell;
  };
  std::uint32_t* slot(int cell);  // its distance entry, inserted as kUnknown when absent
  std::uint32_t find(int cell) const;
  void retarget(const PaddedGrid& grid, int goal);
  void grow();
  std::uint32_t heuristic(const PaddedGrid& grid, int cell) const;

  int target_ = -1;
  int goal_ = -1;           // the cell the open list is ordered towards
  bool exhausted_ = false;  // every reachable cell is settled
  // Open addressing (linear probing) from cell to its best distance so far; the top bit marks it settled.
  std::vector<std::int32_t> keys_;  // -1: empty
  std::vector<std::uint32_t> values_;
  std::size_t size_ = 0;
  std::vector<Open> open_;  // a binary heap: the least f first, then the larger g (the deeper cell)
};

}  // namespace pursuit::world::detail
