#include "pursuit/world/game.hpp"

#include <algorithm>
#include <cassert>

namespace pursuit::world {

Game::Game(const Grid& grid, std::vector<Agent> agents)
    : grid_(&grid),
      agents_(std::move(agents)),
      occupant_(static_cast<std::size_t>(grid.cellCount()), -1),
      captured_(agents_.size(), 0),
      leaving_(agents_.size(), 0) {
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    assert(i == 0 || agents_[i - 1].id < agents_[i].id);
    const Agent& a = agents_[i];
    if (!a.active) continue;
    assert(!grid.isObstacle(a.pos) && occupant_[grid.index(a.pos)] == -1);
    occupant_[grid.index(a.pos)] = static_cast<std::int32_t>(i);
  }
  hashState();
}

int Game::indexOf(std::uint32_t id) const {
  auto it = std::lower_bound(agents_.begin(), agents_.end(), id,
                             [](const Agent& a, std::uint32_t v) { return a.id < v; });
  return (it != agents_.end() && it->id == id) ? static_cast<int>(it - agents_.begin()) : -1;
}

bool Game::occupied(Cell c) const { return grid_->inside(c) && occupant_[grid_->index(c)] >= 0; }

bool Game::blocked(Cell c) const { return grid_->isObstacle(c) || occupant_[grid_->index(c)] >= 0; }

bool Game::blocksCapture(Cell c) const {
  if (grid_->isObstacle(c)) return true;
  const std::int32_t who = occupant_[grid_->index(c)];
  return who >= 0 && agents_[who].role == Role::kPursuer;
}

bool Game::surrounded(Cell c) const {
  for (Cell n : neighbours(c))
    if (!blocksCapture(n)) return false;
  return true;
}

int Game::activeEvaders() const {
  return static_cast<int>(std::count_if(agents_.begin(), agents_.end(),
                                        [](const Agent& a) { return a.active && a.role == Role::kEvader; }));
}

TickReport Game::applyTick(std::span<const Action> actions) {
  assert(actions.size() == agents_.size());
  TickReport report;
  applyMoves(Role::kPursuer, actions, report);
  checkCaptures(report);
  applyMoves(Role::kEvader, actions, report);
  checkCaptures(report);
  for (std::size_t i = 0; i < agents_.size(); ++i) {  // captured evaders and lost agents leave at its end
    if (!captured_[i] && !leaving_[i]) continue;
    occupant_[grid_->index(agents_[i].pos)] = -1;
    agents_[i].active = false;
    captured_[i] = leaving_[i] = 0;
  }
  ++tick_;
  hashState();
  return report;
}

void Game::leave(std::uint32_t id) {
  const int k = indexOf(id);
  if (k >= 0 && agents_[static_cast<std::size_t>(k)].active) leaving_[static_cast<std::size_t>(k)] = 1;
}

void Game::applyMoves(Role role, std::span<const Action> actions, TickReport& report) {
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    Agent& a = agents_[i];
    if (a.role != role || !a.active || captured_[i] || actions[i] == Action::kStay) continue;
    const Cell target = step(a.pos, actions[i]);
    if (blocked(target)) {
      report.refused.push_back(a.id);
      continue;
    }
    occupant_[grid_->index(a.pos)] = -1;
    occupant_[grid_->index(target)] = static_cast<std::int32_t>(i);
    a.pos = target;
  }
}

void Game::checkCaptures(TickReport& report) {
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    const Agent& a = agents_[i];
    if (a.role != Role::kEvader || !a.active || captured_[i]) continue;
    if (surrounded(a.pos)) {
      captured_[i] = 1;
      report.captured.push_back(a.id);
    }
  }
}

void Game::hashState() {
  digest_.word(tick_);
  for (const Agent& a : agents_) {
    digest_.word(a.id);
    digest_.word(static_cast<std::uint64_t>(static_cast<std::uint32_t>(a.pos.x)) |
                 (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a.pos.y)) << 32));
    digest_.word(a.active ? 1 : 0);
  }
}

}  // namespace pursuit::world
