// libFuzzer target: a sample from the wire. The first byte picks the topic type (Topic order, modulo 7),
// the rest is its serialized CDR payload (encapsulation header first), decoded as a Fast DDS reader does
// (the CheckedType<<Type>PubSubType> that dds/fastdds registers), converted with fromWire, then judged by
// the message validation. Whatever the bytes: no crash, no sanitizer finding, and the conversion back to
// the wire is stable (converting a decoded sample to the wire and back loses nothing the second time).
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "checked_type.hpp"  // dds/fastdds: the type support the readers register
#include "convert.hpp"       // dds/fastdds: the generated types and fromWire/toWire
#include "pursuit/protocol/messages.hpp"

// The vendor-independent validation of another branch (dds/include/pursuit/dds/validate.hpp): used as soon
// as it is there; until then, the checks the readers in runtime/ make today.
#if __has_include("pursuit/dds/validate.hpp")
#include "pursuit/dds/validate.hpp"
#define PURSUIT_FUZZ_REFUSAL_OF 1
#endif

namespace {

namespace proto = pursuit::protocol;
namespace d = pursuit::dds;
using eprosima::fastrtps::rtps::SerializedPayload_t;

std::optional<std::string> refusal(const proto::Message& m) {
#ifdef PURSUIT_FUZZ_REFUSAL_OF
  const pursuit::Status valid = d::wellFormed(m);
  return valid ? std::nullopt : std::optional<std::string>(valid.error().message);
#else
  if (const auto* s = std::get_if<proto::WorldStateMsg>(&m); s && !proto::knownPhase(s->phase))
    return "unknown phase";
  if (const auto* s = std::get_if<proto::AgentStatusMsg>(&m);
      s && !proto::knownStage(static_cast<std::uint8_t>(s->stage)))
    return "unknown stage";
  return std::nullopt;
#endif
}

template <typename PubSub, typename Wire>
std::vector<std::uint8_t> serialize(Wire& w) {
  PubSub type;
  SerializedPayload_t payload(type.getSerializedSizeProvider(&w)());
  const bool written = type.serialize(&w, &payload);
  assert(written && "a sample made by toWire must serialize");
  (void)written;
  return {payload.data, payload.data + payload.length};
}

template <typename PubSub, typename Wire>
bool deserialize(const std::uint8_t* data, std::size_t size, Wire& w) {
  d::fastdds::CheckedType<PubSub> type;
  SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  return type.deserialize(&payload, &w);
}

template <typename PubSub, typename Wire>
void decode(const std::uint8_t* data, std::size_t size) {
  Wire wire;
  if (!deserialize<PubSub>(data, size, wire)) return;  // what the reader drops: not a sample
  const auto message = d::fastdds::fromWire(wire);
  (void)refusal(proto::Message(message));
  // Back to the wire (toWire cuts what is over a bound), and once more: the second trip changes nothing.
  auto once = d::fastdds::toWire(message);
  const std::vector<std::uint8_t> first = serialize<PubSub>(once);
  Wire again;
  const bool decoded = deserialize<PubSub>(first.data(), first.size(), again);
  assert(decoded && "what toWire wrote must decode");
  (void)decoded;
  auto twice = d::fastdds::toWire(d::fastdds::fromWire(again));
  assert(serialize<PubSub>(twice) == first && "wire -> message -> wire is not stable");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const auto topic = static_cast<proto::Topic>(data[0] % proto::kTopicCount);
  ++data;
  --size;
  switch (topic) {
    case proto::Topic::kMap:
      decode<pursuit::GridMapPubSubType, pursuit::GridMap>(data, size);
      break;
    case proto::Topic::kState:
      decode<pursuit::WorldStatePubSubType, pursuit::WorldState>(data, size);
      break;
    case proto::Topic::kIntent:
      decode<pursuit::MoveIntentPubSubType, pursuit::MoveIntent>(data, size);
      break;
    case proto::Topic::kAdvert:
      decode<pursuit::SkillAdvertPubSubType, pursuit::SkillAdvert>(data, size);
      break;
    case proto::Topic::kProposal:
      decode<pursuit::RoleProposalPubSubType, pursuit::RoleProposal>(data, size);
      break;
    case proto::Topic::kCommit:
      decode<pursuit::RoleCommitPubSubType, pursuit::RoleCommit>(data, size);
      break;
    case proto::Topic::kStatus:
      decode<pursuit::AgentStatusPubSubType, pursuit::AgentStatus>(data, size);
      break;
  }
  return 0;
}
