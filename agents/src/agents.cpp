#include "pursuit/agents/agents.hpp"

#include <algorithm>

#include "pursuit/agents/capture_slots.hpp"
#include "pursuit/coordinator/skills.hpp"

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
}

void PursuerAgent::setRole(std::int64_t evader, std::vector<std::uint32_t> members) {
  evader_ = evader;
  members_ = evader == kNoGroup ? std::vector<std::uint32_t>{} : std::move(members);
}

world::Action PursuerAgent::decide(const world::Game& game, world::GeodesicDistances& distances) {
  target_.reset();
  const int self = game.indexOf(id_);
  const int prey = evader_ == kNoGroup ? -1 : game.indexOf(static_cast<std::uint32_t>(evader_));
  if (self < 0 || prey < 0 || !game.agents()[prey].active) return world::Action::kStay;
  std::vector<world::Cell> cells;
  int me = 0;
  for (std::uint32_t m : members_) {
    const int k = game.indexOf(m);
    if (k < 0) continue;
    if (m == id_) me = static_cast<int>(cells.size());
    cells.push_back(game.agents()[k].pos);
  }
  target_ = captureTarget(cells, me, game.agents()[prey].pos, distances);
  if (!target_) return world::Action::kStay;
  before_ = game.agents()[self].pos;
  const Guidance guidance = guideTowards(game, before_, *target_, distances);
  distance_before_ = guidance.distance;
  return planner_->decide(PlannerInput{guidance, before_, *target_}, rng_);
}

double PursuerAgent::observe(const world::Game& after, const world::TickReport& report,
                             world::GeodesicDistances& distances) {
  if (!target_) return 0.0;
  const world::Cell now = after.agents()[after.indexOf(id_)].pos;
  const int distance_after = guideTowards(after, now, *target_, distances).distance;
  ++skills_.tasks_affected;
  if (distance_after < distance_before_ || now == *target_) ++skills_.tasks_achieved;
  double r = static_cast<double>(distance_before_ - distance_after) + settings_.reward_tick;
  if (std::find(report.refused.begin(), report.refused.end(), id_) != report.refused.end())
    r += settings_.reward_refused;
  if (std::find(report.captured.begin(), report.captured.end(), static_cast<std::uint32_t>(evader_)) !=
      report.captured.end())
    r += settings_.reward_capture;
  planner_->reward(r);
  return r;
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
