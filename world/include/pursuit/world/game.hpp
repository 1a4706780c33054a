// The game state and its rules (DESIGN §3): positions, the move order and refusals, the capture rule,
// and the trajectory digest. Owned by one thread (the world loop or the simulator); not thread-safe.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "pursuit/core/fnv1a.hpp"
#include "pursuit/world/grid.hpp"

namespace pursuit::world {

enum class Role : std::uint8_t { kPursuer = 0, kEvader = 1 };  // wire values of AgentPose.role

struct Agent {
  std::uint32_t id = 0;
  Role role = Role::kPursuer;
  Cell pos;
  bool active = true;  // false once a captured evader or a lost agent has left the grid
};

struct TickReport {
  std::vector<std::uint32_t> captured;  // evader ids captured during this tick, in capture order
  std::vector<std::uint32_t> refused;   // agent ids whose move was refused
};

class Game {
 public:
  // `agents` in ascending id, on distinct free cells (the scenario loader guarantees both).
  Game(const Grid& grid, std::vector<Agent> agents);

  const Grid& grid() const { return *grid_; }
  std::span<const Agent> agents() const { return agents_; }
  // Index of agent `id` in agents(), or -1.
  int indexOf(std::uint32_t id) const;
  std::uint32_t tick() const { return tick_; }

  bool occupied(Cell c) const;
  // Obstacle, outside the grid, or an agent on it: a move there is refused.
  bool blocked(Cell c) const;
  // Obstacle, outside the grid, or a pursuer: what counts towards a capture.
  bool blocksCapture(Cell c) const;
  // The capture rule: each of the four neighbours of `c` blocks capture.
  bool surrounded(Cell c) const;
  int activeEvaders() const;

  // One tick: pursuers in ascending id, captures, evaders in ascending id, captures (DESIGN §3).
  // `actions` holds one action per agent, in agents() order; inactive agents' actions are ignored.
  TickReport applyTick(std::span<const Action> actions);
  // Agent `id` leaves the grid at the end of the next applyTick, as a captured evader does: a lost agent
  // (DESIGN §7). Its cell blocks until then. No effect on an agent that is not on the grid.
  void leave(std::uint32_t id);
  // 64-bit FNV-1a over every state so far (tick, then id, x, y, active of each agent).
  std::uint64_t digest() const { return digest_.value(); }

 private:
  void applyMoves(Role role, std::span<const Action> actions, TickReport& report);
  void checkCaptures(TickReport& report);
  void hashState();

  const Grid* grid_;
  std::vector<Agent> agents_;
  std::vector<std::int32_t> occupant_;  // agent index per cell, -1 when empty
  std::vector<std::uint8_t> captured_;  // per agent: captured this tick, leaves at its end
  std::vector<std::uint8_t> leaving_;   // per agent: lost, leaves at the end of this tick
  std::uint32_t tick_ = 0;
  Fnv1a digest_;
};

}  // namespace pursuit::world
