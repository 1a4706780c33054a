// The inputs of the agreement (DESIGN §5): the coalition problem of a view, the digests that peers compare,
// and the checks an advert must pass before it is trusted.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "pursuit/coordinator/agreement.hpp"
#include "pursuit/core/fnv1a.hpp"
#include "pursuit/core/ids.hpp"

namespace pursuit::coordinator {

namespace {
Agreement::AdvertRefs refsOf(const std::vector<SkillAdvertMsg>& adverts) {
  Agreement::AdvertRefs refs;
  refs.reserve(adverts.size());
  for (const auto& a : adverts) refs.push_back(&a);
  return refs;
}
}  // namespace

CoalitionProblem Agreement::problemOf(const EpochInputs& inputs, const std::vector<SkillAdvertMsg>& adverts) {
  return problemOf(inputs, refsOf(adverts));
}

std::uint64_t Agreement::viewDigest(std::uint32_t epoch, const std::vector<SkillAdvertMsg>& adverts) {
  return viewDigest(epoch, refsOf(adverts));
}

CoalitionProblem Agreement::problemOf(const EpochInputs& inputs, const AdvertRefs& adverts) {
  CoalitionProblem p;
  p.width = inputs.width;
  p.height = inputs.height;
  p.weights = inputs.weights;
  p.evaders = inputs.evaders;
  std::vector<std::uint32_t> ids;
  for (const SkillAdvertMsg* advert : adverts) {
    const SkillAdvertMsg& a = *advert;
    p.pursuers.push_back({a.agent_id, inputs.pursuers.at(a.agent_id), a.tasks_achieved, a.tasks_affected});
    ids.push_back(a.agent_id);
  }
  std::sort(ids.begin(), ids.end());
  // Tying: the union of what the members hold, for groups entirely inside the view; the larger value wins.
  std::map<std::pair<std::uint32_t, std::vector<std::uint32_t>>, double> tying;
  for (const SkillAdvertMsg* a : adverts)
    for (const auto& t : a->tying) {
      if (!std::all_of(t.pursuers.begin(), t.pursuers.end(),
                       [&](std::uint32_t m) { return contains(ids, m); }))
        continue;
      if (std::none_of(p.evaders.begin(), p.evaders.end(), [&](const EvaderInput& e) {
            return e.id == t.evader && e.required == t.pursuers.size();
          }))
        continue;
      double& v = tying[{t.evader, t.pursuers}];
      v = std::max(v, t.value);
    }
  for (const auto& [key, v] : tying) p.tying.push_back({key.first, key.second, v});
  return p;
}

// Every list is length-prefixed (Fnv1a::ids, and the counts of adverts and tying entries), so that two
// different views cannot hash alike by moving ids from one list to the next.
std::uint64_t Agreement::viewDigest(std::uint32_t epoch, const AdvertRefs& adverts) {
  Fnv1a h;
  h.word(epoch).word(adverts.size());
  for (const SkillAdvertMsg* advert : adverts) {
    const SkillAdvertMsg& a = *advert;
    h.word(a.agent_id).word(a.tasks_achieved).word(a.tasks_affected).word(a.tying.size());
    for (const auto& t : a.tying) h.word(t.evader).ids(t.pursuers).real(t.value);
  }
  return h.value();
}

std::uint64_t Agreement::coalitionDigest(const Coalition& coalition) {
  Fnv1a h;
  for (const Group& g : coalition.groups) h.word(g.evader).ids(g.pursuers);
  return h.value();
}

Status Agreement::invalidAdvert(const SkillAdvertMsg& m) const {
  if (!knownPursuer(m.agent_id)) return Error{"unknown pursuer"};
  if (m.tasks_achieved > m.tasks_affected) return Error{"tasks_achieved exceeds tasks_affected"};
  if (std::abs(m.omega - pursuerProcessingDegree(m.tasks_achieved, m.tasks_affected)) > 1e-9)
    return Error{"omega does not match its ts/ta"};
  if (m.distances.size() != inputs_.evaders.size()) return Error{"Dist does not list every active evader"};
  const std::size_t row = static_cast<std::size_t>(
      std::lower_bound(pursuer_ids_.begin(), pursuer_ids_.end(), m.agent_id) - pursuer_ids_.begin());
  const double* expected = expected_dist_->data() + row * inputs_.evaders.size();
  for (std::size_t k = 0; k < inputs_.evaders.size(); ++k) {
    const std::uint32_t e = inputs_.evaders[k].id;
    // The evaders' order, as every honest sender lists them; any other order is searched.
    auto it = m.distances[k].evader == e ? m.distances.begin() + static_cast<std::ptrdiff_t>(k)
                                         : std::find_if(m.distances.begin(), m.distances.end(),
                                                        [&](auto& d) { return d.evader == e; });
    if (it == m.distances.end()) return Error{"Dist misses evader " + std::to_string(e)};
    if (!(std::abs(it->distance - expected[k]) <= 1e-6))
      return Error{"Dist to evader " + std::to_string(e) + " does not match the positions"};
  }
  if (m.vote_round < -1 || (m.vote_round >= 0 && static_cast<std::uint32_t>(m.vote_round) >= m.round))
    return Error{"vote of round " + std::to_string(m.vote_round) + " is not earlier than its round " +
                 std::to_string(m.round)};
  if (m.vote_round == -1 && !m.vote_view.empty()) return Error{"vote view without a vote"};
  const auto known = [&](std::uint32_t id) { return knownPursuer(id); };
  if (m.vote_round >= 0 && (m.vote_view.empty() || !isSortedSet(m.vote_view) ||
                            !std::all_of(m.vote_view.begin(), m.vote_view.end(), known)))
    return Error{"its vote's view is not a set of known pursuers"};
  for (const auto& t : m.tying) {
    if (!(t.value >= 0.0 && t.value <= 1.0)) return Error{"tying value outside [0, 1]"};
    if (!isSortedSet(t.pursuers)) return Error{"tying group not a sorted set"};
    if (!contains(t.pursuers, m.agent_id)) return Error{"tying entry of a group it was not in"};
    for (std::uint32_t id : t.pursuers)
      if (!knownPursuer(id)) return Error{"tying group names unknown pursuer " + std::to_string(id)};
  }
  return {};
}

std::uint64_t Agreement::skillsDigest(const SkillAdvertMsg& m) { return viewDigest(0, AdvertRefs{&m}); }

}  // namespace pursuit::coordinator
