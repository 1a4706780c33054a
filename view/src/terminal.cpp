// Placeholder until the terminal view lands (development skeleton; replaced before anything ships).
#include "pursuit/view/terminal.hpp"

namespace pursuit::view {

Result<std::unique_ptr<TerminalView>> TerminalView::open(bool) { return Error{"not built yet"}; }

}  // namespace pursuit::view
