#include "convert.hpp"

#include <algorithm>
#include <cstring>
#include <span>

#include "pursuit/protocol/map_cells.hpp"

namespace pursuit::dds::cyclonedds {
namespace {

// Points a C sequence at `v` (checked against the IDL bound by wellFormed before it gets here); the sequence
// does not own the buffer.
template <typename Seq, typename T>
void point(Seq& s, std::vector<T>& v) {
  s._maximum = s._length = static_cast<std::uint32_t>(v.size());
  s._buffer = v.empty() ? nullptr : v.data();
  s._release = false;
}

template <typename Seq>
auto copyOf(const Seq& s) {
  using T = std::remove_pointer_t<decltype(s._buffer)>;
  return std::vector<std::remove_const_t<T>>(s._buffer, s._buffer + s._length);
}

template <typename Seq>
auto viewOf(const Seq& s) {
  using T = std::remove_pointer_t<decltype(s._buffer)>;
  return std::span<const std::remove_const_t<T>>(s._buffer, s._length);
}

template <std::size_t N>
void copyString(char (&out)[N], const std::string& in) {
  const std::size_t n = std::min(in.size(), N - 1);
  std::memcpy(out, in.data(), n);
  out[n] = '\0';
}

template <std::size_t N>
std::string stringOf(const char (&in)[N]) {
  return std::string(in, strnlen(in, N));
}

}  // namespace

void toWire(const GridMapMsg& m, GridMapWire& w) {
  w.sample.width = m.width;
  w.sample.height = m.height;
  auto cells = protocol::cellsToWire(m.cells);
  w.cells = std::move(cells.cells);
  w.cells_packed = std::move(cells.cells_packed);
  point(w.sample.cells, w.cells);
  point(w.sample.cells_packed, w.cells_packed);
  copyString(w.sample.scenario, m.scenario);
  w.sample.run_id = m.run_id;
  w.sample.seed = m.seed;
  copyString(w.sample.coalition, m.coalition);
  copyString(w.sample.planner, m.planner);
  w.sample.scenario_digest = m.scenario_digest;
  w.scenario_text.assign(m.scenario_text.begin(), m.scenario_text.end());
  point(w.sample.scenario_text, w.scenario_text);
}

Message fromWire(const pursuit_GridMap& w) {
  GridMapMsg m;
  m.width = w.width;
  m.height = w.height;
  auto cells = protocol::cellsFromWire(m.width, m.height, viewOf(w.cells), viewOf(w.cells_packed));
  m.cells = std::move(cells.cells);
  m.cells_fault = std::move(cells.fault);
  m.scenario = stringOf(w.scenario);
  m.run_id = w.run_id;
  m.seed = w.seed;
  m.coalition = stringOf(w.coalition);
  m.planner = stringOf(w.planner);
  m.scenario_digest = w.scenario_digest;
  const auto text = copyOf(w.scenario_text);
  m.scenario_text.assign(text.begin(), text.end());
  return m;
}

void toWire(const WorldStateMsg& m, WorldStateWire& w) {
  w.sample.episode = m.episode;
  w.sample.tick = m.tick;
  w.sample.task_epoch = m.task_epoch;
  w.sample.digest = m.digest;
  w.agents.clear();
  for (const auto& a : m.agents) w.agents.push_back({a.agent_id, a.role, a.x, a.y, a.group});
  point(w.sample.agents, w.agents);
  w.sample.run_id = m.run_id;
  w.sample.phase = static_cast<std::uint8_t>(m.phase);
  w.captured = m.captured;
  w.refused = m.refused;
  point(w.sample.captured, w.captured);
  point(w.sample.refused, w.refused);
  w.sample.epoch_start_tick = m.epoch_start_tick;
  w.sample.omega = m.omega;
}

Message fromWire(const pursuit_WorldState& w) {
  WorldStateMsg m;
  m.episode = w.episode;
  m.tick = w.tick;
  m.task_epoch = w.task_epoch;
  m.digest = w.digest;
  for (std::uint32_t i = 0; i < w.agents._length; ++i) {
    const auto& p = w.agents._buffer[i];
    m.agents.push_back({p.agent_id, p.role, p.x, p.y, p.group});
  }
  m.run_id = w.run_id;
  m.phase = static_cast<Phase>(w.phase);  // an unknown phase is refused by wellFormed
  m.captured = copyOf(w.captured);
  m.refused = copyOf(w.refused);
  m.epoch_start_tick = w.epoch_start_tick;
  m.omega = w.omega;
  return m;
}

void toWire(const MoveIntentMsg& m, MoveIntentWire& w) {
  w.sample = {m.agent_id, m.episode, m.tick, m.action, m.group, m.played, m.omega, m.reward, m.refused};
}

Message fromWire(const pursuit_MoveIntent& w) {
  return MoveIntentMsg{w.agent_id, w.episode, w.tick,   w.action, w.group,
                       w.played,   w.omega,   w.reward, w.refused};
}

void toWire(const SkillAdvertMsg& m, SkillAdvertWire& w) {
  w.sample.agent_id = m.agent_id;
  w.sample.epoch = m.epoch;
  w.sample.round = m.round;
  w.sample.tasks_achieved = m.tasks_achieved;
  w.sample.tasks_affected = m.tasks_affected;
  w.sample.omega = m.omega;
  w.distances.clear();
  for (const auto& d : m.distances) w.distances.push_back({d.evader, d.distance});
  point(w.sample.distances, w.distances);
  const std::size_t entries = m.tying.size();
  w.members.assign(entries, {});
  w.tying.assign(entries, {});
  for (std::size_t k = 0; k < entries; ++k) {
    w.members[k] = m.tying[k].pursuers;
    w.tying[k].evader = m.tying[k].evader;
    point(w.tying[k].pursuers, w.members[k]);
    w.tying[k].value = m.tying[k].value;
  }
  point(w.sample.tying, w.tying);
  w.sample.vote_round = m.vote_round;
  w.sample.vote_view_digest = m.vote_view_digest;
  w.sample.vote_coalition_digest = m.vote_coalition_digest;
  w.vote_view = m.vote_view;
  point(w.sample.vote_view, w.vote_view);
}

Message fromWire(const pursuit_SkillAdvert& w) {
  SkillAdvertMsg m;
  m.agent_id = w.agent_id;
  m.epoch = w.epoch;
  m.round = w.round;
  m.tasks_achieved = w.tasks_achieved;
  m.tasks_affected = w.tasks_affected;
  m.omega = w.omega;
  for (std::uint32_t i = 0; i < w.distances._length; ++i)
    m.distances.push_back({w.distances._buffer[i].evader, w.distances._buffer[i].distance});
  for (std::uint32_t i = 0; i < w.tying._length; ++i) {
    const auto& t = w.tying._buffer[i];
    m.tying.push_back({t.evader, copyOf(t.pursuers), t.value});
  }
  m.vote_round = w.vote_round;
  m.vote_view_digest = w.vote_view_digest;
  m.vote_coalition_digest = w.vote_coalition_digest;
  m.vote_view = copyOf(w.vote_view);
  return m;
}

void toWire(const RoleProposalMsg& m, RoleProposalWire& w) {
  w.sample.agent_id = m.agent_id;
  w.sample.epoch = m.epoch;
  w.sample.round = m.round;
  w.sample.view_digest = m.view_digest;
  w.sample.coalition_digest = m.coalition_digest;
  w.sample.evader = m.evader;
  w.members = m.members;
  point(w.sample.members, w.members);
}

Message fromWire(const pursuit_RoleProposal& w) {
  return RoleProposalMsg{w.epoch,  w.round,          w.agent_id, w.view_digest, w.coalition_digest,
                         w.evader, copyOf(w.members)};
}

void toWire(const RoleCommitMsg& m, RoleCommitWire& w) {
  w.sample.agent_id = m.agent_id;
  w.sample.epoch = m.epoch;
  w.sample.round = m.round;
  w.sample.view_digest = m.view_digest;
  w.sample.digest = m.coalition_digest;
  w.view = m.view;
  point(w.sample.view, w.view);
  w.sample.tsd = m.tsd;
  w.sample.deliveries = m.deliveries;
}

Message fromWire(const pursuit_RoleCommit& w) {
  return RoleCommitMsg{w.epoch,  w.round,        w.agent_id, w.view_digest,
                       w.digest, copyOf(w.view), w.tsd,      w.deliveries};
}

void toWire(const AgentStatusMsg& m, AgentStatusWire& w) {
  w.sample.agent_id = m.agent_id;
  w.sample.role = m.role;
  w.sample.episode = m.episode;
  w.sample.tick = m.tick;
  w.sample.epoch = m.epoch;
  w.sample.committed = m.committed;
  copyString(w.sample.vendor, m.vendor);
  w.sample.peers = m.peers;
  w.sample.nonce = m.nonce;
  w.sample.stage = static_cast<std::uint8_t>(m.stage);
  w.sample.scenario_digest = m.scenario_digest;
  w.sample.seed = m.seed;
  w.heard = m.heard;
  point(w.sample.heard, w.heard);
}

Message fromWire(const pursuit_AgentStatus& w) {
  AgentStatusMsg m;
  m.agent_id = w.agent_id;
  m.role = w.role;
  m.episode = w.episode;
  m.tick = w.tick;
  m.epoch = w.epoch;
  m.committed = w.committed;
  m.vendor = stringOf(w.vendor);
  m.peers = w.peers;
  m.nonce = w.nonce;
  m.stage = static_cast<AgentStage>(w.stage);  // an unknown stage is refused by the reader
  m.scenario_digest = w.scenario_digest;
  m.seed = w.seed;
  m.heard = copyOf(w.heard);
  return m;
}

}  // namespace pursuit::dds::cyclonedds
