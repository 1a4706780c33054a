#include "convert.hpp"

#include <algorithm>

#include "pursuit/protocol/map_cells.hpp"

namespace pursuit::dds::fastdds {
// Samples are checked against the IDL's bounds before they are converted (wellFormed): nothing is cut here.

::pursuit::GridMap toWire(const GridMapMsg& m) {
  ::pursuit::GridMap w;
  w.width(m.width);
  w.height(m.height);
  auto cells = protocol::cellsToWire(m.cells);
  w.cells(std::move(cells.cells));
  w.cells_packed(std::move(cells.cells_packed));
  w.scenario(m.scenario);
  w.run_id(m.run_id);
  w.seed(m.seed);
  w.coalition(m.coalition);
  w.planner(m.planner);
  w.scenario_digest(m.scenario_digest);
  w.scenario_text(std::vector<std::uint8_t>(m.scenario_text.begin(), m.scenario_text.end()));
  return w;
}

GridMapMsg fromWire(const ::pursuit::GridMap& w) {
  GridMapMsg m;
  m.width = w.width();
  m.height = w.height();
  auto cells = protocol::cellsFromWire(m.width, m.height, w.cells(), w.cells_packed());
  m.cells = std::move(cells.cells);
  m.cells_fault = std::move(cells.fault);
  m.scenario = w.scenario().to_string();
  m.run_id = w.run_id();
  m.seed = w.seed();
  m.coalition = w.coalition().to_string();
  m.planner = w.planner().to_string();
  m.scenario_digest = w.scenario_digest();
  m.scenario_text.assign(w.scenario_text().begin(), w.scenario_text().end());
  return m;
}

::pursuit::WorldState toWire(const WorldStateMsg& m) {
  ::pursuit::WorldState w;
  w.episode(m.episode);
  w.tick(m.tick);
  w.task_epoch(m.task_epoch);
  w.digest(m.digest);
  for (const auto& a : m.agents) {
    ::pursuit::AgentPose p;
    p.agent_id(a.agent_id);
    p.role(a.role);
    p.x(a.x);
    p.y(a.y);
    p.group(a.group);
    w.agents().push_back(p);
  }
  w.run_id(m.run_id);
  w.phase(static_cast<uint8_t>(m.phase));
  w.captured(m.captured);
  w.refused(m.refused);
  w.epoch_start_tick(m.epoch_start_tick);
  w.omega(m.omega);
  return w;
}

WorldStateMsg fromWire(const ::pursuit::WorldState& w) {
  WorldStateMsg m;
  m.episode = w.episode();
  m.tick = w.tick();
  m.task_epoch = w.task_epoch();
  m.digest = w.digest();
  for (const auto& p : w.agents()) m.agents.push_back({p.agent_id(), p.role(), p.x(), p.y(), p.group()});
  m.run_id = w.run_id();
  m.phase = static_cast<Phase>(w.phase());  // an unknown phase is refused by wellFormed
  m.captured = w.captured();
  m.refused = w.refused();
  m.epoch_start_tick = w.epoch_start_tick();
  m.omega = w.omega();
  return m;
}

::pursuit::MoveIntent toWire(const MoveIntentMsg& m) {
  ::pursuit::MoveIntent w;
  w.agent_id(m.agent_id);
  w.episode(m.episode);
  w.tick(m.tick);
  w.action(m.action);
  w.group(m.group);
  w.played(m.played);
  w.refused(m.refused);
  w.omega(m.omega);
  w.reward(m.reward);
  return w;
}

MoveIntentMsg fromWire(const ::pursuit::MoveIntent& w) {
  return {w.agent_id(), w.episode(), w.tick(),   w.action(), w.group(),
          w.played(),   w.omega(),   w.reward(), w.refused()};
}

::pursuit::SkillAdvert toWire(const SkillAdvertMsg& m) {
  ::pursuit::SkillAdvert w;
  w.agent_id(m.agent_id);
  w.epoch(m.epoch);
  w.round(m.round);
  w.tasks_achieved(m.tasks_achieved);
  w.tasks_affected(m.tasks_affected);
  w.omega(m.omega);
  for (const auto& d : m.distances) {
    ::pursuit::EvaderDistance e;
    e.evader(d.evader);
    e.distance(d.distance);
    w.distances().push_back(e);
  }
  for (const auto& t : m.tying) {
    ::pursuit::TyingEntry e;
    e.evader(t.evader);
    e.pursuers(t.pursuers);
    e.value(t.value);
    w.tying().push_back(e);
  }
  w.vote_round(m.vote_round);
  w.vote_view_digest(m.vote_view_digest);
  w.vote_coalition_digest(m.vote_coalition_digest);
  w.vote_view(m.vote_view);
  return w;
}

SkillAdvertMsg fromWire(const ::pursuit::SkillAdvert& w) {
  SkillAdvertMsg m;
  m.agent_id = w.agent_id();
  m.epoch = w.epoch();
  m.round = w.round();
  m.tasks_achieved = w.tasks_achieved();
  m.tasks_affected = w.tasks_affected();
  m.omega = w.omega();
  for (const auto& d : w.distances()) m.distances.push_back({d.evader(), d.distance()});
  for (const auto& t : w.tying()) m.tying.push_back({t.evader(), t.pursuers(), t.value()});
  m.vote_round = w.vote_round();
  m.vote_view_digest = w.vote_view_digest();
  m.vote_coalition_digest = w.vote_coalition_digest();
  m.vote_view = w.vote_view();
  return m;
}

::pursuit::RoleProposal toWire(const RoleProposalMsg& m) {
  ::pursuit::RoleProposal w;
  w.agent_id(m.agent_id);
  w.epoch(m.epoch);
  w.round(m.round);
  w.view_digest(m.view_digest);
  w.coalition_digest(m.coalition_digest);
  w.evader(m.evader);
  w.members(m.members);
  return w;
}

RoleProposalMsg fromWire(const ::pursuit::RoleProposal& w) {
  return {w.epoch(), w.round(), w.agent_id(), w.view_digest(), w.coalition_digest(), w.evader(), w.members()};
}

::pursuit::RoleCommit toWire(const RoleCommitMsg& m) {
  ::pursuit::RoleCommit w;
  w.agent_id(m.agent_id);
  w.epoch(m.epoch);
  w.round(m.round);
  w.view_digest(m.view_digest);
  w.digest(m.coalition_digest);
  w.view(m.view);
  w.tsd(m.tsd);
  w.deliveries(m.deliveries);
  return w;
}

RoleCommitMsg fromWire(const ::pursuit::RoleCommit& w) {
  return {w.epoch(), w.round(), w.agent_id(), w.view_digest(), w.digest(), w.view(), w.tsd(), w.deliveries()};
}

::pursuit::AgentStatus toWire(const AgentStatusMsg& m) {
  ::pursuit::AgentStatus w;
  w.agent_id(m.agent_id);
  w.role(m.role);
  w.episode(m.episode);
  w.tick(m.tick);
  w.epoch(m.epoch);
  w.committed(m.committed);
  w.vendor(m.vendor);
  w.peers(m.peers);
  w.nonce(m.nonce);
  w.stage(static_cast<std::uint8_t>(m.stage));
  w.scenario_digest(m.scenario_digest);
  w.seed(m.seed);
  w.heard(m.heard);
  return w;
}

AgentStatusMsg fromWire(const ::pursuit::AgentStatus& w) {
  AgentStatusMsg m;
  m.agent_id = w.agent_id();
  m.role = w.role();
  m.episode = w.episode();
  m.tick = w.tick();
  m.epoch = w.epoch();
  m.committed = w.committed();
  m.vendor = w.vendor().to_string();
  m.peers = w.peers();
  m.nonce = w.nonce();
  m.stage = static_cast<AgentStage>(w.stage());  // an unknown stage is refused by the reader
  m.scenario_digest = w.scenario_digest();
  m.seed = w.seed();
  m.heard = w.heard();
  return m;
}

}  // namespace pursuit::dds::fastdds
