// The world's trace (trace.jsonl, schema in pursuit/runtime/trace.hpp): one line per tick, built from the
// game's state. Private to the runtime; owned by the world's thread.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <map>

#include "pursuit/world/game.hpp"

namespace pursuit::runtime {

// The group pursuer `id` last announced (-1: none; evaders have none).
std::int32_t groupOf(const std::map<std::uint32_t, std::int32_t>& groups, std::uint32_t id);

class TraceWriter {
 public:
  // No trace when `out` is null; `flush`: after every line, for observers that read it while it grows.
  TraceWriter(std::ostream* out, bool flush) : out_(out), flush_(flush) {}

  // The line of the game's current state: `omega` and `reward` as the intents of this state report them.
  void write(const world::Game& game, std::uint32_t episode, std::uint32_t task_epoch,
             const std::map<std::uint32_t, std::int32_t>& groups, double omega, double reward);

 private:
  std::ostream* out_;
  bool flush_;
};

}  // namespace pursuit::runtime
