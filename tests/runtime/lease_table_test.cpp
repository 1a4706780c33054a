// LeaseTable (liveness.hpp), the one model of "who is live" the agents keep: a renewal or a grant holds a
// lease until expire() finds the peer silent for longer than the lease, or drop() ends it; a grant never
// moves a peer's last sign of life back; live() answers as of the last expire().
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <vector>

#include "pursuit/runtime/liveness.hpp"

namespace r = pursuit::runtime;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

TEST(LeaseTable, ARenewedPeerIsLiveUntilSilentForLongerThanTheLease) {
  const Clock::time_point t0{10s};
  r::LeaseTable<std::uint32_t> leases(1000ms);
  EXPECT_FALSE(leases.live(1));
  leases.renew(1, t0);
  leases.renew(2, t0 + 500ms);
  EXPECT_TRUE(leases.expire(t0 + 1000ms).empty()) << "silent for exactly the lease: still live";
  EXPECT_EQ(leases.expire(t0 + 1001ms), std::vector<std::uint32_t>{1});
  EXPECT_FALSE(leases.live(1));
  EXPECT_TRUE(leases.live(2));
  EXPECT_TRUE(leases.expire(t0 + 1001ms).empty()) << "an expired lease is reported once";
}

TEST(LeaseTable, LiveAnswersAsOfTheLastExpiry) {
  const Clock::time_point t0{10s};
  r::LeaseTable<std::uint32_t> leases(1000ms);
  leases.renew(3, t0);
  EXPECT_TRUE(leases.live(3)) << "overdue at no expire() yet";
  EXPECT_EQ(leases.liveKeys().size(), 1u);
}

TEST(LeaseTable, AGrantNeverMovesTheLastSignOfLifeBack) {
  const Clock::time_point t0{10s};
  r::LeaseTable<std::uint32_t> leases(1000ms);
  leases.renew(4, t0 + 800ms);
  leases.grant(4, t0);  // earlier than its last message: the lease still runs from t0 + 800 ms
  leases.grant(5, t0);  // never heard: a lease from t0
  EXPECT_EQ(leases.expire(t0 + 1500ms), std::vector<std::uint32_t>{5});
  EXPECT_TRUE(leases.live(4));
}

TEST(LeaseTable, DropEndsALeaseAndForgetAPeer) {
  const Clock::time_point t0{10s};
  r::LeaseTable<std::uint64_t> leases(1000ms);
  leases.renew(6, t0);
  leases.renew(7, t0);
  leases.drop(6);
  leases.forget(7);
  EXPECT_FALSE(leases.live(6));
  EXPECT_FALSE(leases.live(7));
  EXPECT_TRUE(leases.expire(t0 + 5s).empty()) << "neither holds a lease to expire";
  leases.grant(6, t0 + 5s);
  EXPECT_TRUE(leases.live(6));
}

}  // namespace
