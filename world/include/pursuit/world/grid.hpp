// The static grid of the game (DESIGN §3): W×H cells, x to the east, y to the south, (0,0) top-left.
// A Grid is immutable after construction by its owner; const methods are safe from any thread.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

namespace pursuit::world {

struct Cell {
  int x = 0;
  int y = 0;
  friend bool operator==(const Cell&, const Cell&) = default;
};

// The five moves; numeric values are the wire encoding (MoveIntent.action).
enum class Action : std::uint8_t { kStay = 0, kNorth = 1, kEast = 2, kSouth = 3, kWest = 4 };
inline constexpr std::array<Action, 5> kAllActions = {Action::kStay, Action::kNorth, Action::kEast,
                                                      Action::kSouth, Action::kWest};
inline constexpr std::array<Action, 4> kMoves = {Action::kNorth, Action::kEast, Action::kSouth,
                                                 Action::kWest};

Cell step(Cell from, Action action);
std::string_view actionName(Action action);
// The four neighbours in the order north, east, south, west.
std::array<Cell, 4> neighbours(Cell c);

// D_max of DESIGN §4: the diagonal of a width × height grid, sqrt((W-1)^2 + (H-1)^2); 0 for 1 × 1.
double maxDistance(int width, int height);

class Grid {
 public:
  Grid(int width, int height);  // all cells free; width, height >= 1

  int width() const { return width_; }
  int height() const { return height_; }
  int cellCount() const { return width_ * height_; }
  bool inside(Cell c) const { return c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_; }
  // True for an obstacle cell and for any cell outside the grid.
  bool isObstacle(Cell c) const { return !inside(c) || cells_[index(c)] != 0; }
  void setObstacle(Cell c, bool obstacle);
  int index(Cell c) const { return c.y * width_ + c.x; }
  Cell cellAt(int index) const { return {index % width_, index / width_}; }
  int obstacleCount() const;
  // D_max of DESIGN §4 (maxDistance below).
  double maxDistance() const { return pursuit::world::maxDistance(width_, height_); }
  // Row-major, 1 = obstacle (the GridMap.cells wire layout).
  const std::vector<std::uint8_t>& cells() const { return cells_; }

 private:
  int width_;
  int height_;
  std::vector<std::uint8_t> cells_;
};

double euclideanDistance(Cell a, Cell b);

}  // namespace pursuit::world
