// The terminfo check before the terminal face takes the terminal (setupterm with an error code, which
// returns where initscr would exit).
#include "terminal_probe.hpp"

#include <curses.h>
#include <term.h>

#include <cstdlib>
#include <string>

namespace pursuit::view::term {

Status probeTerminal(int fd) {
  const char* name = std::getenv("TERM");
  if (name == nullptr || *name == '\0') return Error{"the terminal view needs TERM (it is not set)"};
  const std::string term = name;
  int code = 0;
  if (setupterm(name, fd, &code) != OK) {
    if (code == -1) return Error{"TERM='" + term + "': no terminfo database found"};
    return Error{"TERM='" + term + "': terminfo knows no such terminal, or it is too simple to drive"};
  }
  const bool moves_cursor = cursor_address != nullptr && clear_screen != nullptr;
  del_curterm(cur_term);  // newterm loads its own
  if (!moves_cursor) return Error{"TERM='" + term + "' cannot move the cursor or clear the screen"};
  return {};
}

}  // namespace pursuit::view::term
