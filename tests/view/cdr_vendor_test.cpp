// Our CDR (view/cdr.hpp) against the type support of the vendor this tree is built with, for the same
// sample: the bytes Fast DDS's generated PubSubType serializes, or the stream Cyclone DDS's idlc-generated
// ops write (Cyclone's serdata puts the 4-byte header and its padding around that stream). The vendor's
// wire types come from the backend's own converters (dds/<vendor>/convert.cpp), compiled into this test.
#include <gtest/gtest.h>

#include "cdr_samples.hpp"
#include "convert.hpp"
#include "pursuit/view/cdr.hpp"

#if defined(PURSUIT_CDR_VENDOR_FASTDDS)
#include <fastdds/rtps/common/SerializedPayload.h>
#else
#include <dds/ddsi/ddsi_cdrstream.h>
#endif

namespace pursuit::view {
namespace {

using namespace protocol;  // NOLINT(google-build-using-namespace)
using testing::hex;

#if defined(PURSUIT_CDR_VENDOR_FASTDDS)
constexpr bool kWholeSample = true;  // the payload has the header

template <typename PubSubType, typename M>
std::string vendorBytes(const M& m) {
  auto wire = dds::fastdds::toWire(m);
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&wire)());
  EXPECT_TRUE(type.serialize(&wire, &payload));
  return std::string(reinterpret_cast<const char*>(payload.data), payload.length);
}

std::string vendorBytes(const Message& message) {
  return std::visit(
      [](const auto& m) -> std::string {
        using M = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<M, GridMapMsg>) return vendorBytes<::pursuit::GridMapPubSubType>(m);
        if constexpr (std::is_same_v<M, WorldStateMsg>)
          return vendorBytes<::pursuit::WorldStatePubSubType>(m);
        if constexpr (std::is_same_v<M, MoveIntentMsg>)
          return vendorBytes<::pursuit::MoveIntentPubSubType>(m);
        if constexpr (std::is_same_v<M, SkillAdvertMsg>)
          return vendorBytes<::pursuit::SkillAdvertPubSubType>(m);
        if constexpr (std::is_same_v<M, RoleProposalMsg>)
          return vendorBytes<::pursuit::RoleProposalPubSubType>(m);
        if constexpr (std::is_same_v<M, RoleCommitMsg>)
          return vendorBytes<::pursuit::RoleCommitPubSubType>(m);
        if constexpr (std::is_same_v<M, AgentStatusMsg>)
          return vendorBytes<::pursuit::AgentStatusPubSubType>(m);
      },
      message);
}
#else
constexpr bool kWholeSample = false;  // the stream after the header

template <typename WireOf>
std::string streamOf(const WireOf& wire, const dds_topic_descriptor_t& descriptor) {
  dds_ostream_t os;
  dds_ostream_init(&os, 0, 1);  // XCDR1 (CDR_ENC_VERSION_1), what Cyclone writes for @final types
  dds_stream_write(&os, reinterpret_cast<const char*>(&wire.sample), descriptor.m_ops);
  std::string out(reinterpret_cast<const char*>(os.m_buffer), os.m_index);
  dds_ostream_fini(&os);
  return out;
}

template <typename Wire, typename M>
std::string streamOf(const M& m, const dds_topic_descriptor_t& descriptor) {
  Wire wire;
  dds::cyclonedds::toWire(m, wire);
  return streamOf(wire, descriptor);
}

std::string vendorBytes(const Message& message) {
  namespace c = dds::cyclonedds;
  return std::visit(
      [](const auto& m) -> std::string {
        using M = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<M, GridMapMsg>) return streamOf<c::GridMapWire>(m, pursuit_GridMap_desc);
        if constexpr (std::is_same_v<M, WorldStateMsg>)
          return streamOf<c::WorldStateWire>(m, pursuit_WorldState_desc);
        if constexpr (std::is_same_v<M, MoveIntentMsg>)
          return streamOf<c::MoveIntentWire>(m, pursuit_MoveIntent_desc);
        if constexpr (std::is_same_v<M, SkillAdvertMsg>)
          return streamOf<c::SkillAdvertWire>(m, pursuit_SkillAdvert_desc);
        if constexpr (std::is_same_v<M, RoleProposalMsg>)
          return streamOf<c::RoleProposalWire>(m, pursuit_RoleProposal_desc);
        if constexpr (std::is_same_v<M, RoleCommitMsg>)
          return streamOf<c::RoleCommitWire>(m, pursuit_RoleCommit_desc);
        if constexpr (std::is_same_v<M, AgentStatusMsg>)
          return streamOf<c::AgentStatusWire>(m, pursuit_AgentStatus_desc);
      },
      message);
}
#endif

TEST(CdrVendor, OurBytesAreTheVendorsBytes) {
  for (const Message& sample : testing::cdrSamples()) {
    const std::string ours = encodeCdr(sample);
    const std::string theirs = vendorBytes(sample);
    EXPECT_EQ(hex(kWholeSample ? ours : ours.substr(4)), hex(theirs)) << topicName(topicOf(sample));
    // And what the vendor wrote (with our header where the vendor's stream has none) decodes.
    auto back = decodeCdr(topicOf(sample), kWholeSample ? theirs : ours.substr(0, 4) + theirs);
    EXPECT_TRUE(back) << (back ? "" : back.error().message);
  }
}

}  // namespace
}  // namespace pursuit::view
