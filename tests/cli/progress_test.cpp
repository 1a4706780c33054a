// The progress of a run (cli::Progress): redrawn in place on a terminal, a plain line per interval
// elsewhere, nothing when quiet; the rate and the time left.
#include "pursuit/cli/progress.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

namespace cli = pursuit::cli;
using namespace std::chrono_literals;

namespace {

// Plays `episodes` episodes of 100 ticks, one tick every millisecond of the fake clock.
std::string play(cli::Progress::Options options, std::uint32_t episodes = 30) {
  std::ostringstream out;
  const cli::Progress::Clock::time_point t0{};
  cli::Progress progress("sim yamam", episodes, out, options, t0);
  auto now = t0;
  std::uint64_t ticks = 0;
  for (std::uint32_t e = 1; e <= episodes; ++e)
    for (std::uint32_t t = 1; t <= 100; ++t) {
      now += 1ms;
      ++ticks;
      progress.update(e, t == 100 ? e : e - 1, t, ticks, now);
    }
  progress.finish(episodes, ticks, now);
  return out.str();
}

}  // namespace

TEST(Progress, LineSaysEpisodeRateAndTimeLeft) {
  EXPECT_EQ(cli::Progress::line("world", 12, 40, 11, 310, 2400.4, 65.0),
            "world: episode 12/40, tick 310, 11 done, 2400 ticks/s, 1:05 left");
  EXPECT_EQ(cli::Progress::line("world", 1, 40, 0, 3, std::nullopt, std::nullopt),
            "world: episode 1/40, tick 3, 0 done");
  EXPECT_EQ(cli::Progress::line("world", 0, 40, 0, 0, std::nullopt, std::nullopt),
            "world: waiting for the agents, 0/40 episodes");
}

TEST(Progress, OnATerminalOneLineIsRedrawnInPlace) {
  const std::string out = play({false, true, 10000ms});     // 3 s of play
  EXPECT_GE(std::count(out.begin(), out.end(), '\r'), 10);  // every 200 ms
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1);   // the final line ends it
  EXPECT_NE(out.find("ticks/s"), std::string::npos);
  EXPECT_NE(out.find(" left"), std::string::npos);
  EXPECT_NE(out.find("\rsim yamam: 30/30 episodes, 3000 ticks in 3.0 s"), std::string::npos) << out;
  EXPECT_EQ(out.back(), '\n');
}

TEST(Progress, OffATerminalPlainLinesPerInterval) {
  const std::string out = play({false, false, 1000ms});  // a line a second over 3 s, and the last
  EXPECT_EQ(std::count(out.begin(), out.end(), '\r'), 0);
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 3 + 1) << out;
  EXPECT_NE(out.find("sim yamam: episode 10/30, tick 100, 10 done, 1000 ticks/s, 0:02 left\n"),
            std::string::npos)
      << out;
}

TEST(Progress, QuietSaysNothing) { EXPECT_EQ(play({true, true, 1ms}), ""); }
