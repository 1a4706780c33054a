// Whether the terminal named by TERM is one ncurses can drive, asked of terminfo so that a bad TERM is an
// error to report rather than ncurses ending the process. Kept apart because <term.h> defines macros
// (lines, columns, ...) that no other file should see. Call before newterm, from the thread that will own
// the terminal.
#pragma once

#include "pursuit/core/result.hpp"

namespace pursuit::view::term {

// An error naming TERM when it is unset, unknown to terminfo, or too simple to move the cursor (dumb).
Status probeTerminal(int fd);

}  // namespace pursuit::view::term
