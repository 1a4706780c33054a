// Readable GoogleTest failure messages for world types.
#pragma once

#include <ostream>

#include "pursuit/world/grid.hpp"

namespace pursuit::world {
inline void PrintTo(const Cell& c, std::ostream* os) { *os << "(" << c.x << ", " << c.y << ")"; }
inline void PrintTo(Action a, std::ostream* os) { *os << actionName(a); }
}  // namespace pursuit::world
