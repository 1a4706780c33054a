// Where the terminal face puts things: the grid (framed, scaled to the room left beside the side panel),
// the panel and the legend line, for a terminal of a given size. Pure; any thread.
#pragma once

namespace pursuit::view::term {

inline constexpr int kMinCols = 40;  // below these, the face only says "terminal too small"
inline constexpr int kMinRows = 10;
inline constexpr int kMinPanel = 28;  // the panel's columns at least

struct Layout {
  bool too_small = false;
  int cols = 0, rows = 0;            // the terminal
  int grid_x = 0, grid_y = 0;        // the first screen cell of the grid (inside its frame)
  int grid_cols = 0, grid_rows = 0;  // screen cells the grid takes
  int cell_w = 1;                    // screen columns per grid cell (2 when the grid is small: square look)
  int map_w = 0, map_h = 0;          // the grid's cells
  int panel_x = 0, panel_w = 0, panel_rows = 0;
  int legend_y = 0;  // the last row

  // The block of grid cells a screen cell shows: when the grid is larger than the room, screen column c
  // shows the grid columns x with x * blocks / map_w == c (blocks of one or more, as even as can be).
  int blockCols() const { return grid_cols / cell_w; }
  int blockOfX(int x) const { return static_cast<int>(static_cast<long long>(x) * blockCols() / map_w); }
  int blockOfY(int y) const { return static_cast<int>(static_cast<long long>(y) * grid_rows / map_h); }
  bool scaledDown() const { return blockCols() < map_w || grid_rows < map_h; }
};

// The layout of a grid of width×height cells on a cols×rows terminal (a grid of 0×0: no run yet).
Layout layoutFor(int cols, int rows, int width, int height);

}  // namespace pursuit::view::term
