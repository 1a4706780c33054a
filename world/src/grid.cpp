#include "pursuit/world/grid.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace pursuit::world {

Cell step(Cell from, Action action) {
  switch (action) {
    case Action::kNorth:
      return {from.x, from.y - 1};
    case Action::kEast:
      return {from.x + 1, from.y};
    case Action::kSouth:
      return {from.x, from.y + 1};
    case Action::kWest:
      return {from.x - 1, from.y};
    case Action::kStay:
      break;
  }
  return from;
}

std::string_view actionName(Action action) {
  switch (action) {
    case Action::kNorth:
      return "north";
    case Action::kEast:
      return "east";
    case Action::kSouth:
      return "south";
    case Action::kWest:
      return "west";
    case Action::kStay:
      break;
  }
  return "stay";
}

std::array<Cell, 4> neighbours(Cell c) {
  return {Cell{c.x, c.y - 1}, Cell{c.x + 1, c.y}, Cell{c.x, c.y + 1}, Cell{c.x - 1, c.y}};
}

Grid::Grid(int width, int height)
    : width_(width), height_(height), cells_(static_cast<size_t>(width) * height, 0) {
  assert(width >= 1 && height >= 1);
}

void Grid::setObstacle(Cell c, bool obstacle) {
  assert(inside(c));
  cells_[index(c)] = obstacle ? 1 : 0;
}

int Grid::obstacleCount() const {
  return static_cast<int>(std::count(cells_.begin(), cells_.end(), std::uint8_t{1}));
}

double maxDistance(int width, int height) {
  return std::hypot(static_cast<double>(width - 1), static_cast<double>(height - 1));
}

double euclideanDistance(Cell a, Cell b) {
  return std::hypot(static_cast<double>(a.x - b.x), static_cast<double>(a.y - b.y));
}

}  // namespace pursuit::world
