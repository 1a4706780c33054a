// The task epochs of a run (DESIGN §3, §6): their numbering, and the record of each (groups played, the
// agreement's rounds, TSD, view and deliveries from the pursuers' commits), kept in RunResult::epochs.
// Private to the runtime; owned by the world's thread.
#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include "pursuit/dds/bus.hpp"
#include "pursuit/runtime/results.hpp"

namespace pursuit::runtime {

class TaskEpochs {
 public:
  explicit TaskEpochs(std::vector<EpochRecord>& records) : records_(records) {}

  // A new task epoch begins at `tick` of `episode` (numbered on across episodes, from 1).
  void begin(std::uint32_t episode, std::uint32_t tick, dds::Clock::time_point now);
  std::uint32_t number() const { return number_; }  // the current epoch; 0 before the first
  std::uint32_t startTick() const { return start_tick_; }

  // The groups (evader → its pursuers) of a tick in which every live pursuer on the grid answered: the
  // epoch's first such tick gives its initial groups, the last one the groups finally played.
  void recordGroups(const std::map<std::uint32_t, std::vector<std::uint32_t>>& members);
  // A pursuer's commit (its id checked): counted when it is of the current epoch.
  void onCommit(const protocol::RoleCommitMsg& m, dds::Clock::time_point now);

 private:
  struct CommitSeen {
    std::uint32_t round = 0;
    std::uint32_t deliveries = 0;
  };
  EpochRecord* current();  // nullptr before the first epoch

  std::vector<EpochRecord>& records_;
  std::uint32_t number_ = 0;
  std::uint32_t start_tick_ = 0;
  dds::Clock::time_point began_{};
  bool groups_known_ = false;
  std::map<std::uint32_t, CommitSeen> commits_;  // each pursuer's latest commit of the epoch
};

}  // namespace pursuit::runtime
