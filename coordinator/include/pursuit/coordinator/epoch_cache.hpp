// What the pursuers of one process compute alike in an epoch, computed once for all of them (in process,
// `pursuit sim`: a thousand pursuers hold the same view). Every pursuer still receives every advert,
// proposal and commit and decides for itself; only the pure functions of identical inputs are looked up:
// the optimum of a view (by the digest of the epoch's inputs, the view digest and the solver) and the
// expected Dist of every pursuer to every evader (by the inputs' digest). Over DDS each process has its own.
// Not thread-safe: the thread that drives every Agreement sharing it. Bounded: the oldest entries go first;
// verdicts and Dist tables are kept for the last kRecentInputs epochs' inputs only (a Dist table is
// pursuers × evaders doubles, 2 MB at 1,000 × 250; a verdict holds its advert).
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "pursuit/coordinator/coalition.hpp"
#include "pursuit/core/result.hpp"
#include "pursuit/protocol/messages.hpp"

namespace pursuit::coordinator {

struct EpochInputs;

class EpochCache {
 public:
  static constexpr std::size_t kRecentInputs = 2;
  explicit EpochCache(std::size_t capacity = 64) : capacity_(capacity) {}

  const Coalition* optimum(std::uint64_t inputs, std::uint64_t view, const std::string& solver) const;
  void keepOptimum(std::uint64_t inputs, std::uint64_t view, const std::string& solver, Coalition coalition);
  // Dist (eq. 2's inputs) of every pursuer of `in` (ascending id) to every evader (in order), row-major.
  std::shared_ptr<const std::vector<double>> distances(const EpochInputs& in, std::uint64_t inputs);

  // The verdict on an advert (the very object, shared by its readers in process) against the inputs of
  // digest `inputs`, when one of them judged it already; null otherwise. keepVerdict holds the advert
  // until the cache forgets it, so that its address names no other advert meanwhile.
  const Status* verdict(const std::shared_ptr<const protocol::SkillAdvertMsg>& advert,
                        std::uint64_t inputs) const;
  void keepVerdict(std::shared_ptr<const protocol::SkillAdvertMsg> advert, std::uint64_t inputs,
                   Status verdict);

  std::size_t solvesSaved() const { return hits_; }  // optima found here instead of solved again

 private:
  using Key = std::tuple<std::uint64_t, std::uint64_t, std::string>;
  std::size_t capacity_;
  std::map<Key, Coalition> optima_;
  std::deque<Key> optima_order_;
  std::map<std::uint64_t, std::shared_ptr<const std::vector<double>>> distances_;
  std::deque<std::uint64_t> distances_order_;
  struct Verdict {
    std::shared_ptr<const protocol::SkillAdvertMsg> advert;
    std::uint64_t inputs;
    Status status;
  };
  std::unordered_map<const protocol::SkillAdvertMsg*, Verdict> verdicts_;
  std::deque<std::uint64_t> recent_inputs_;  // the inputs whose verdicts are kept, newest last
  mutable std::size_t hits_ = 0;
};

// The Dist table of `in` (EpochCache::distances' layout), computed.
std::vector<double> distanceTable(const EpochInputs& in);
// A digest of everything in `in`: epoch, grid, weights, pursuers' cells, evaders' cells and Ψ.
std::uint64_t inputsDigest(const EpochInputs& in);

}  // namespace pursuit::coordinator
