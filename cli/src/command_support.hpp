// What `pursuit world` (world_command.cpp) and `pursuit agent` (agent_command.cpp) share: the scenario
// file read with its error said, the loops' poll period, durations as the messages write them. Main thread.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "pursuit/world/scenario.hpp"

namespace pursuit::cli {

inline constexpr auto kPoll = std::chrono::milliseconds(20);  // the longest wait for samples in a loop

// The scenario of `path`, or nullopt after printing "pursuit COMMAND: <why>" (exit 2).
std::optional<world::Scenario> scenarioOrSay(const std::string& path, const char* command);

std::string secondsText(std::uint32_t ms);  // "10 s", "2.5 s": a duration in milliseconds, as seconds

}  // namespace pursuit::cli
