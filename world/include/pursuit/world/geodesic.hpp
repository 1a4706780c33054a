// Geodesic (4-connected, obstacle-avoiding) distances on a static Grid; agents are not obstacles here.
// Two ways, the same exact values:
// * complete (precomputeAll, for small grids): every free cell's whole field, looked up;
// * otherwise one resumable A* search per target cell asked about (world/src/target_search.hpp), which
//   searches only what the queries need. Searches are shared by every caller of the instance (in process,
//   every agent), kept up to a memory budget and dropped least recently used first.
// Not thread-safe: one instance per thread.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "pursuit/world/grid.hpp"

namespace pursuit::world {

namespace detail {
class TargetSearch;
struct PaddedGrid;
}  // namespace detail

class GeodesicDistances {
 public:
  static constexpr int kUnreachable = 1 << 20;  // above any distance of a grid of 2^20 cells
  static constexpr std::size_t kDefaultBudget = std::size_t{256} << 20;

  // Keeps the searches of at most `max_targets` targets (0: no bound but the budget) and at most
  // `budget_bytes` of them (the least recently used target's search goes first; one is always kept).
  explicit GeodesicDistances(const Grid& grid, std::size_t max_targets = 0,
                             std::size_t budget_bytes = kDefaultBudget);
  ~GeodesicDistances();
  GeodesicDistances(const GeodesicDistances&) = delete;
  GeodesicDistances& operator=(const GeodesicDistances&) = delete;

  // Geodesic distance from `from` to `to`; kUnreachable if either is an obstacle or no path exists.
  int distance(Cell from, Cell to);
  // The whole field of distances to `target` (grids under 65,535 cells), indexed by Grid::index, 0xFFFF
  // where unreachable; valid until the next call. A lookup when complete(), else a search of the whole grid.
  const std::vector<std::uint16_t>& fieldTo(Cell target);
  const Grid& grid() const { return grid_; }
  // Computes the field of every free cell now (memory: 2 · cells² bytes), so that later calls only look up.
  // Meant for small grids in the simulator; does nothing on a grid of 65,535 cells or more.
  void precomputeAll();
  // True when every free cell's field is held (after precomputeAll): lookups never search.
  bool complete() const { return complete_; }
  // The connected part of the free grid `c` lies in (-1 for an obstacle or outside): two cells are joined by
  // a path exactly when their parts are equal. Labelled once, at the first call.
  int component(Cell c);
  // Memory held by the searches now, and the targets searched (for the benchmarks and the tests).
  std::size_t searchBytes() const { return bytes_; }
  std::size_t searchedTargets() const { return live_; }

 private:
  static constexpr std::uint16_t kNone = 0xFFFF;
  void computeField(Cell target, std::vector<std::uint16_t>& field);
  detail::TargetSearch& searchTo(int target_index);
  void touch(int search);
  void evictOne(int keep);

  const Grid& grid_;
  std::unique_ptr<detail::PaddedGrid> padded_;
  std::size_t max_targets_;
  std::size_t budget_;
  bool complete_ = false;
  std::vector<std::unique_ptr<std::vector<std::uint16_t>>> fields_;  // complete: by target index
  std::vector<std::uint16_t> scratch_field_;                         // fieldTo when not complete
  // The searches: a pool, each with its target, in a least-recently-used list (prev_/next_, -1 ends).
  std::vector<std::unique_ptr<detail::TargetSearch>> searches_;
  std::vector<std::int32_t> search_of_;  // by target index: its search, or -1
  std::vector<std::int32_t> prev_, next_;
  std::vector<std::int32_t> free_;  // searches not in use
  std::int32_t newest_ = -1, oldest_ = -1;
  std::size_t live_ = 0;
  std::size_t bytes_ = 0;
  std::vector<std::int32_t> component_;  // by grid index, -1 for an obstacle; empty until labelled
};

}  // namespace pursuit::world
