// Path planners (DESIGN §6): qlearning (eq. 8), shortest (the MDP of [15]: value iteration on the known grid,
// i.e. a geodesic shortest path) and greedy (reduce the Euclidean distance). One planner per pursuer, called
// from that pursuer's loop only.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "pursuit/agents/path_guide.hpp"
#include "pursuit/world/rng.hpp"
#include "pursuit/world/scenario.hpp"

namespace pursuit::agents {

// The situation a planner decides in: where the target is and what blocks the way.
struct PlannerInput {
  Guidance guidance;
  Cell self;
  Cell target;
  bool spare = false;  // the group has more members than the evader has free neighbours: no slot of its own
};

// Another pursuer's move, read from two successive world states: the situation it was in (its slot and
// guidance, computed as it computes them), the move it made, the reward eq. (8) gives it, and its next
// situation (nullopt when the move ended its role: its evader was captured).
struct ObservedMove {
  PlannerInput before;
  Action move = Action::kStay;
  double reward = 0;
  std::optional<PlannerInput> after;
};

class Planner {
 public:
  virtual ~Planner() = default;
  virtual std::string_view name() const = 0;
  virtual void startEpisode(std::uint32_t /*episode, from 1*/) {}
  virtual Action decide(const PlannerInput& input, world::Rng& rng) = 0;
  // The reward of the action last decided; called at most once after each decide().
  virtual void reward(double /*r*/) {}
  // The role ended (capture, new coalition, end of episode): the last reward has no successor state.
  virtual void finish() {}
  // Experience shared without a message (DESIGN §6): a peer's move, learnt as if it were this planner's.
  virtual void learnFrom(const ObservedMove& /*move*/) {}
};

// Q(s,a) ← (1−α)Q(s,a) + α[r + γ·max_a' Q(s',a')], with the discount γ the printed formula dropped.
double qLearningUpdate(double q, double reward, double best_next, double alpha, double gamma);  // eq. (8)

class QLearningPlanner final : public Planner {
 public:
  // State: the first step of a geodesic shortest path (or "on the slot") and which of the four neighbours
  // are blocked. Both are seen from the first step, so that the four headings share what they learn: the
  // mask is rotated so that bit 0 is the first step, and actions are stay, forward, right, back, left.
  // States 16·b + rotated mask on the way, b the distance band (1, 2–3, 4–7, 8–15, 16+): the value of the
  // way depends on how much of it is left; 16·kBands + mask on the slot or without a path (mask as is).
  static constexpr int kBands = 5;
  static constexpr int kSpare = 16 * kBands;
  static constexpr int kOnSlot = kSpare + 16;
  static constexpr int kStates = kOnSlot + 16;
  static constexpr int kActions = 5;
  using Table = Eigen::Matrix<double, kStates, kActions>;

  explicit QLearningPlanner(const world::PlannerSettings& settings);
  std::string_view name() const override { return "qlearning"; }
  void startEpisode(std::uint32_t episode) override;
  Action decide(const PlannerInput& input, world::Rng& rng) override;
  void reward(double r) override;
  void finish() override;
  void learnFrom(const ObservedMove& move) override;

  // States 16·kBands + rotated mask: a spare member (more members than free slots), heading for a slot
  // that another member takes; what it learns (a capture it did not make) stays apart from the way's.
  static int stateOf(const Guidance& g, bool spare = false);
  // The start values of `start: shortest`: each (state, action) valued as if the pursuer then followed
  // the shortest path, under the scenario's rewards (γ < 1).
  static Table shortestPathStart(const world::PlannerSettings& settings);
  // The move that relative action `action` (0 stay, 1 forward, 2 right, 3 back, 4 left) is under `g`.
  static Action moveOf(const Guidance& g, int action);
  // Its inverse: the relative action whose move under `g` is `move`.
  static int actionOf(const Guidance& g, Action move);
  const Table& table() const { return q_; }
  double epsilon() const { return epsilon_; }

 private:
  void update(int state, int action, double r, double best_next);

  world::PlannerSettings settings_;
  Table q_;
  double epsilon_;
  int last_state_ = -1;
  int last_action_ = 0;
  bool awaiting_reward_ = false;
  bool pending_ = false;
  double pending_reward_ = 0;
};

// Follows the first step of a geodesic shortest path; waits when it is blocked.
class ShortestPathPlanner final : public Planner {
 public:
  std::string_view name() const override { return "shortest"; }
  Action decide(const PlannerInput& input, world::Rng& rng) override;
};

// Takes the free neighbour that most reduces the Euclidean distance to the target, or stays.
class GreedyPlanner final : public Planner {
 public:
  std::string_view name() const override { return "greedy"; }
  Action decide(const PlannerInput& input, world::Rng& rng) override;
};

// settings.kind: qlearning | shortest | greedy (validated by the scenario loader).
std::unique_ptr<Planner> makePlanner(const world::PlannerSettings& settings);

}  // namespace pursuit::agents
