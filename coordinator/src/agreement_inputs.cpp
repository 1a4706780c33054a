// The inputs of the agreement (DESIGN §5): the coalition problem of a view, the digests that peers compare,
// and the checks an advert must pass before it is trusted.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "pursuit/coordinator/agreement.hpp"

namespace pursuit::coordinator {
namespace {

class Fnv {
 public:
  void add(std::uint64_t v) {
    for (int b = 0; b < 8; ++b) {
      h_ ^= (v >> (8 * b)) & 0xFF;
      h_ *= 0x100000001b3ULL;
    }
  }
  void add(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    add(bits);
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

bool contains(const std::vector<std::uint32_t>& sorted, std::uint32_t id) {
  return std::binary_search(sorted.begin(), sorted.end(), id);
}

bool sortedSet(const std::vector<std::uint32_t>& ids) {
  return std::is_sorted(ids.begin(), ids.end()) && std::adjacent_find(ids.begin(), ids.end()) == ids.end();
}

}  // namespace

CoalitionProblem Agreement::problemOf(const EpochInputs& inputs, const std::vector<SkillAdvertMsg>& adverts) {
  CoalitionProblem p;
  p.width = inputs.width;
  p.height = inputs.height;
  p.weights = inputs.weights;
  p.evaders = inputs.evaders;
  std::vector<std::uint32_t> ids;
  for (const auto& a : adverts) {
    p.pursuers.push_back({a.agent_id, inputs.pursuers.at(a.agent_id), a.tasks_achieved, a.tasks_affected});
    ids.push_back(a.agent_id);
  }
  std::sort(ids.begin(), ids.end());
  // Tying: the union of what the members hold, for groups entirely inside the view; the larger value wins.
  std::map<std::pair<std::uint32_t, std::vector<std::uint32_t>>, double> tying;
  for (const auto& a : adverts)
    for (const auto& t : a.tying) {
      if (!std::all_of(t.pursuers.begin(), t.pursuers.end(), [&](std::uint32_t m) { return contains(ids, m); }))
        continue;
      if (std::none_of(p.evaders.begin(), p.evaders.end(),
                       [&](const EvaderInput& e) { return e.id == t.evader && e.required == t.pursuers.size(); }))
        continue;
      double& v = tying[{t.evader, t.pursuers}];
      v = std::max(v, t.value);
    }
  for (const auto& [key, v] : tying) p.tying.push_back({key.first, key.second, v});
  return p;
}

std::uint64_t Agreement::viewDigest(std::uint32_t epoch, const std::vector<SkillAdvertMsg>& adverts) {
  Fnv h;
  h.add(static_cast<std::uint64_t>(epoch));
  for (const auto& a : adverts) {
    h.add(static_cast<std::uint64_t>(a.agent_id));
    h.add(static_cast<std::uint64_t>(a.tasks_achieved));
    h.add(static_cast<std::uint64_t>(a.tasks_affected));
    for (const auto& t : a.tying) {
      h.add(static_cast<std::uint64_t>(t.evader));
      for (std::uint32_t m : t.pursuers) h.add(static_cast<std::uint64_t>(m));
      h.add(t.value);
    }
  }
  return h.value();
}

std::uint64_t Agreement::coalitionDigest(const Coalition& coalition) {
  Fnv h;
  for (const Group& g : coalition.groups) {
    h.add(static_cast<std::uint64_t>(g.evader));
    h.add(static_cast<std::uint64_t>(g.pursuers.size()));
    for (std::uint32_t m : g.pursuers) h.add(static_cast<std::uint64_t>(m));
  }
  return h.value();
}

std::optional<std::string> Agreement::invalidAdvert(const SkillAdvertMsg& m) const {
  if (!knownPursuer(m.agent_id)) return "unknown pursuer";
  if (m.tasks_achieved > m.tasks_affected) return "tasks_achieved exceeds tasks_affected";
  if (std::abs(m.omega - pursuerProcessingDegree(m.tasks_achieved, m.tasks_affected)) > 1e-9)
    return "omega does not match its ts/ta";
  const Cell at = inputs_.pursuers.at(m.agent_id);
  if (m.distances.size() != inputs_.evaders.size()) return "Dist does not list every active evader";
  for (const auto& e : inputs_.evaders) {
    auto it = std::find_if(m.distances.begin(), m.distances.end(), [&](auto& d) { return d.evader == e.id; });
    if (it == m.distances.end()) return "Dist misses evader " + std::to_string(e.id);
    if (!(std::abs(it->distance - world::euclideanDistance(at, e.pos)) <= 1e-6))
      return "Dist to evader " + std::to_string(e.id) + " does not match the positions";
  }
  if (m.vote_round < -1 || (m.vote_round >= 0 && static_cast<std::uint32_t>(m.vote_round) >= m.round))
    return "vote of round " + std::to_string(m.vote_round) + " is not earlier than its round " + std::to_string(m.round);
  if (m.vote_round == -1 && !m.vote_view.empty()) return "vote view without a vote";
  if (m.vote_round >= 0 && (m.vote_view.empty() || !sortedSet(m.vote_view) ||
                            !std::all_of(m.vote_view.begin(), m.vote_view.end(), [&](std::uint32_t id) { return knownPursuer(id); })))
    return "its vote's view is not a set of known pursuers";
  for (const auto& t : m.tying) {
    if (!(t.value >= 0.0 && t.value <= 1.0)) return "tying value outside [0, 1]";
    if (!sortedSet(t.pursuers)) return "tying group not a sorted set";
    if (!contains(t.pursuers, m.agent_id)) return "tying entry of a group it was not in";
    for (std::uint32_t id : t.pursuers)
      if (!knownPursuer(id)) return "tying group names unknown pursuer " + std::to_string(id);
  }
  return std::nullopt;
}

std::uint64_t Agreement::skillsDigest(const SkillAdvertMsg& m) { return viewDigest(0, {m}); }

}  // namespace pursuit::coordinator
