#include "pursuit/agents/agents.hpp"

#include <algorithm>

#include "pursuit/agents/capture_slots.hpp"
#include "pursuit/coordinator/skills.hpp"
#include "pursuit/core/ids.hpp"

namespace pursuit::agents {

PursuerAgent::PursuerAgent(std::uint32_t id, const world::PlannerSettings& planner, std::uint64_t run_seed)
    : id_(id), settings_(planner), planner_(makePlanner(planner)), rng_(world::deriveSeed(run_seed, id)) {}

double PursuerAgent::processingDegree() const {
  return coordinator::pursuerProcessingDegree(skills_.tasks_achieved, skills_.tasks_affected);
}

void PursuerAgent::startEpisode(std::uint32_t episode) {
  planner_->startEpisode(episode);
  evader_ = kNoGroup;
  members_.clear();
  coalition_.clear();
  peers_.clear();
}

void PursuerAgent::setRole(std::int64_t evader, std::vector<std::uint32_t> members,
                           std::vector<coordinator::Group> coalition) {
  evader_ = evader;
  members_ = evader == kNoGroup ? std::vector<std::uint32_t>{} : std::move(members);
  coalition_ = std::move(coalition);
}

namespace {
// The move that took an agent from `from` to `to` in one tick, if any.
std::optional<world::Action> moveBetween(world::Cell from, world::Cell to) {
  for (world::Action a : world::kAllActions)
    if (world::step(from, a) == to) return a;
  return std::nullopt;
}
}  // namespace

std::optional<PlannerInput> PursuerAgent::situationOf(const world::Game& game, std::uint32_t pursuer,
                                                      const coordinator::Group& group,
                                                      world::GeodesicDistances& distances) {
  if (situations_)
    if (const auto* known = situations_->situation(game, pursuer, group.evader, group.pursuers))
      return *known;
  auto input = computeSituation(game, pursuer, group, distances);
  if (situations_) situations_->keepSituation(pursuer, group.evader, group.pursuers, input);
  return input;
}

std::optional<PlannerInput> PursuerAgent::computeSituation(const world::Game& game, std::uint32_t pursuer,
                                                           const coordinator::Group& group,
                                                           world::GeodesicDistances& distances) {
  const int self = game.indexOf(pursuer);
  const int prey = game.indexOf(group.evader);
  if (self < 0 || prey < 0 || !game.agents()[prey].active) return std::nullopt;
  std::vector<world::Cell> cells;
  int me = 0;
  for (std::uint32_t m : group.pursuers) {
    const int k = game.indexOf(m);
    if (k < 0) continue;
    if (m == pursuer) me = static_cast<int>(cells.size());
    cells.push_back(game.agents()[k].pos);
  }
  const std::vector<Cell> slots = captureSlots(game.grid(), game.agents()[prey].pos);
  const std::vector<int>* assignment =
      situations_ ? situations_->assignment(game, group.evader, group.pursuers) : nullptr;
  std::vector<int> computed;
  if (!assignment) {
    computed = slots.empty() ? std::vector<int>{} : assignCaptureSlots(cells, slots, distances);
    if (situations_) situations_->keepAssignment(group.evader, group.pursuers, computed);
    assignment = &computed;
  }
  const auto target = captureTarget(cells, me, slots, *assignment, distances);
  if (!target) return std::nullopt;
  const world::Cell at = game.agents()[self].pos;
  return PlannerInput{guideTowards(game, at, target->slot, distances), at, target->slot, target->spare};
}

world::Action PursuerAgent::decide(const world::Game& game, world::GeodesicDistances& distances) {
  target_.reset();
  peers_.clear();
  if (evader_ == kNoGroup) return world::Action::kStay;
  const auto input =
      situationOf(game, id_, coordinator::Group{static_cast<std::uint32_t>(evader_), members_}, distances);
  if (!input) return world::Action::kStay;
  target_ = input->target;
  before_ = input->self;
  distance_before_ = input->guidance.distance;
  if (settings_.kind == "qlearning" && settings_.experience == "peers")
    for (std::size_t g = 0; g < coalition_.size(); ++g)
      for (std::uint32_t p : coalition_[g].pursuers)
        if (p != id_)
          if (auto seen = situationOf(game, p, coalition_[g], distances);
              seen && game.agents()[game.indexOf(p)].active)
            peers_.push_back(PeerSituation{p, g, *seen});
  return planner_->decide(*input, rng_);
}

double PursuerAgent::rewardOf(world::Cell from, world::Cell to, world::Cell slot, bool refused, bool captured,
                              world::GeodesicDistances& distances) const {
  // The static geodesic distance: the local one (around agents) changes when another agent steps into or
  // out of the way, which would pay a pursuer for standing still.
  double r = static_cast<double>(distances.distance(from, slot) - distances.distance(to, slot)) +
             settings_.reward_tick;
  if (refused) r += settings_.reward_refused;
  if (captured) r += settings_.reward_capture;
  return r;
}

double PursuerAgent::observe(const world::Game& after, const world::TickReport& report,
                             world::GeodesicDistances& distances) {
  if (!target_) return 0.0;
  const world::Cell now = after.agents()[after.indexOf(id_)].pos;
  const int distance_after = guideTowards(after, now, *target_, distances).distance;
  ++skills_.tasks_affected;
  if (distance_after < distance_before_ || now == *target_) ++skills_.tasks_achieved;
  const double r = rewardOf(before_, now, *target_, listedIn(report.refused, id_),
                            listedIn(report.captured, static_cast<std::uint32_t>(evader_)), distances);
  planner_->reward(r);
  learnFromPeers(after, report, distances);
  return r;
}

void PursuerAgent::learnFromPeers(const world::Game& after, const world::TickReport& report,
                                  world::GeodesicDistances& distances) {
  for (const PeerSituation& peer : peers_) {
    const int k = after.indexOf(peer.id);
    if (k < 0 || !after.agents()[k].active) continue;  // lost with this tick
    if (listedIn(report.refused, peer.id)) continue;   // the move it asked for is not in the state
    const world::Cell now = after.agents()[k].pos;
    const auto move = moveBetween(peer.input.self, now);
    if (!move) continue;
    const coordinator::Group& group = coalition_[peer.group];
    const bool captured = listedIn(report.captured, group.evader);
    ObservedMove seen{peer.input, *move,
                      rewardOf(peer.input.self, now, peer.input.target, false, captured, distances),
                      captured ? std::nullopt : situationOf(after, peer.id, group, distances)};
    planner_->learnFrom(seen);
  }
  peers_.clear();
}

void PursuerAgent::endRole() { planner_->finish(); }

EvaderAgent::EvaderAgent(std::uint32_t id, world::EvaderPolicy policy, std::uint64_t run_seed)
    : id_(id), policy_(policy), rng_(world::deriveSeed(run_seed, id)) {}

world::Action EvaderAgent::decide(const world::Game& game, world::GeodesicDistances& distances) {
  const int self = game.indexOf(id_);
  if (self < 0 || !game.agents()[self].active) return world::Action::kStay;
  return world::chooseEvaderAction(game, self, policy_, rng_, distances);
}

}  // namespace pursuit::agents
