// The task epochs' numbering and records (see task_epochs.hpp).
#include "task_epochs.hpp"

#include <algorithm>

namespace pursuit::runtime {

using dds::Clock;

void TaskEpochs::begin(std::uint32_t episode, std::uint32_t tick, Clock::time_point now) {
  ++number_;
  start_tick_ = tick;
  EpochRecord e;
  e.episode = episode;
  e.task_epoch = number_;
  e.start_tick = tick;
  e.rounds = 0;
  records_.push_back(e);
  began_ = now;
  groups_known_ = false;
  commits_.clear();
}

EpochRecord* TaskEpochs::current() { return number_ == 0 ? nullptr : &records_.back(); }

void TaskEpochs::recordGroups(const std::map<std::uint32_t, std::vector<std::uint32_t>>& members) {
  EpochRecord* e = current();
  if (!e) return;
  e->groups.clear();
  for (const auto& [evader, ids] : members) e->groups.push_back({evader, ids});
  if (!groups_known_) e->initial_groups = e->groups;
  groups_known_ = true;
}

void TaskEpochs::onCommit(const protocol::RoleCommitMsg& m, Clock::time_point now) {
  EpochRecord* e = current();
  if (!e || m.epoch != number_) return;
  auto [seen, fresh] = commits_.try_emplace(m.agent_id, CommitSeen{m.round, m.deliveries});
  if (!fresh && m.round >= seen->second.round) seen->second = {m.round, m.deliveries};
  e->deliveries = 0;
  for (const auto& [id, c] : commits_) e->deliveries += c.deliveries;
  e->rounds = std::max(e->rounds, m.round + 1);
  if (m.round + 1 == e->rounds) {  // the highest round so far
    e->tsd = m.tsd;
    e->view = m.view;
  }
  e->agreement_us =
      static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(now - began_).count());
}

}  // namespace pursuit::runtime
