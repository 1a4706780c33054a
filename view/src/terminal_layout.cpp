// The terminal face's layout: the grid as large as the room beside the panel allows, never more than two
// screen columns a cell.
#include "terminal_layout.hpp"

#include <algorithm>

namespace pursuit::view::term {

namespace {

// Screen cells for the grid within room_cols × room_rows: 2 columns a cell when it fits so (a cell then
// looks square), else one a cell, else as many as the room has, each showing a block of cells.
void scaleGrid(Layout& l, int room_cols, int room_rows) {
  if (l.map_w <= 0 || l.map_h <= 0) {  // no map yet: an empty frame
    l.map_w = l.map_h = 0;
    l.grid_cols = std::min(room_cols, 20);
    l.grid_rows = std::min(room_rows, 10);
    return;
  }
  if (2 * l.map_w <= room_cols && l.map_h <= room_rows) l.cell_w = 2;
  l.grid_cols = std::min(room_cols, l.map_w * l.cell_w);
  l.grid_rows = std::min(room_rows, l.map_h);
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
  l.map_w = width;
  l.map_h = height;
  // The frame (2 columns, 2 rows), a gap before the panel, the legend on the last row.
  scaleGrid(l, cols - kMinPanel - 3, rows - 3);
  l.grid_x = 1;
  l.grid_y = 1;
  l.panel_x = l.grid_cols + 3;
  l.panel_w = cols - l.panel_x;
  l.panel_rows = rows - 1;
  l.legend_y = rows - 1;
  return l;
}

}  // namespace pursuit::view::term
