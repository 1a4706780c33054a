// What a sample must be to be read at all (dds::wellFormed): the IDL's bounds, known enum values, finite
// numbers in range. Each rule is broken once, and well-formed samples of every type pass.
#include "pursuit/dds/validate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pursuit/dds/bus.hpp"
#include "pursuit/dds/memory_bus.hpp"

namespace proto = pursuit::protocol;
namespace d = pursuit::dds;

namespace {

proto::GridMapMsg goodMap() {
  proto::GridMapMsg m;
  m.width = 3;
  m.height = 2;
  m.cells = {0, 1, 0, 0, 0, 1};
  m.scenario = "small";
  m.coalition = "yamam";
  m.planner = "qlearning";
  return m;
}

proto::WorldStateMsg goodState() {
  proto::WorldStateMsg m;
  m.agents = {{0, 0, 1, 1, 100}, {100, 1, 2, 1, -1}};
  m.captured = {100};
  return m;
}

// The refusal names the field.
void expectRefused(const proto::Message& m, const std::string& field) {
  const pursuit::Status valid = d::wellFormed(m);
  ASSERT_FALSE(valid.ok()) << "expected a refusal naming " << field;
  EXPECT_NE(valid.error().message.find(field), std::string::npos) << valid.error().message;
}

}  // namespace

TEST(WellFormed, WellFormedSamplesOfEveryTypePass) {
  proto::SkillAdvertMsg advert;
  advert.omega = 0.5;
  advert.distances = {{100, 3.0}};
  advert.tying = {{100, {0, 1}, 0.3}};
  proto::AgentStatusMsg status;
  status.stage = proto::AgentStage::kWaitingForWorld;
  status.committed = 1;
  for (const proto::Message& m : std::vector<proto::Message>{
           goodMap(), goodState(), proto::MoveIntentMsg{3, 1, 2, 4, 100, 1, 0.9, -0.01, 5}, advert,
           proto::RoleProposalMsg{1, 0, 3, 1, 2, 100, {0, 3}},
           proto::RoleCommitMsg{1, 0, 3, 1, 2, {0, 3}, 0.4, 9}, status})
    if (const pursuit::Status valid = d::wellFormed(m); !valid) ADD_FAILURE() << valid.error().message;
}

TEST(WellFormed, UnknownEnumValuesAreRefusedNotConverted) {
  proto::WorldStateMsg state = goodState();
  state.phase = static_cast<proto::Phase>(4);  // the first value past kRefused
  expectRefused(state, "WorldState.phase");
  state = goodState();
  state.agents[0].role = 2;
  expectRefused(state, "WorldState.agents.role");
  expectRefused(proto::MoveIntentMsg{3, 1, 2, 5, -1, 0, 0, 0, 0}, "MoveIntent.action");
  expectRefused(proto::MoveIntentMsg{3, 1, 2, 1, -1, 2, 0.5, 0, 0}, "MoveIntent.played");
  proto::AgentStatusMsg status;
  status.stage = static_cast<proto::AgentStage>(4);
  expectRefused(status, "AgentStatus.stage");
  status.stage = proto::AgentStage::kJoined;
  status.committed = 3;
  expectRefused(status, "AgentStatus.committed");
  status.committed = 0;
  status.role = 9;
  expectRefused(status, "AgentStatus.role");
}

TEST(WellFormed, SequencesOverTheirBoundAreRefusedNotCut) {
  proto::WorldStateMsg state = goodState();
  state.refused.assign(proto::bounds::kAgentIds + 1, 3);
  expectRefused(state, "WorldState.refused");
  state.refused.assign(proto::bounds::kAgentIds, 3);  // at the bound: fine
  EXPECT_TRUE(d::wellFormed(state).ok());
  proto::SkillAdvertMsg advert;
  advert.tying = {{100, std::vector<std::uint32_t>(proto::bounds::kMembers + 1, 1), 0.1}};
  expectRefused(advert, "SkillAdvert.tying.pursuers");
  advert.tying.clear();
  advert.distances.assign(proto::bounds::kDistances + 1, {100, 1.0});
  expectRefused(advert, "SkillAdvert.distances");
  expectRefused(
      proto::RoleProposalMsg{1, 0, 3, 1, 2, 100, std::vector<std::uint32_t>(proto::bounds::kMembers + 1, 1)},
      "RoleProposal.members");
  expectRefused(proto::RoleCommitMsg{1, 0, 3, 1, 2,
                                     std::vector<std::uint32_t>(proto::bounds::kAgentIds + 1, 1), 0.4, 9},
                "RoleCommit.view");
  proto::GridMapMsg map = goodMap();
  map.scenario.assign(proto::bounds::kScenarioName + 1, 'x');
  expectRefused(map, "GridMap.scenario");
}

TEST(WellFormed, NumbersMustBeFiniteAndInRange) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  expectRefused(proto::MoveIntentMsg{3, 1, 2, 1, -1, 1, 1.5, 0, 0}, "MoveIntent.omega");
  expectRefused(proto::MoveIntentMsg{3, 1, 2, 1, -1, 1, 0.5, nan, 0}, "MoveIntent.reward");
  expectRefused(proto::MoveIntentMsg{3, 1, 2, 1, -7, 1, 0.5, 0, 0}, "MoveIntent.group");
  proto::SkillAdvertMsg advert;
  advert.omega = nan;
  expectRefused(advert, "SkillAdvert.omega");
  advert.omega = 0.5;
  advert.distances = {{100, -1.0}};
  expectRefused(advert, "SkillAdvert.distances.distance");
  advert.distances = {{100, 2.0}};
  advert.tying = {{100, {1}, inf}};
  expectRefused(advert, "SkillAdvert.tying.value");
  expectRefused(proto::RoleCommitMsg{1, 0, 3, 1, 2, {3}, nan, 9}, "RoleCommit.tsd");
  expectRefused(proto::RoleProposalMsg{1, 0, 3, 1, 2, -2, {3}}, "RoleProposal.evader");
}

TEST(WellFormed, AMapMustDescribeItsGrid) {
  proto::GridMapMsg map = goodMap();
  map.cells.pop_back();
  expectRefused(map, "GridMap.cells");
  map = goodMap();
  map.cells[0] = 2;
  expectRefused(map, "GridMap.cells");
  map = goodMap();
  map.width = 0;
  map.cells.clear();
  expectRefused(map, "GridMap");
  map = goodMap();
  map.planner = "astar";
  expectRefused(map, "GridMap.planner");
  map = goodMap();
  map.coalition = "";
  expectRefused(map, "GridMap.coalition");
}

// Any grid of 1 to 1048576 cells with sides of at most 32768 (int16 positions), and nothing beyond.
TEST(WellFormed, AMapFitsTheWiresBounds) {
  auto sized = [](std::uint32_t w, std::uint32_t h) {
    proto::GridMapMsg map = goodMap();
    map.width = static_cast<std::uint16_t>(w);
    map.height = static_cast<std::uint16_t>(h);
    map.cells.assign(static_cast<std::size_t>(w) * h, 0);
    return map;
  };
  for (auto [w, h] :
       {std::pair{1u, 1u}, {256u, 256u}, {257u, 256u}, {1024u, 1024u}, {32768u, 32u}, {32u, 32768u}})
    if (const pursuit::Status valid = d::wellFormed(sized(w, h)); !valid)
      ADD_FAILURE() << w << "x" << h << ": " << valid.error().message;
  expectRefused(sized(1024, 1025), "GridMap is 1024x1025: 1049600 cells, over the bound of 1048576");
  expectRefused(sized(32769, 1), "GridMap is 32769x1: a side over 32768");
  expectRefused(sized(1, 32769), "GridMap is 1x32769: a side over 32768");
  expectRefused(sized(0, 1), "GridMap is 0x1");
}

// A map whose cells broke the wire rule at the edge that read it is refused with the edge's reason.
TEST(WellFormed, AMapWhoseWireCellsWereMalformedIsRefusedWithTheReason) {
  proto::GridMapMsg map = goodMap();
  map.cells_fault = "GridMap.cells_packed has 3 bytes for a 3x2 grid";
  expectRefused(map, "GridMap.cells_packed has 3 bytes for a 3x2 grid");
}

// The writers refuse what the readers would: nothing is cut to fit on the way out either.
TEST(WellFormed, APublishThatBreaksTheContractFails) {
  d::MemoryBusHub hub;
  auto writer = hub.connect({});
  auto reader = hub.connect(d::TopicSet{}.add(proto::Topic::kState));
  proto::WorldStateMsg bad = goodState();
  bad.captured.assign(proto::bounds::kAgentIds + 1, 100);
  const pursuit::Status refused = writer->publish(bad);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("WorldState.captured"), std::string::npos)
      << refused.error().message;
  EXPECT_NE(refused.error().message.find("pursuit/world/state"), std::string::npos)
      << refused.error().message;
  EXPECT_TRUE(writer->publish(goodState()).ok());
  auto got = reader->receive({});
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(std::get<proto::WorldStateMsg>(*got->message).captured.size(), 1u);
  EXPECT_FALSE(reader->receive({}).has_value());
  // Each endpoint writes under a sender of its own, never the unknown (all-zero) one.
  EXPECT_TRUE(got->sender.known());
  auto other = hub.connect({});
  EXPECT_TRUE(other->publish(goodState()).ok());
  auto second = reader->receive({});
  ASSERT_TRUE(second.has_value());
  EXPECT_NE(second->sender, got->sender);
  EXPECT_EQ(got->sender.text().size(), 12u * 3 - 1);  // "xx.xx.….xx"
}
