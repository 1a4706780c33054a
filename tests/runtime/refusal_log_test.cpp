// Refusals are counted by reason and logged a line a second at most per sender and reason, each line
// with how many were refused since the last one: a flood costs lines by the second, not by the sample.
#include "pursuit/runtime/refusal_log.hpp"

#include <gtest/gtest.h>

#include <chrono>

namespace d = pursuit::dds;
using pursuit::runtime::RefusalLog;
using std::chrono::milliseconds;

namespace {
d::Sender sender(std::uint8_t b) {
  d::Sender s;
  s.prefix[11] = b;
  return s;
}
}  // namespace

TEST(RefusalLog, AFloodFromOneSenderIsOneLineASecond) {
  RefusalLog log("agent 3");
  const d::Clock::time_point t0{std::chrono::seconds(100)};
  for (int k = 0; k < 100000; ++k)
    log.refuse(sender(1), "a forged state", "tick " + std::to_string(k), t0 + milliseconds(k / 50));
  // 100,000 refusals over 2 s: the first logged at once, the next one at 1000 ms.
  EXPECT_EQ(log.total(), 100000u);
  EXPECT_EQ(log.byReason().at("a forged state"), 100000u);
  EXPECT_EQ(log.linesWritten(), 2u);
  log.flush();  // the ones since the second line
  EXPECT_EQ(log.linesWritten(), 3u);
  log.flush();  // nothing left to say
  EXPECT_EQ(log.linesWritten(), 3u);
}

TEST(RefusalLog, SendersAndReasonsAreLimitedApart) {
  RefusalLog log("world");
  const d::Clock::time_point t0{std::chrono::seconds(5)};
  for (int k = 0; k < 10; ++k) {
    log.refuse(sender(1), "reason a", "", t0);
    log.refuse(sender(2), "reason a", "", t0);
    log.refuse(sender(1), "reason b", "", t0);
  }
  EXPECT_EQ(log.linesWritten(), 3u);  // one per (sender, reason)
  EXPECT_EQ(log.byReason().at("reason a"), 20u);
  EXPECT_EQ(log.byReason().at("reason b"), 10u);
  log.refuse(sender(1), "reason a", "", t0 + milliseconds(999));
  EXPECT_EQ(log.linesWritten(), 3u);
  log.refuse(sender(1), "reason a", "", t0 + milliseconds(1000));
  EXPECT_EQ(log.linesWritten(), 4u);
  EXPECT_EQ(log.total(), 32u);
}

TEST(RefusalLog, ManyStrangersShareOneEntryPastTheBound) {
  RefusalLog log("agent 1");
  const d::Clock::time_point t0{std::chrono::seconds(1)};
  for (std::uint32_t k = 0; k < 10000; ++k) {
    d::Sender s;
    for (int b = 0; b < 4; ++b) s.prefix[8 + b] = static_cast<std::uint8_t>(k >> (8 * b));
    log.refuse(s, "a forged state", "", t0);
  }
  EXPECT_EQ(log.total(), 10000u);
  EXPECT_LE(log.linesWritten(), 4097u);  // 4096 senders apart, then one line for all the others
}
