#include "scoring.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace pursuit::coordinator {
namespace {

double maxDistance(const CoalitionProblem& p) { return world::maxDistance(p.width, p.height); }

// The integer score is TSD (eq. 5) split into what each member adds and what the group's Tying adds:
// Ω (eq. 1) and Dist (eq. 2) are means over the Ψ_j members and eq. (5) is linear in both, so
//   TSD(G, j) = Σ_{i ∈ G} TSD(Ω = ω_i, DistScore_ij, Tying = 0) / Ψ_j + TSD(Ω = 0, DistScore = 0, Tying).
// Both parts are computed with the functions of the equations, so there is one copy of each formula
// (and of the D_max = 0 guard of a 1 × 1 grid); tests/coordinator/skills_test.cpp holds the sum to
// coalitionTaskSkillDegree on random instances.
double memberShare(const PursuerInput& q, const EvaderInput& e, double dmax, const SkillWeights& w) {
  const double omega = pursuerProcessingDegree(q.tasks_achieved, q.tasks_affected);
  const Cell cells[] = {q.pos};
  const double degrees[] = {omega};
  return taskSkillDegree(taskProcessingDegree(degrees),
                         goalDistanceScore(averageGoalDistance(cells, e.pos), dmax), 0.0, w) /
         static_cast<double>(e.required);
}

double tyingShare(double tying, const SkillWeights& w) {
  return taskSkillDegree(0.0, 0.0, tying, w);  // η2 · 0: the distance share is the members'
}

template <typename T>
std::vector<T> sortedById(std::vector<T> items) {
  std::sort(items.begin(), items.end(), [](const T& a, const T& b) { return a.id < b.id; });
  return items;
}

}  // namespace

Status validateProblem(const CoalitionProblem& p) {
  if (p.width < 1 || p.height < 1) return Error{"grid: width and height must be at least 1"};
  const SkillWeights& w = p.weights;
  for (auto [name, value] :
       {std::pair{"weights.omega", w.omega}, {"weights.dist", w.dist}, {"weights.tying", w.tying}})
    if (!(value >= 0) || !std::isfinite(value))
      return Error{std::string(name) + ": must be a finite number >= 0"};
  if (!(w.sum() > 0)) return Error{"weights: at least one weight must be positive"};
  std::set<std::uint32_t> pursuer_ids;
  for (std::size_t i = 0; i < p.pursuers.size(); ++i) {
    const auto& q = p.pursuers[i];
    const std::string at = "pursuers[" + std::to_string(i) + "]";
    if (!pursuer_ids.insert(q.id).second) return Error{at + ".id: duplicate id " + std::to_string(q.id)};
    if (q.pos.x < 0 || q.pos.x >= p.width || q.pos.y < 0 || q.pos.y >= p.height)
      return Error{at + ": position (" + std::to_string(q.pos.x) + ", " + std::to_string(q.pos.y) +
                   ") is off the grid"};
    if (q.tasks_achieved > q.tasks_affected)
      return Error{at + ".tasks_achieved: " + std::to_string(q.tasks_achieved) + " exceeds tasks_affected " +
                   std::to_string(q.tasks_affected)};
  }
  std::map<std::uint32_t, std::uint32_t> required_of;
  for (std::size_t j = 0; j < p.evaders.size(); ++j) {
    const auto& e = p.evaders[j];
    const std::string at = "evaders[" + std::to_string(j) + "]";
    if (!required_of.emplace(e.id, e.required).second)  // evader ids are their own namespace here
      return Error{at + ".id: duplicate id " + std::to_string(e.id)};
    if (e.pos.x < 0 || e.pos.x >= p.width || e.pos.y < 0 || e.pos.y >= p.height)
      return Error{at + ": position (" + std::to_string(e.pos.x) + ", " + std::to_string(e.pos.y) +
                   ") is off the grid"};
    if (e.required < 1) return Error{at + ".required: must be at least 1"};
  }
  std::set<std::pair<std::uint32_t, std::vector<std::uint32_t>>> seen;
  for (std::size_t k = 0; k < p.tying.size(); ++k) {
    const auto& t = p.tying[k];
    const std::string at = "tying[" + std::to_string(k) + "]";
    auto it = required_of.find(t.evader);
    if (it == required_of.end()) return Error{at + ".evader: unknown evader id " + std::to_string(t.evader)};
    if (t.pursuers.size() != it->second)
      return Error{at + ".pursuers: " + std::to_string(t.pursuers.size()) + " members, evader " +
                   std::to_string(t.evader) + " requires " + std::to_string(it->second)};
    std::vector<std::uint32_t> members = t.pursuers;
    std::sort(members.begin(), members.end());
    if (std::adjacent_find(members.begin(), members.end()) != members.end())
      return Error{at + ".pursuers: a pursuer is listed twice"};
    for (std::uint32_t id : members)
      if (!pursuer_ids.count(id)) return Error{at + ".pursuers: unknown pursuer id " + std::to_string(id)};
    if (!(t.value >= 0 && t.value <= 1)) return Error{at + ".value: must be in [0, 1]"};
    if (!seen.emplace(t.evader, members).second)
      return Error{at + ": the same group and evader are listed twice"};
  }
  return {};
}

std::vector<EvaderInput> selectEvaders(const CoalitionProblem& problem) {
  std::vector<EvaderInput> selected;
  std::uint64_t left = problem.pursuers.size();
  for (const EvaderInput& e : sortedById(problem.evaders)) {
    if (e.required > left) continue;  // does not fit: skipped, the next is tried
    left -= e.required;
    selected.push_back(e);
  }
  return selected;
}

namespace detail {

std::int64_t ScoredProblem::tyingBonus(int evader, const std::vector<int>& members) const {
  for (const TiedGroup& t : tied)
    if (t.evader == evader && t.members == members) return t.bonus;
  return 0;
}

ScoredProblem prepare(const CoalitionProblem& problem) {
  ScoredProblem s;
  s.pursuers = sortedById(problem.pursuers);
  s.evaders = selectEvaders(problem);
  const SkillWeights& w = problem.weights;
  const double dmax = maxDistance(problem);
  s.pair.assign(s.evaders.size(), std::vector<std::int64_t>(s.pursuers.size()));
  for (std::size_t j = 0; j < s.evaders.size(); ++j)
    for (std::size_t i = 0; i < s.pursuers.size(); ++i)
      s.pair[j][i] = toScoreUnits(memberShare(s.pursuers[i], s.evaders[j], dmax, w));
  std::map<std::uint32_t, int> pursuer_index, evader_index;
  for (std::size_t i = 0; i < s.pursuers.size(); ++i) pursuer_index[s.pursuers[i].id] = static_cast<int>(i);
  for (std::size_t j = 0; j < s.evaders.size(); ++j) evader_index[s.evaders[j].id] = static_cast<int>(j);
  for (const TyingEntry& t : problem.tying) {
    auto e = evader_index.find(t.evader);
    if (e == evader_index.end() || t.pursuers.size() != s.evaders[e->second].required) continue;
    TiedGroup g{e->second, {}, toScoreUnits(tyingShare(t.value, w))};
    for (std::uint32_t id : t.pursuers) {
      auto p = pursuer_index.find(id);
      if (p == pursuer_index.end()) break;
      g.members.push_back(p->second);
    }
    std::sort(g.members.begin(), g.members.end());
    if (g.members.size() != t.pursuers.size() || g.bonus <= 0 ||
        std::adjacent_find(g.members.begin(), g.members.end()) != g.members.end())
      continue;
    auto same = std::find_if(s.tied.begin(), s.tied.end(), [&](const TiedGroup& o) {
      return o.evader == g.evader && o.members == g.members;
    });
    if (same == s.tied.end())
      s.tied.push_back(std::move(g));
    else
      same->bonus = std::max(same->bonus, g.bonus);
  }
  return s;
}

Coalition makeCoalition(const CoalitionProblem& problem, const ScoredProblem& s,
                        const std::vector<std::vector<int>>& groups) {
  Coalition c;
  for (std::size_t j = 0; j < groups.size(); ++j) {
    Group g{s.evaders[j].id, {}};
    for (int i : groups[j]) g.pursuers.push_back(s.pursuers[i].id);
    c.groups.push_back(std::move(g));
    for (int i : groups[j]) c.score += s.pair[j][i];
    c.score += s.tyingBonus(static_cast<int>(j), groups[j]);
  }
  c.tsd = coalitionTaskSkillDegree(problem, c.groups);
  return c;
}

bool lexLess(const std::vector<std::vector<int>>& a, const std::vector<std::vector<int>>& b) {
  return a < b;  // vectors compare lexicographically: evader by evader, member by member
}

}  // namespace detail

double coalitionTaskSkillDegree(const CoalitionProblem& problem, const std::vector<Group>& groups) {
  if (groups.empty()) return 0.0;
  const double dmax = maxDistance(problem);
  double sum = 0;
  for (const Group& g : groups) {
    std::vector<double> degrees;
    std::vector<Cell> cells;
    for (std::uint32_t id : g.pursuers)
      for (const auto& q : problem.pursuers)
        if (q.id == id) {
          degrees.push_back(pursuerProcessingDegree(q.tasks_achieved, q.tasks_affected));
          cells.push_back(q.pos);
        }
    Cell target{};
    for (const auto& e : problem.evaders)
      if (e.id == g.evader) target = e.pos;
    double tying = 0;
    for (const auto& t : problem.tying) {
      std::vector<std::uint32_t> members = t.pursuers;
      std::sort(members.begin(), members.end());
      if (t.evader == g.evader && members == g.pursuers) tying = std::max(tying, t.value);
    }
    sum +=
        taskSkillDegree(taskProcessingDegree(degrees),
                        goalDistanceScore(averageGoalDistance(cells, target), dmax), tying, problem.weights);
  }
  return sum / static_cast<double>(groups.size());
}

std::int64_t coalitionScore(const CoalitionProblem& problem, const std::vector<Group>& groups) {
  const detail::ScoredProblem s = detail::prepare(problem);
  std::int64_t score = 0;
  for (const Group& g : groups) {
    int j = -1;
    for (std::size_t k = 0; k < s.evaders.size(); ++k)
      if (s.evaders[k].id == g.evader) j = static_cast<int>(k);
    if (j < 0) continue;
    std::vector<int> members;
    for (std::uint32_t id : g.pursuers)
      for (std::size_t i = 0; i < s.pursuers.size(); ++i)
        if (s.pursuers[i].id == id) members.push_back(static_cast<int>(i));
    std::sort(members.begin(), members.end());
    for (int i : members) score += s.pair[j][i];
    score += s.tyingBonus(j, members);
  }
  return score;
}

}  // namespace pursuit::coordinator
