// The IDL's CDR (view/cdr.hpp): every type back from its bytes as it was, the layout of one sample byte by
// byte, and the bytes that are refused (short, a bad header, a count past the IDL's bound, bytes left over).
#include "pursuit/view/cdr.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "cdr_samples.hpp"

namespace pursuit::view {
namespace {

using namespace protocol;  // NOLINT(google-build-using-namespace)
using testing::hex;

TEST(Cdr, EveryTypeComesBackAsItWas) {
  for (const Message& sample : testing::cdrSamples()) {
    const std::string bytes = encodeCdr(sample);
    ASSERT_EQ(bytes.substr(0, 4), std::string("\0\1\0\0", 4));
    auto back = decodeCdr(topicOf(sample), bytes);
    ASSERT_TRUE(back) << topicName(topicOf(sample)) << ": " << back.error().message;
    ASSERT_EQ(back.value().index(), sample.index());
    // Every member is set and every member is encoded: equal bytes are equal members.
    EXPECT_EQ(hex(encodeCdr(back.value())), hex(bytes)) << topicName(topicOf(sample));
  }
}

TEST(Cdr, MembersAreDecodedIntoTheirPlaces) {
  const auto samples = testing::cdrSamples();
  const auto state = std::get<WorldStateMsg>(decodeCdr(Topic::kState, encodeCdr(samples[1])).value());
  EXPECT_EQ(state.episode, 7u);
  EXPECT_EQ(state.tick, 123u);
  ASSERT_EQ(state.agents.size(), 2u);
  EXPECT_EQ(state.agents[0].y, -3);
  EXPECT_EQ(state.agents[1].group, -1);
  EXPECT_EQ(state.phase, Phase::kEpisodeOver);
  EXPECT_EQ(state.refused, (std::vector<std::uint32_t>{1, 2, 3}));
  EXPECT_EQ(state.omega, 0.625);
  const auto map = std::get<GridMapMsg>(decodeCdr(Topic::kMap, encodeCdr(samples[0])).value());
  EXPECT_EQ(map.scenario, "paper");
  EXPECT_EQ(map.planner, "qlearning");
  EXPECT_EQ(map.scenario_text, "grid: 3x2\nseed: 42\n");
  const auto proposal = std::get<RoleProposalMsg>(decodeCdr(Topic::kProposal, encodeCdr(samples[6])).value());
  EXPECT_EQ(proposal.evader, -1);
  const auto status = std::get<AgentStatusMsg>(decodeCdr(Topic::kStatus, encodeCdr(samples[9])).value());
  EXPECT_EQ(status.vendor, "cyclonedds");
  EXPECT_EQ(status.stage, AgentStage::kClaiming);
}

// The layout written out by hand from the IDL: alignment counted from the header's end.
TEST(Cdr, AMoveIntentIsLaidOutAsTheIdlSays) {
  const MoveIntentMsg intent{3, 7, 123, 2, -1, 1, 0.5, -0.25, 11};
  const std::string expected = std::string("00010000")  // CDR_LE
                               + "03000000"             // agent_id
                               + "07000000"             // episode
                               + "7b000000"             // tick
                               + "02000000"             // action, 3 bytes of padding
                               + "ffffffff"             // group
                               + "01000000"             // played, 3 bytes of padding to the double at 24
                               + "000000000000e03f"     // omega 0.5
                               + "000000000000d0bf"     // reward -0.25
                               + "0b000000";            // refused
  EXPECT_EQ(hex(encodeCdr(intent)), expected);
}

TEST(Cdr, TooShortIsRefusedAtEveryLength) {
  for (const Message& sample : testing::cdrSamples()) {
    const std::string bytes = encodeCdr(sample);
    for (std::size_t n = 0; n < bytes.size(); ++n) {
      auto back = decodeCdr(topicOf(sample), std::string_view(bytes).substr(0, n));
      // A cut that leaves only trailing padding of the last member cannot happen: the last member is never
      // followed by padding, so every shorter input is refused.
      ASSERT_FALSE(back) << topicName(topicOf(sample)) << " cut at " << n;
    }
  }
  auto back = decodeCdr(Topic::kState, std::string("\0\1\0\0\7\0", 6));
  ASSERT_FALSE(back);
  EXPECT_NE(back.error().message.find("WorldState"), std::string::npos) << back.error().message;
  EXPECT_NE(back.error().message.find("too short"), std::string::npos) << back.error().message;
}

TEST(Cdr, ABadHeaderIsRefused) {
  std::string bytes = encodeCdr(testing::cdrSamples()[3]);
  bytes[1] = 0x00;  // CDR_BE
  auto back = decodeCdr(Topic::kIntent, bytes);
  ASSERT_FALSE(back);
  EXPECT_NE(back.error().message.find("header"), std::string::npos) << back.error().message;
  bytes[1] = 0x07;
  EXPECT_FALSE(decodeCdr(Topic::kIntent, bytes));
}

TEST(Cdr, ACountPastTheBoundIsRefused) {
  WorldStateMsg state;
  std::string bytes = encodeCdr(state);
  // episode, tick, task_epoch, padding, digest: the agents' count at offset 4 + 24.
  const std::uint32_t count = bounds::kAgentIds + 1;
  std::memcpy(bytes.data() + 4 + 24, &count, sizeof count);
  auto back = decodeCdr(Topic::kState, bytes);
  ASSERT_FALSE(back);
  EXPECT_NE(back.error().message.find("WorldState.agents has 4097 elements, past its bound of 4096"),
            std::string::npos)
      << back.error().message;
  AgentStatusMsg status;
  status.vendor = std::string(33, 'v');  // one past string<32>
  back = decodeCdr(Topic::kStatus, encodeCdr(status));
  ASSERT_FALSE(back);
  EXPECT_NE(back.error().message.find("AgentStatus.vendor"), std::string::npos) << back.error().message;
  status.vendor = std::string(32, 'v');
  EXPECT_TRUE(decodeCdr(Topic::kStatus, encodeCdr(status)));
}

// A big map's cells travel packed and come back plain; a packed member that breaks the rule is refused.
TEST(Cdr, ABigMapTravelsPackedAndAMalformedOneIsRefused) {
  const auto samples = testing::cdrSamples();
  const auto& big = std::get<GridMapMsg>(samples[10]);  // 257x256
  std::string bytes = encodeCdr(big);
  // width, height, then cells' count: 0 (no plain cells)
  EXPECT_EQ(hex(bytes.substr(4, 8)), "0101000100000000");
  const auto back = decodeCdr(Topic::kMap, bytes);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(std::get<GridMapMsg>(back.value()).cells, big.cells);
  // the same bytes as a 256x256 map (whose cells travel plain) and as a 257x257 one (8257 bytes packed)
  auto refused = [&](std::uint16_t w, std::uint16_t h, const std::string& part) {
    std::string b = bytes;
    std::memcpy(b.data() + 4, &w, 2);
    std::memcpy(b.data() + 6, &h, 2);
    auto got = decodeCdr(Topic::kMap, b);
    ASSERT_FALSE(got) << w << "x" << h;
    EXPECT_NE(got.error().message.find(part), std::string::npos) << got.error().message;
  };
  refused(256, 256, "travel plain in GridMap.cells");
  refused(257, 257, "GridMap.cells_packed has 8224 bytes for a 257x257 grid (8257 expected)");
  // 1023x1025: a bit set past the last cell (cells_packed is the last member)
  bytes = encodeCdr(samples[11]);
  bytes.back() = static_cast<char>(bytes.back() | 0x80);
  auto got = decodeCdr(Topic::kMap, bytes);
  ASSERT_FALSE(got);
  EXPECT_NE(got.error().message.find("bits set past the last cell"), std::string::npos)
      << got.error().message;
}

TEST(Cdr, BytesLeftOverAreRefusedButDeclaredPaddingIsNot) {
  std::string bytes = encodeCdr(testing::cdrSamples()[5]) + std::string(2, '\0');
  auto back = decodeCdr(Topic::kProposal, bytes);
  ASSERT_FALSE(back);
  EXPECT_NE(back.error().message.find("2 bytes left over"), std::string::npos) << back.error().message;
  bytes[3] = 0x02;  // the header's options: 2 bytes of padding at the end (as Cyclone DDS writes)
  EXPECT_TRUE(decodeCdr(Topic::kProposal, bytes));
}

TEST(Cdr, AStringWithoutItsNulIsRefused) {
  AgentStatusMsg status;
  status.vendor = "abc";
  std::string bytes = encodeCdr(status);
  // agent_id, role + padding, episode, tick, epoch, committed + padding: the vendor's length at 4 + 24.
  ASSERT_EQ(bytes[4 + 24], 4);
  bytes[4 + 28 + 3] = 'd';
  auto back = decodeCdr(Topic::kStatus, bytes);
  ASSERT_FALSE(back);
  EXPECT_NE(back.error().message.find("NUL"), std::string::npos) << back.error().message;
}

}  // namespace
}  // namespace pursuit::view
