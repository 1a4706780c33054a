#include "pursuit/world/evader_policy.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <utility>
#include <vector>

namespace pursuit::world {
namespace {

// Stay and every move whose target is free now.
std::vector<Action> legalActions(const Game& game, Cell from) {
  std::vector<Action> legal{Action::kStay};
  for (Action a : kMoves)
    if (!game.blocked(step(from, a))) legal.push_back(a);
  return legal;
}

Action randomAction(const std::vector<Action>& legal, Rng& rng) {
  return legal[rng.below(static_cast<std::uint32_t>(legal.size()))];
}

// For each of `targets` (the evader's cell and its neighbours), the geodesic distance to the nearest of
// `pursuers` (INT_MAX when there are none), without whole fields: pursuers are taken in ascending Manhattan
// distance from the evader, each one's exact distance asked only while its Manhattan distance (a lower bound)
// could still beat what the targets have; pursuers cut off from the evader are skipped by their part.
void nearestPursuers(const std::vector<Cell>& pursuers, Cell from, std::span<const Cell> targets,
                     std::span<int> out, GeodesicDistances& distances) {
  const auto manhattan = [](Cell a, Cell b) { return std::abs(a.x - b.x) + std::abs(a.y - b.y); };
  std::vector<std::pair<int, std::size_t>> order;  // (Manhattan distance from the evader, pursuer)
  order.reserve(pursuers.size());
  for (std::size_t k = 0; k < pursuers.size(); ++k) order.emplace_back(manhattan(from, pursuers[k]), k);
  const auto nearer = [](const auto& a, const auto& b) { return a > b; };
  std::make_heap(order.begin(), order.end(), nearer);
  const int part = distances.component(from);
  while (!order.empty()) {
    std::pop_heap(order.begin(), order.end(), nearer);
    const auto [bound, k] = order.back();
    order.pop_back();
    const int worst =
        *std::max_element(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(targets.size()));
    if (bound - 1 >= worst) break;  // a target is one step from the evader: no later pursuer is nearer
    if (distances.component(pursuers[k]) != part) continue;
    for (std::size_t t = 0; t < targets.size(); ++t)
      if (manhattan(targets[t], pursuers[k]) < out[t])
        out[t] = std::min(out[t], distances.distance(targets[t], pursuers[k]));
  }
  for (std::size_t t = 0; t < targets.size(); ++t)  // none reachable: as the whole fields say it
    if (!pursuers.empty() && out[t] == std::numeric_limits<int>::max())
      out[t] = GeodesicDistances::kUnreachable;
}

// The legal action maximizing the geodesic distance to the nearest pursuer; ties by the Rng. With every
// field at hand the distances are looked up; otherwise the nearest pursuers are searched for (above).
Action fleeAction(const Game& game, const std::vector<Action>& legal, Cell from, Rng& rng,
                  GeodesicDistances& distances) {
  std::vector<Cell> pursuers;
  for (const Agent& p : game.agents())
    if (p.role == Role::kPursuer && p.active) pursuers.push_back(p.pos);
  std::array<Cell, kAllActions.size()> targets{};
  std::array<int, kAllActions.size()> nearest{};
  for (std::size_t k = 0; k < legal.size(); ++k) targets[k] = step(from, legal[k]);
  nearest.fill(std::numeric_limits<int>::max());
  if (!pursuers.empty() && !distances.complete()) {
    nearestPursuers(pursuers, from, std::span(targets.data(), legal.size()), nearest, distances);
  } else if (!pursuers.empty()) {
    for (std::size_t k = 0; k < legal.size(); ++k) {
      const auto& field = distances.fieldTo(targets[k]);
      for (Cell p : pursuers) {
        const int d = field[game.grid().index(p)];
        nearest[k] = std::min(nearest[k], d == 0xFFFF ? GeodesicDistances::kUnreachable : d);
      }
    }
  }
  std::vector<Action> best;
  int best_distance = -1;
  for (std::size_t k = 0; k < legal.size(); ++k) {
    if (nearest[k] > best_distance) {
      best_distance = nearest[k];
      best.clear();
    }
    if (nearest[k] == best_distance) best.push_back(legal[k]);
  }
  return best.size() == 1 ? best.front() : randomAction(best, rng);
}

}  // namespace

Result<EvaderPolicy> parseEvaderPolicy(std::string_view text) {
  if (text == "random") return EvaderPolicy{EvaderPolicy::Kind::kRandom, 0.0};
  if (text == "flee") return EvaderPolicy{EvaderPolicy::Kind::kFlee, 1.0};
  constexpr std::string_view kPrefix = "flee:";
  if (text.substr(0, kPrefix.size()) == kPrefix) {
    const std::string_view number = text.substr(kPrefix.size());
    double p = -1;
    // Plain decimal only: no sign, no spaces, no hex, no locale.
    const bool plain = !number.empty() &&
                       number.find_first_not_of("0123456789.eE-") == std::string_view::npos &&
                       number.front() != '-';
    const auto [end, ec] =
        std::from_chars(number.data(), number.data() + number.size(), p, std::chars_format::general);
    if (plain && ec == std::errc() && end == number.data() + number.size() && p >= 0.0 && p <= 1.0)
      return EvaderPolicy{EvaderPolicy::Kind::kFlee, p};
  }
  return Error{"evader policy '" + std::string(text) +
               "' is not one of random, flee, flee:p (p a number in [0, 1])"};
}

std::string formatEvaderPolicy(const EvaderPolicy& policy) {
  if (policy.kind == EvaderPolicy::Kind::kRandom) return "random";
  if (policy.flee_probability >= 1.0) return "flee";
  char buffer[32];  // the shortest text that reads back as the same double
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, policy.flee_probability);
  return "flee:" + std::string(buffer, ec == std::errc() ? end : buffer);
}

Action chooseEvaderAction(const Game& game, int self, const EvaderPolicy& policy, Rng& rng,
                          GeodesicDistances& distances) {
  const Cell from = game.agents()[static_cast<std::size_t>(self)].pos;
  const std::vector<Action> legal = legalActions(game, from);
  bool flee = policy.kind == EvaderPolicy::Kind::kFlee;
  if (flee && policy.flee_probability < 1.0) flee = rng.uniform() < policy.flee_probability;
  return flee ? fleeAction(game, legal, from, rng, distances) : randomAction(legal, rng);
}

}  // namespace pursuit::world
