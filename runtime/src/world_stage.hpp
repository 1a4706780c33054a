// The stages of a run as the world referees it, and the questions its code asks of them. Private to the
// runtime; header-only, pure.
#pragma once

#include "pursuit/protocol/messages.hpp"

namespace pursuit::runtime {

enum class Stage { kWaitingForAgents, kRunning, kEpisodeOver, kRunOver, kRefused };

// A state is out and the world awaits its intents (the last one of an episode too).
constexpr bool playing(Stage s) { return s == Stage::kRunning || s == Stage::kEpisodeOver; }
// Nothing more will happen: the run is over, or was refused.
constexpr bool ended(Stage s) { return s == Stage::kRunOver || s == Stage::kRefused; }

// The phase a state published in stage `s` carries (while waiting, none is published but a refusal).
constexpr protocol::Phase phaseOf(Stage s) {
  switch (s) {
    case Stage::kRefused:
      return protocol::Phase::kRefused;
    case Stage::kRunOver:
      return protocol::Phase::kRunOver;
    case Stage::kEpisodeOver:
      return protocol::Phase::kEpisodeOver;
    case Stage::kWaitingForAgents:
    case Stage::kRunning:
      break;
  }
  return protocol::Phase::kRunning;
}

}  // namespace pursuit::runtime
