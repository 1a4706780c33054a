// The trace schema: a tick written and read back is the same tick, the bytes are those `pursuit report`
// and earlier runs' traces know, and a malformed line is an error naming what is wrong.
#include "pursuit/runtime/trace.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace r = pursuit::runtime;

namespace {
r::TraceTick sample() {
  r::TraceTick t;
  t.episode = 2;
  t.tick = 17;
  t.task_epoch = 5;
  t.omega = 0.5;
  t.reward = -1.0 / 3.0;
  t.evader_utility = 0.75;
  t.agents = {{1, 0, 3, 4, 7}, {7, 1, 10, 0, -1}};
  return t;
}

std::string lineOf(const r::TraceTick& t) {
  std::ostringstream out;
  r::writeTraceLine(out, t);
  return out.str();
}
}  // namespace

TEST(Trace, ALineIsTheKnownBytes) {
  EXPECT_EQ(lineOf(sample()),
            "{\"episode\":2,\"tick\":17,\"task_epoch\":5,\"omega\":0.5,\"reward\":-0.333333,"
            "\"evader_utility\":0.75,\"agents\":[[1,0,3,4,7],[7,1,10,0,-1]]}\n");
  r::TraceTick empty;
  EXPECT_EQ(lineOf(empty),
            "{\"episode\":0,\"tick\":0,\"task_epoch\":0,\"omega\":0,\"reward\":0,\"evader_utility\":0,"
            "\"agents\":[]}\n");
}

TEST(Trace, TheStreamsFormattingDoesNotChangeTheLine) {
  std::ostringstream out;
  out << std::fixed;
  out.precision(2);
  r::writeTraceLine(out, sample());
  EXPECT_EQ(out.str(), lineOf(sample()));
}

TEST(Trace, ATickWrittenAndReadBackIsTheSame) {
  r::TraceTick t = sample();
  t.reward = -0.25;  // exact in six digits
  auto back = r::parseTraceLine(lineOf(t));
  ASSERT_TRUE(back.ok()) << back.error().message;
  const r::TraceTick& b = back.value();
  EXPECT_EQ(b.episode, t.episode);
  EXPECT_EQ(b.tick, t.tick);
  EXPECT_EQ(b.task_epoch, t.task_epoch);
  EXPECT_EQ(b.omega, t.omega);
  EXPECT_EQ(b.reward, t.reward);
  EXPECT_EQ(b.evader_utility, t.evader_utility);
  ASSERT_EQ(b.agents.size(), t.agents.size());
  for (std::size_t k = 0; k < t.agents.size(); ++k) {
    EXPECT_EQ(b.agents[k].id, t.agents[k].id);
    EXPECT_EQ(b.agents[k].role, t.agents[k].role);
    EXPECT_EQ(b.agents[k].x, t.agents[k].x);
    EXPECT_EQ(b.agents[k].y, t.agents[k].y);
    EXPECT_EQ(b.agents[k].group, t.agents[k].group);
  }
  EXPECT_EQ(lineOf(b), lineOf(t));
}

TEST(Trace, OnlyTheAgentsOfTheEpisodeAskedForAreRead) {
  const std::string line = "{\"episode\":3,\"tick\":1,\"omega\":0.5,\"agents\":\"not a list\"}";
  auto other = r::parseTraceLine(line, 2u);  // another episode: its agents are not read
  ASSERT_TRUE(other.ok()) << other.error().message;
  EXPECT_TRUE(other.value().agents.empty());
  EXPECT_EQ(other.value().reward, 0.0);  // absent: 0
  EXPECT_EQ(other.value().task_epoch, 0u);
  EXPECT_FALSE(r::parseTraceLine(line, 3u).ok());
  EXPECT_FALSE(r::parseTraceLine(line).ok());
}

TEST(Trace, AMalformedLineIsAnErrorThatSaysWhat) {
  auto not_json = r::parseTraceLine("{\"episode\":1,");
  ASSERT_FALSE(not_json.ok());
  EXPECT_NE(not_json.error().message.find("parse error"), std::string::npos) << not_json.error().message;
  auto no_omega = r::parseTraceLine("{\"episode\":1,\"tick\":2,\"agents\":[]}");
  ASSERT_FALSE(no_omega.ok());
  EXPECT_NE(no_omega.error().message.find("'omega'"), std::string::npos) << no_omega.error().message;
  auto short_agent = r::parseTraceLine("{\"episode\":1,\"tick\":2,\"omega\":0,\"agents\":[[1,0,3]]}");
  EXPECT_FALSE(short_agent.ok());
  auto bad_reward =
      r::parseTraceLine("{\"episode\":1,\"tick\":2,\"omega\":0,\"reward\":\"x\",\"agents\":[]}");
  EXPECT_FALSE(bad_reward.ok());
}
