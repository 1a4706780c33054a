#include "pursuit/agents/planner.hpp"

#include <algorithm>
#include <cmath>

namespace pursuit::agents {

double qLearningUpdate(double q, double reward, double best_next, double alpha, double gamma) {  // eq. (8)
  return (1.0 - alpha) * q + alpha * (reward + gamma * best_next);
}

QLearningPlanner::QLearningPlanner(const world::PlannerSettings& settings)
    : settings_(settings),
      q_(settings.start == "shortest" && settings.gamma < 1.0 ? shortestPathStart(settings)
                                                              : Table::Constant(settings.initial_q)),
      epsilon_(settings.epsilon_start) {}

namespace {
constexpr int kBandFloor[QLearningPlanner::kBands] = {1, 2, 4, 8, 16};  // the least distance of each band
int bandOf(int distance) {
  int b = 0;
  while (b + 1 < QLearningPlanner::kBands && distance >= kBandFloor[b + 1]) ++b;
  return b;
}
}  // namespace

QLearningPlanner::Table QLearningPlanner::shortestPathStart(const world::PlannerSettings& s) {
  // The reward of a tick is the distance gained plus reward_tick (plus reward_refused when refused). On
  // the slot a pursuer gains nothing: V(0) = r / (1 − γ); d steps away, following the path gains 1 a tick
  // for d ticks: V(d) = (1 + r)(1 − γ^d) / (1 − γ) + γ^d · V(0). A band is valued at its least distance.
  const double g = s.gamma, r = s.reward_tick;
  const auto value = [&](int d) {
    return (1.0 + r) * (1.0 - std::pow(g, d)) / (1.0 - g) + std::pow(g, d) * r / (1.0 - g);
  };
  Table q;
  for (int state = 0; state < kStates; ++state) {
    const int d = state < kSpare ? kBandFloor[state / 16] : state < kOnSlot ? kBandFloor[kBands - 1] : 0;
    const double v = value(d), behind = value(d + 1);
    q(state, 0) = state < kOnSlot ? r + g * v : v;                           // stay
    for (int a = 1; a < kActions; ++a) q(state, a) = -1.0 + r + g * behind;  // a step away
    if (state <
        kOnSlot)  // forward: the path's step, refused when its cell is blocked (bit 0 of the rotated mask)
      q(state, 1) = (state & 1) ? s.reward_refused + r + g * v : v;
  }
  return q;
}

void QLearningPlanner::startEpisode(std::uint32_t episode) {
  const double decayed =
      settings_.epsilon_start * std::pow(settings_.epsilon_decay, episode > 0 ? episode - 1 : 0);
  epsilon_ = std::max(settings_.epsilon_end, decayed);
}

namespace {
// The heading of the first step, 0..3 (north, east, south, west); -1 on the slot or without a path.
int headingOf(const Guidance& g) {
  return g.on_target || g.first_step == Action::kStay ? -1 : static_cast<int>(g.first_step) - 1;
}
}  // namespace

int QLearningPlanner::stateOf(const Guidance& g, bool spare) {
  const int heading = headingOf(g);
  const unsigned mask = g.blocked_mask & 0xF;
  if (heading < 0) return kOnSlot + static_cast<int>(mask);
  const unsigned rotated = ((mask >> heading) | (mask << (4 - heading))) & 0xF;
  return (spare ? kSpare : 16 * bandOf(g.distance)) + static_cast<int>(rotated);
}

Action QLearningPlanner::moveOf(const Guidance& g, int action) {
  if (action == 0) return Action::kStay;
  const int heading = std::max(0, headingOf(g));
  return world::kMoves[static_cast<std::size_t>((heading + action - 1) % 4)];
}

int QLearningPlanner::actionOf(const Guidance& g, Action move) {
  if (move == Action::kStay) return 0;
  const int heading = std::max(0, headingOf(g));
  return (static_cast<int>(move) - 1 - heading + 4) % 4 + 1;
}

Action QLearningPlanner::decide(const PlannerInput& input, world::Rng& rng) {
  const int state = stateOf(input.guidance, input.spare);
  if (pending_) {
    update(last_state_, last_action_, pending_reward_, q_.row(state).maxCoeff());
    pending_ = false;
  }
  int action = 0;
  if (state < kOnSlot && rng.uniform() < epsilon_) {  // on the slot (or without a path), no exploration
    action = static_cast<int>(rng.below(kActions));
  } else {  // greedy, ties broken by the agent's Rng
    const double best = q_.row(state).maxCoeff();
    int ties[kActions];
    int count = 0;
    for (int a = 0; a < kActions; ++a)
      if (q_(state, a) == best) ties[count++] = a;
    action = ties[count == 1 ? 0 : rng.below(static_cast<std::uint32_t>(count))];
  }
  last_state_ = state;
  last_action_ = action;
  awaiting_reward_ = true;
  return moveOf(input.guidance, action);
}

void QLearningPlanner::reward(double r) {
  if (!awaiting_reward_) return;
  awaiting_reward_ = false;
  pending_ = true;
  pending_reward_ = r;
}

void QLearningPlanner::finish() {
  if (pending_) update(last_state_, last_action_, pending_reward_, 0.0);
  pending_ = false;
  awaiting_reward_ = false;
}

void QLearningPlanner::learnFrom(const ObservedMove& m) {
  const double best_next = m.after ? q_.row(stateOf(m.after->guidance, m.after->spare)).maxCoeff() : 0.0;
  update(stateOf(m.before.guidance, m.before.spare), actionOf(m.before.guidance, m.move), m.reward,
         best_next);
}

void QLearningPlanner::update(int state, int action, double r, double best_next) {
  q_(state, action) = qLearningUpdate(q_(state, action), r, best_next, settings_.alpha, settings_.gamma);
}

Action ShortestPathPlanner::decide(const PlannerInput& input, world::Rng& /*rng*/) {
  const Guidance& g = input.guidance;
  if (g.on_target || g.first_step == Action::kStay) return Action::kStay;
  const unsigned bit = 1u << (static_cast<int>(g.first_step) - 1);
  return (g.blocked_mask & bit) ? Action::kStay : g.first_step;
}

Action GreedyPlanner::decide(const PlannerInput& input, world::Rng& /*rng*/) {
  double best = world::euclideanDistance(input.self, input.target);
  Action choice = Action::kStay;
  const auto around = world::neighbours(input.self);
  for (std::size_t k = 0; k < around.size(); ++k) {
    if (input.guidance.blocked_mask & (1u << k)) continue;
    const double d = world::euclideanDistance(around[k], input.target);
    if (d < best) {
      best = d;
      choice = world::kMoves[k];
    }
  }
  return choice;
}

std::unique_ptr<Planner> makePlanner(const world::PlannerSettings& settings) {
  if (settings.kind == "shortest") return std::make_unique<ShortestPathPlanner>();
  if (settings.kind == "greedy") return std::make_unique<GreedyPlanner>();
  return std::make_unique<QLearningPlanner>(settings);
}

}  // namespace pursuit::agents
