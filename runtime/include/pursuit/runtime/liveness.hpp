// The peers' liveness defaults (DESIGN §5), one place for every option struct and the command line.
#pragma once

#include <chrono>

namespace pursuit::runtime {

inline constexpr std::chrono::milliseconds kDefaultHeartbeat{100};  // AgentStatus period
inline constexpr std::chrono::milliseconds kDefaultLease{1000};     // a peer silent for longer is lost

}  // namespace pursuit::runtime
