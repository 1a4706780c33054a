// Capture slots (DESIGN §6): the free neighbour cells of an evader, shared out within its group by the
// least total geodesic distance. Every member computes the same assignment from the same state.
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "pursuit/world/geodesic.hpp"

namespace pursuit::agents {

using world::Cell;

// The evader's neighbours that are inside the grid and not obstacles, in the order north, east, south, west.
std::vector<Cell> captureSlots(const world::Grid& grid, Cell evader);

// For members in ascending id: the index of the slot each one takes, or -1 when there are more members
// than slots. Minimizes the total geodesic distance; ties go to the first assignment in (member, slot) order.
std::vector<int> assignCaptureSlots(std::span<const Cell> members, std::span<const Cell> slots,
                                    world::GeodesicDistances& distances);

// The cell member `index` heads for: its slot, or (without one) the slot nearest to it; nullopt when the
// evader has no free neighbour at all.
struct CaptureTarget {
  Cell slot;
  bool spare = false;  // no slot of its own: the nearest, which another member takes
};
std::optional<CaptureTarget> captureTarget(std::span<const Cell> members, int index, Cell evader,
                                           world::GeodesicDistances& distances);
// The same, from the evader's `slots` and their `assignment` (assignCaptureSlots) already at hand.
std::optional<CaptureTarget> captureTarget(std::span<const Cell> members, int index,
                                           std::span<const Cell> slots, const std::vector<int>& assignment,
                                           world::GeodesicDistances& distances);

}  // namespace pursuit::agents
