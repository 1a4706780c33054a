// The peers' liveness (DESIGN §5): the defaults, one place for every option struct and the command line, and
// the one model of "who is live" (LeaseTable) that the agents' trackers keep. Not thread-safe.
#pragma once

#include <algorithm>
#include <chrono>
#include <map>
#include <set>
#include <vector>

namespace pursuit::runtime {

inline constexpr std::chrono::milliseconds kDefaultHeartbeat{100};  // AgentStatus period
inline constexpr std::chrono::milliseconds kDefaultLease{1000};     // a peer silent for longer is lost

// Leases of peers named by `Key` (an agent id, a claimer's nonce): each one's last sign of life and whether
// it holds a lease. A lease is held from a renewal or a grant until expire() finds it silent for longer than
// the lease, or drop() ends it; live() answers as of the last expire(), so that every reader between two
// expiries sees the same set.
template <typename Key, typename Clock = std::chrono::steady_clock>
class LeaseTable {
 public:
  explicit LeaseTable(std::chrono::milliseconds lease) : lease_(lease) {}

  void renew(const Key& k, typename Clock::time_point now) {  // a message of `k`: it is alive now
    last_[k] = now;
    live_.insert(k);
  }
  // A lease from `now` without a message (never earlier than its last sign of life).
  void grant(const Key& k, typename Clock::time_point now) {
    auto& last = last_[k];
    last = std::max(last, now);
    live_.insert(k);
  }
  void drop(const Key& k) { live_.erase(k); }  // lost for another reason than silence
  void forget(const Key& k) {                  // no longer a peer of this table
    live_.erase(k);
    last_.erase(k);
  }
  // Ends the leases of the peers silent for longer than the lease at `now`; returns them, ascending.
  std::vector<Key> expire(typename Clock::time_point now) {
    std::vector<Key> out;
    for (auto it = live_.begin(); it != live_.end();) {
      if (now - last_[*it] <= lease_) {
        ++it;
        continue;
      }
      out.push_back(*it);
      it = live_.erase(it);
    }
    return out;
  }
  bool live(const Key& k) const { return live_.count(k) > 0; }
  const std::set<Key>& liveKeys() const { return live_; }  // ascending

 private:
  std::chrono::milliseconds lease_;
  std::map<Key, typename Clock::time_point> last_;  // each peer's last sign of life
  std::set<Key> live_;                              // the peers that hold a lease
};

}  // namespace pursuit::runtime
