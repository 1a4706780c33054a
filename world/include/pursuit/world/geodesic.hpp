// Geodesic (4-connected, obstacle-avoiding) distances on a static Grid, by breadth-first search.
// Distance fields are computed on demand, one per target cell, and cached (least recently used out when the
// bound is reached); agents are not obstacles here.
// Not thread-safe: one instance per thread (each agent loop owns its own).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "pursuit/world/grid.hpp"

namespace pursuit::world {

class GeodesicDistances {
 public:
  static constexpr int kUnreachable = 1 << 20;

  // max_fields bounds the cache (each field is 2 bytes per cell); 0 means one field per cell.
  explicit GeodesicDistances(const Grid& grid, std::size_t max_fields = 0);

  // Geodesic distance from `from` to `to`; kUnreachable if either is an obstacle or no path exists.
  int distance(Cell from, Cell to);
  // The whole field of distances to `target`, indexed by Grid::index; valid until the next call.
  const std::vector<std::uint16_t>& fieldTo(Cell target);
  const Grid& grid() const { return grid_; }
  // Computes the field of every free cell now (memory: 2 · cells² bytes), so that later calls only look up.
  // Meant for small grids in the simulator; does nothing when the cache is bounded below one field per cell.
  void precomputeAll();
  // True when every free cell's field is held (after precomputeAll): lookups never search.
  bool complete() const { return complete_; }
  // Distances from every cell to the nearest of `sources` (multi-source breadth-first search), indexed by
  // Grid::index, 0xFFFF where none is reachable. One search, whatever the number of sources.
  std::vector<std::uint16_t> nearestOf(const std::vector<Cell>& sources) const;

 private:
  static constexpr std::uint16_t kNone = 0xFFFF;
  void compute(Cell target, std::vector<std::uint16_t>& field) const;

  const Grid& grid_;
  std::size_t max_fields_;
  std::size_t cached_ = 0;
  bool complete_ = false;
  std::uint64_t clock_ = 0;
  std::vector<std::unique_ptr<std::vector<std::uint16_t>>> fields_;  // by target index
  std::vector<std::uint64_t> last_used_;                             // by target index, for eviction
  mutable std::vector<std::uint8_t> padded_;  // the grid with a blocked border, built on first use
  mutable std::vector<int> queue_;            // BFS scratch
};

}  // namespace pursuit::world
