#include "world_presence.hpp"

#include <algorithm>

namespace pursuit::runtime {

using dds::Clock;
using std::chrono::milliseconds;

namespace {
constexpr std::size_t kProcessesKept = 8;  // nonces remembered per id (the most recent)

milliseconds since(Clock::time_point then, Clock::time_point now) {
  return std::chrono::duration_cast<milliseconds>(now - then);
}
}  // namespace

WorldPresence::WorldPresence(std::map<std::uint32_t, world::Role> roles, std::uint64_t scenario_digest,
                             milliseconds lease)
    : scenario_digest_(scenario_digest), lease_(lease) {
  for (const auto& [id, role] : roles) agents_[id].role = role;
}

WorldPresence::News WorldPresence::onHeartbeat(const protocol::AgentStatusMsg& m, Clock::time_point now) {
  Agent& a = agents_.at(m.agent_id);
  News news;
  const std::uint64_t order = ++heartbeats_;
  if (m.stage != protocol::AgentStage::kClaiming) {
    // Two live processes alternate; a restarted one follows its predecessor, which is heard no more.
    if (auto previous = a.processes.find(m.nonce); previous != a.processes.end())
      for (const auto& [nonce, p] : a.processes)
        if (nonce != m.nonce && p.order > previous->second.order && now - p.heard < lease_)
          news.duplicate = true;
    a.processes[m.nonce] = {order, now};
    if (a.processes.size() > kProcessesKept)
      a.processes.erase(
          std::min_element(a.processes.begin(), a.processes.end(),
                           [](const auto& x, const auto& y) { return x.second.order < y.second.order; }));
  }
  if (news.duplicate) a.duplicate_until = now + lease_;
  a.nonce = m.nonce;
  a.stage = m.stage;
  a.scenario_digest = m.scenario_digest;
  a.heard = m.heard;
  a.seen = now;
  const bool announces =
      m.stage == protocol::AgentStage::kJoined || m.stage == protocol::AgentStage::kWaitingForWorld;
  if (announces && a.playing != 0 && m.nonce != a.playing && !a.lost) news.replaced = true;
  if (m.stage == protocol::AgentStage::kJoined && m.scenario_digest == scenario_digest_) {
    a.joined = true;
    a.life = now;
    news.joined = true;
    if (a.lost && !a.back) news.back = a.back = true;
  }
  return news;
}

bool WorldPresence::renew(std::uint32_t id, Clock::time_point now) {
  auto it = agents_.find(id);
  if (it == agents_.end() || !it->second.joined) return false;
  Agent& a = it->second;
  a.seen = a.life = now;
  if (!a.lost || a.back) return false;
  a.back = true;
  return true;
}

std::vector<std::pair<std::uint32_t, milliseconds>> WorldPresence::overdue(Clock::time_point now) const {
  std::vector<std::pair<std::uint32_t, milliseconds>> out;
  for (const auto& [id, a] : agents_)
    if (a.joined && !a.lost && a.life && now - *a.life > lease_) out.emplace_back(id, since(*a.life, now));
  return out;
}

milliseconds WorldPresence::silentFor(std::uint32_t id, Clock::time_point now) const {
  const Agent& a = agents_.at(id);
  const auto& last = a.joined ? a.life : a.seen;
  return last ? since(*last, now) : milliseconds(0);
}

void WorldPresence::markLost(std::uint32_t id, bool heard_since) {
  Agent& a = agents_.at(id);
  a.lost = true;
  a.back = heard_since;
  a.playing = 0;
}

bool WorldPresence::anyJoined() const {
  return std::any_of(agents_.begin(), agents_.end(), [](const auto& a) { return a.second.joined; });
}

bool WorldPresence::lost(std::uint32_t id) const {
  auto it = agents_.find(id);
  return it != agents_.end() && it->second.lost;
}

std::set<std::uint32_t> WorldPresence::beginEpisode(Clock::time_point now) {
  std::set<std::uint32_t> absent;
  for (auto& [id, a] : agents_) {
    if (a.lost && a.life && now - *a.life <= lease_) a.lost = a.back = false;
    if (a.lost) {
      absent.insert(id);
      continue;
    }
    a.playing = a.nonce;
  }
  return absent;
}

bool WorldPresence::duplicated(std::uint32_t id, Clock::time_point now) const {
  auto it = agents_.find(id);
  return it != agents_.end() && now < it->second.duplicate_until;
}

std::vector<std::string> WorldPresence::startProblems(Clock::time_point now) const {
  std::vector<std::string> lines;
  std::vector<std::uint32_t> pursuers;
  for (const auto& [id, a] : agents_)
    if (a.role == world::Role::kPursuer) pursuers.push_back(id);
  for (const auto& [id, a] : agents_) {
    const std::string who = (a.role == world::Role::kPursuer ? "pursuer " : "evader ") + std::to_string(id);
    if (!a.seen) {
      lines.push_back(who + ": the world hears nothing from it (not started, or it cannot reach the world)");
      continue;
    }
    if (now - *a.seen > lease_) {
      lines.push_back(who + ": not heard for " + std::to_string(since(*a.seen, now).count()) +
                      " ms (it stopped, or lost its way to the world)");
      continue;
    }
    if (duplicated(id, now)) lines.push_back(who + ": two processes play it");
    switch (a.stage) {
      case protocol::AgentStage::kClaiming:
        lines.push_back(who + ": its heartbeat says it is still claiming an id");
        continue;
      case protocol::AgentStage::kWaitingForWorld:
        lines.push_back(
            who + ": it does not receive the world's map (the world hears it, it does not hear the world)");
        continue;
      case protocol::AgentStage::kRefused:
        lines.push_back(who + ": it refused to join (its scenario or flags differ from the world's)");
        continue;
      case protocol::AgentStage::kJoined:
        break;
    }
    if (a.scenario_digest != scenario_digest_) {
      lines.push_back(who + ": it plays a different scenario");
      continue;
    }
    if (a.role != world::Role::kPursuer) continue;
    std::string unheard;
    for (std::uint32_t other : pursuers)
      if (other != id && !std::binary_search(a.heard.begin(), a.heard.end(), other))
        unheard += (unheard.empty() ? "" : ", ") + std::to_string(other);
    if (!unheard.empty()) lines.push_back(who + " does not hear pursuer(s) " + unheard);
  }
  return lines;
}

}  // namespace pursuit::runtime
