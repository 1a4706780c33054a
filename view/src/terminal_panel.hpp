// The terminal face's side panel and legend as lines of text: the source and status, the run's settings,
// the latest state, the epoch's agreement, the coalition, each pursuer's Ω, captures and losses, and a
// replay's keys. Pure; any thread.
#pragma once

#include <string>
#include <vector>

#include "pursuit/view/run_model.hpp"
#include "terminal_grid.hpp"

namespace pursuit::view::term {

struct PanelLine {
  std::string text;
  int colour = -1;  // an evader's palette index, -1 the default
  bool bold = false;
};

struct PanelOptions {
  bool controls = false;  // a replay: the keys at the bottom
  std::string playback;   // a replay's state ("paused", "x2"), shown with the keys; may be empty
};

// At most l.panel_rows lines of at most l.panel_w characters; what does not fit is cut from the bottom up
// (the keys stay).
std::vector<PanelLine> panelLines(const RunModel& model, const Palette& palette, const Layout& l,
                                  const PanelOptions& o);

// The last row: what the letters mean, cut to `width`.
std::string legendLine(const Palette& palette, int width);

}  // namespace pursuit::view::term
