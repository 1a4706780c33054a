// The terminal face's layout: the largest scale at which the grid fits beside the panel.
#include "terminal_layout.hpp"

#include <algorithm>

namespace pursuit::view::term {

namespace {

int ceilDiv(int a, int b) { return (a + b - 1) / b; }

// Screen cells for the grid within room_cols × room_rows: 2 columns a cell when it fits so, else 1, else
// blocks of grid cells (the fewest that fit, each direction on its own).
void scaleGrid(Layout& l, int room_cols, int room_rows, int width, int height) {
  if (width <= 0 || height <= 0) {  // no map yet: the frame stays empty
    l.grid_cols = std::min(room_cols, 20);
    l.grid_rows = std::min(room_rows, 10);
    return;
  }
  if (2 * width <= room_cols && height <= room_rows) {
    l.cell_w = 2;
  } else if (width > room_cols || height > room_rows) {
    l.block_w = ceilDiv(width, room_cols);
    l.block_h = ceilDiv(height, room_rows);
  }
  l.grid_cols = ceilDiv(width, l.block_w) * l.cell_w;
  l.grid_rows = ceilDiv(height, l.block_h);
}

}  // namespace

Layout layoutFor(int cols, int rows, int width, int height) {
  Layout l;
  l.cols = cols;
  l.rows = rows;
  if (cols < kMinCols || rows < kMinRows) {
    l.too_small = true;
    return l;
  }
  // Frame (2 columns, 2 rows), a gap before the panel, the legend on the last row.
  const int room_cols = cols - kMinPanel - 3;
  const int room_rows = rows - 3;
  scaleGrid(l, room_cols, room_rows, width, height);
  l.grid_x = 1;
  l.grid_y = 1;
  l.panel_x = l.grid_cols + 3;
  l.panel_w = cols - l.panel_x;
  l.panel_rows = rows - 1;
  l.legend_y = rows - 1;
  return l;
}

}  // namespace pursuit::view::term
