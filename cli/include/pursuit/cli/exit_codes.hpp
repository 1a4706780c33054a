// The exit statuses of `pursuit`, one definition each (README "Commands"; supervisors act on them).
#pragma once

namespace pursuit::cli {

inline constexpr int kUsageError = 2;  // bad arguments or bad input: a one-line error names what was wrong
inline constexpr int kExitNoWorld =
    3;  // an agent got no world map within --startup-ms, or no state for --world-timeout-ms

}  // namespace pursuit::cli
