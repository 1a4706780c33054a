// The terminal face (ncurses): the grid scaled to the terminal (colours where the terminal has them,
// letters where not) and the side panel in text; it survives resizes. One thread only: the one that
// opened it.
#pragma once

#include <memory>
#include <string>

#include "pursuit/core/result.hpp"
#include "pursuit/view/run_model.hpp"

namespace pursuit::view {

enum class Key { kNone, kQuit, kPause, kStep, kFaster, kSlower };

class TerminalView {
 public:
  // Takes over the terminal; an error when stdout is not one (or TERM names none ncurses knows, or one too
  // simple to drive), the terminal untouched then. Keys come from stdin, or /dev/tty when stdin is no
  // terminal. One view at a time. NO_COLOR set (no-color.org): letters only, as on a terminal without
  // colours.
  static Result<std::unique_ptr<TerminalView>> open(bool controls);  // controls: a replay's keys shown
  virtual ~TerminalView() = default;                                 // gives the terminal back as it was

  virtual void draw(const RunModel& model) = 0;  // redraws when the model or the terminal's size changed
  virtual Key poll() = 0;                        // never waits; a resize is handled here
  // A replay's state beside its keys ("paused", "playing x2"); drawn with the next draw(). Empty: none.
  virtual void showPlayback(const std::string& text) = 0;
};

}  // namespace pursuit::view
