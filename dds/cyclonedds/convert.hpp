// Internal to the Cyclone DDS backend: the generated C wire types to and from the bus messages. A Wire<T>
// owns the storage its C struct points into, so it must outlive the dds_write() of `sample`.
#pragma once

#include <string>
#include <vector>

#include "pursuit.h"
#include "pursuit/protocol/messages.hpp"

namespace pursuit::dds::cyclonedds {
using namespace protocol;  // NOLINT(google-build-using-namespace): the messages this backend converts

struct GridMapWire {
  pursuit_GridMap sample{};
  std::vector<std::uint8_t> cells, cells_packed, scenario_text;
};
struct WorldStateWire {
  pursuit_WorldState sample{};
  std::vector<pursuit_AgentPose> agents;
  std::vector<std::uint32_t> captured, refused;
};
struct MoveIntentWire {
  pursuit_MoveIntent sample{};
};
struct SkillAdvertWire {
  pursuit_SkillAdvert sample{};
  std::vector<pursuit_EvaderDistance> distances;
  std::vector<pursuit_TyingEntry> tying;
  std::vector<std::vector<std::uint32_t>> members;
  std::vector<std::uint32_t> vote_view;
};
struct RoleProposalWire {
  pursuit_RoleProposal sample{};
  std::vector<std::uint32_t> members;
};
struct RoleCommitWire {
  pursuit_RoleCommit sample{};
  std::vector<std::uint32_t> view;
};
struct AgentStatusWire {
  pursuit_AgentStatus sample{};
  std::vector<std::uint32_t> heard;
};

void toWire(const GridMapMsg& m, GridMapWire& w);
void toWire(const WorldStateMsg& m, WorldStateWire& w);
void toWire(const MoveIntentMsg& m, MoveIntentWire& w);
void toWire(const SkillAdvertMsg& m, SkillAdvertWire& w);
void toWire(const RoleProposalMsg& m, RoleProposalWire& w);
void toWire(const RoleCommitMsg& m, RoleCommitWire& w);
void toWire(const AgentStatusMsg& m, AgentStatusWire& w);

Message fromWire(const pursuit_GridMap& w);
Message fromWire(const pursuit_WorldState& w);
Message fromWire(const pursuit_MoveIntent& w);
Message fromWire(const pursuit_SkillAdvert& w);
Message fromWire(const pursuit_RoleProposal& w);
Message fromWire(const pursuit_RoleCommit& w);
Message fromWire(const pursuit_AgentStatus& w);

}  // namespace pursuit::dds::cyclonedds
