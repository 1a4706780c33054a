// The fixed list of channels (channels.hpp).
#include "pursuit/view/channels.hpp"

#include <chrono>

#include "viz_schemas.hpp"

namespace pursuit::view {

namespace {

// The IDL type of each topic, in protocol::Topic order.
constexpr std::string_view kTypeNames[protocol::kTopicCount] = {
    "pursuit::GridMap",      "pursuit::WorldState", "pursuit::MoveIntent", "pursuit::SkillAdvert",
    "pursuit::RoleProposal", "pursuit::RoleCommit", "pursuit::AgentStatus"};

std::vector<Channel> makeChannels() {
  std::vector<Channel> list;
  for (int t = 0; t < protocol::kTopicCount; ++t)
    list.push_back({static_cast<std::uint16_t>(list.size() + 1),
                    std::string(protocol::topicName(static_cast<protocol::Topic>(t))), "cdr",
                    std::string(kTypeNames[t]), "omgidl", std::string(idlText())});
  for (int d = 0; d < kDerivedCount; ++d) {
    const auto derived = static_cast<Derived>(d);
    list.push_back({static_cast<std::uint16_t>(list.size() + 1), std::string(topicOf(derived)), "json",
                    std::string(schemaNameOf(derived)), "jsonschema", std::string(jsonSchemaOf(derived))});
  }
  return list;
}

}  // namespace

const std::vector<Channel>& channels() {
  static const std::vector<Channel> list = makeChannels();
  return list;
}

std::uint16_t channelOf(protocol::Topic topic) { return static_cast<std::uint16_t>(topic) + 1; }
std::uint16_t channelOf(Derived derived) {
  return static_cast<std::uint16_t>(protocol::kTopicCount + static_cast<int>(derived) + 1);
}

const Channel* findChannel(std::uint16_t id) {
  const auto& list = channels();
  return id >= 1 && id <= list.size() ? &list[id - 1] : nullptr;
}

const Channel* findChannel(std::string_view topic) {
  for (const Channel& c : channels())
    if (c.topic == topic) return &c;
  return nullptr;
}

std::optional<protocol::Topic> topicOfChannel(std::uint16_t id) {
  if (id < 1 || id > protocol::kTopicCount) return std::nullopt;
  return static_cast<protocol::Topic>(id - 1);
}

std::uint64_t nowNs() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::system_clock::now().time_since_epoch())
                                        .count());
}

}  // namespace pursuit::view
