// Readable GoogleTest failure messages for coordinator types.
#pragma once

#include <ostream>

#include "pursuit/coordinator/coalition.hpp"

namespace pursuit::coordinator {
inline void PrintTo(const Group& g, std::ostream* os) {
  *os << "{evader " << g.evader << ":";
  for (auto id : g.pursuers) *os << " " << id;
  *os << "}";
}
}  // namespace pursuit::coordinator
