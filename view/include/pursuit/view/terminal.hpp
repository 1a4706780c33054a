// The terminal face (ncurses): the grid scaled to the terminal (colours where the terminal has them,
// letters where not) and the side panel in text; it survives resizes. One thread only: the one that
// opened it.
#pragma once

#include <memory>

#include "pursuit/core/result.hpp"
#include "pursuit/view/run_model.hpp"

namespace pursuit::view {

enum class Key { kNone, kQuit, kPause, kStep, kFaster, kSlower };

class TerminalView {
 public:
  // Takes over the terminal; an error when stdout is not one (or TERM names none ncurses knows).
  static Result<std::unique_ptr<TerminalView>> open(bool controls);  // controls: a replay's keys shown
  virtual ~TerminalView() = default;                                 // gives the terminal back as it was

  virtual void draw(const RunModel& model) = 0;  // redraws when the model or the terminal's size changed
  virtual Key poll() = 0;                        // never waits; a resize is handled here
};

}  // namespace pursuit::view
