// Internal to the Fast DDS backend: the generated wire types to and from the bus messages.
#pragma once

#include "pursuit/protocol/messages.hpp"
#include "pursuitPubSubTypes.h"

namespace pursuit::dds::fastdds {
using namespace protocol;  // NOLINT(google-build-using-namespace): the messages this backend converts

::pursuit::GridMap toWire(const GridMapMsg& m);
::pursuit::WorldState toWire(const WorldStateMsg& m);
::pursuit::MoveIntent toWire(const MoveIntentMsg& m);
::pursuit::SkillAdvert toWire(const SkillAdvertMsg& m);
::pursuit::RoleProposal toWire(const RoleProposalMsg& m);
::pursuit::RoleCommit toWire(const RoleCommitMsg& m);
::pursuit::AgentStatus toWire(const AgentStatusMsg& m);

GridMapMsg fromWire(const ::pursuit::GridMap& w);
WorldStateMsg fromWire(const ::pursuit::WorldState& w);
MoveIntentMsg fromWire(const ::pursuit::MoveIntent& w);
SkillAdvertMsg fromWire(const ::pursuit::SkillAdvert& w);
RoleProposalMsg fromWire(const ::pursuit::RoleProposal& w);
RoleCommitMsg fromWire(const ::pursuit::RoleCommit& w);
AgentStatusMsg fromWire(const ::pursuit::AgentStatus& w);

}  // namespace pursuit::dds::fastdds
