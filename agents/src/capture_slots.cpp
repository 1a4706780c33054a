#include "pursuit/agents/capture_slots.hpp"

#include <limits>

namespace pursuit::agents {
namespace {

struct Search {
  std::span<const Cell> members;
  std::span<const Cell> slots;
  std::vector<std::vector<int>> cost;  // [member][slot]
  std::vector<int> current, best;
  std::vector<char> taken;
  long long best_total = std::numeric_limits<long long>::max();

  void run(std::size_t m, long long total, std::size_t slots_left) {
    if (total >= best_total) return;  // strictly better only: the first optimum stays
    if (m == members.size()) {
      best_total = total;
      best = current;
      return;
    }
    for (std::size_t s = 0; s < slots.size(); ++s) {
      if (taken[s]) continue;
      taken[s] = 1;
      current[m] = static_cast<int>(s);
      run(m + 1, total + cost[m][s], slots_left - 1);
      taken[s] = 0;
    }
    // Going without a slot is allowed only when the remaining members outnumber the remaining slots.
    if (members.size() - m > slots_left) {
      current[m] = -1;
      run(m + 1, total, slots_left);
    }
  }
};

}  // namespace

std::vector<Cell> captureSlots(const world::Grid& grid, Cell evader) {
  std::vector<Cell> slots;
  for (Cell n : world::neighbours(evader))
    if (!grid.isObstacle(n)) slots.push_back(n);
  return slots;
}

std::vector<int> assignCaptureSlots(std::span<const Cell> members, std::span<const Cell> slots,
                                    world::GeodesicDistances& distances) {
  Search search{members,
                slots,
                {},
                std::vector<int>(members.size(), -1),
                std::vector<int>(members.size(), -1),
                std::vector<char>(slots.size(), 0)};
  search.cost.assign(members.size(), std::vector<int>(slots.size()));
  for (std::size_t s = 0; s < slots.size(); ++s)
    for (std::size_t m = 0; m < members.size(); ++m)
      search.cost[m][s] = distances.distance(members[m], slots[s]);
  search.run(0, 0, slots.size());
  return search.best;
}

std::optional<CaptureTarget> captureTarget(std::span<const Cell> members, int index, Cell evader,
                                           world::GeodesicDistances& distances) {
  const std::vector<Cell> slots = captureSlots(distances.grid(), evader);
  if (slots.empty()) return std::nullopt;
  return captureTarget(members, index, slots, assignCaptureSlots(members, slots, distances), distances);
}

std::optional<CaptureTarget> captureTarget(std::span<const Cell> members, int index,
                                           std::span<const Cell> slots, const std::vector<int>& assignment,
                                           world::GeodesicDistances& distances) {
  if (slots.empty()) return std::nullopt;
  if (assignment[index] >= 0) return CaptureTarget{slots[assignment[index]]};
  Cell nearest = slots.front();
  int nearest_d = std::numeric_limits<int>::max();
  for (Cell s : slots) {
    const int d = distances.distance(members[index], s);
    if (d < nearest_d) {
      nearest_d = d;
      nearest = s;
    }
  }
  return CaptureTarget{nearest, true};
}

}  // namespace pursuit::agents
