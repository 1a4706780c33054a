// The trace schema (trace.jsonl): one JSON object per line, one line per tick of the run. The world writes
// it (WorldServer), `pursuit report` reads it back. Pure functions; safe from any thread.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string_view>
#include <vector>

#include "pursuit/core/result.hpp"

namespace pursuit::runtime {

// An agent on the grid at that tick.
struct TracePose {
  std::uint32_t id = 0;
  int role = 0;  // world::Role as a number: 0 pursuer, 1 evader
  int x = 0, y = 0;
  int group = -1;  // the evader its pursuer last announced, -1: none (and for evaders)
};

// One tick: what the intents of its state report of the tick before (the pursuers' mean Ω and mean
// reward), the evaders' mean utility in it (free neighbours / 4), and the agents on the grid.
struct TraceTick {
  std::uint32_t episode = 0;
  std::uint32_t tick = 0;
  std::uint32_t task_epoch = 0;
  double omega = 0;
  double reward = 0;
  double evader_utility = 0;
  std::vector<TracePose> agents;
};

// Writes `t` as one line, newline included, in one write to `out` (default number formatting).
void writeTraceLine(std::ostream& out, const TraceTick& t);

// One line back; the error is the JSON library's message about what is missing or of the wrong type.
// episode, tick, omega and agents are required; reward, evader_utility and task_epoch default to 0.
// `agents_of`: read the agents of that episode's lines only (the others' are left empty, unchecked).
Result<TraceTick> parseTraceLine(std::string_view line,
                                 std::optional<std::uint32_t> agents_of = std::nullopt);

}  // namespace pursuit::runtime
