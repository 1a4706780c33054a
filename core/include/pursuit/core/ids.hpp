// Sets of agent ids held as sorted vectors without duplicates, the form of every id list on the wire
// (views, groups, vote views). Header-only.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

namespace pursuit {

// Whether `id` is in `sorted` (ascending); O(log n).
inline bool contains(const std::vector<std::uint32_t>& sorted, std::uint32_t id) {
  return std::binary_search(sorted.begin(), sorted.end(), id);
}

// Whether `id` is in `ids`, a list in any order (the captured and refused ids of a world state); O(n).
inline bool listedIn(const std::vector<std::uint32_t>& ids, std::uint32_t id) {
  return std::find(ids.begin(), ids.end(), id) != ids.end();
}

// Whether `ids` is ascending without duplicates.
inline bool isSortedSet(const std::vector<std::uint32_t>& ids) {
  return std::is_sorted(ids.begin(), ids.end()) && std::adjacent_find(ids.begin(), ids.end()) == ids.end();
}

}  // namespace pursuit
