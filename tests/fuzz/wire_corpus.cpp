// Writes the seed corpus of fuzz_wire: one sample per topic type, as fuzz_wire reads it (the topic's index,
// then the serialized CDR payload). usage: fuzz_wire_corpus DIR
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "convert.hpp"
#include "pursuit/protocol/messages.hpp"

namespace {

namespace proto = pursuit::protocol;
namespace d = pursuit::dds;

template <typename PubSub, typename Wire>
void write(const std::string& dir, const std::string& name, proto::Topic topic, Wire w) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&w)());
  if (!type.serialize(&w, &payload)) {
    std::fprintf(stderr, "fuzz_wire_corpus: %s does not serialize\n", name.c_str());
    std::exit(1);
  }
  std::ofstream out(dir + "/" + name, std::ios::binary);
  out.put(static_cast<char>(topic));
  out.write(reinterpret_cast<const char*>(payload.data), payload.length);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_wire_corpus DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  using namespace pursuit::dds::fastdds;

  proto::GridMapMsg map;
  map.width = 4;
  map.height = 3;
  map.cells = {0, 0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 1};
  map.scenario = "paper";
  map.run_id = 42;
  map.seed = 7;
  map.coalition = "yamam";
  map.planner = "qlearning";
  map.scenario_text = "grid: 4x3\npursuer 0: 0,0\nevader 100: 3,2 required 4 policy flee:0.8";
  map.scenario_digest = 0x1234;
  write<pursuit::GridMapPubSubType>(dir, "map", proto::Topic::kMap, toWire(map));

  proto::WorldStateMsg state;
  state.episode = 1;
  state.tick = 9;
  state.task_epoch = 2;
  state.digest = 0xfeed;
  state.agents = {{0, 0, 1, 2, 100}, {1, 0, 3, 0, -1}, {100, 1, 2, 2, -1}};
  state.run_id = 42;
  state.phase = proto::Phase::kEpisodeOver;
  state.captured = {100};
  state.refused = {1};
  state.epoch_start_tick = 5;
  write<pursuit::WorldStatePubSubType>(dir, "state", proto::Topic::kState, toWire(state));

  write<pursuit::MoveIntentPubSubType>(dir, "intent", proto::Topic::kIntent,
                                       toWire(proto::MoveIntentMsg{3, 1, 9, 2, 100, true, 0.75, -0.01}));

  proto::SkillAdvertMsg advert;
  advert.agent_id = 2;
  advert.epoch = 3;
  advert.round = 1;
  advert.tasks_achieved = 1;
  advert.tasks_affected = 2;
  advert.omega = 0.5;
  advert.distances = {{100, 4.0}, {101, 7.5}};
  advert.tying = {{100, {0, 1, 2, 3}, 0.4}};
  advert.vote_round = 0;
  advert.vote_view_digest = 11;
  advert.vote_coalition_digest = 12;
  advert.vote_view = {0, 1, 2, 3};
  write<pursuit::SkillAdvertPubSubType>(dir, "advert", proto::Topic::kAdvert, toWire(advert));

  write<pursuit::RoleProposalPubSubType>(dir, "proposal", proto::Topic::kProposal,
                                         toWire(proto::RoleProposalMsg{3, 1, 2, 11, 12, 100, {0, 1, 2, 3}}));
  write<pursuit::RoleCommitPubSubType>(dir, "commit", proto::Topic::kCommit,
                                       toWire(proto::RoleCommitMsg{3, 1, 2, 11, 12, {0, 1, 2, 3}, 0.61, 9}));

  proto::AgentStatusMsg status;
  status.agent_id = 2;
  status.role = 0;
  status.episode = 1;
  status.tick = 9;
  status.epoch = 3;
  status.committed = true;
  status.vendor = "fastdds 2.9.1";
  status.peers = 3;
  status.nonce = 0xabcdef;
  status.stage = proto::AgentStage::kJoined;
  status.scenario_digest = 0x1234;
  status.seed = 7;
  status.heard = {0, 1, 3};
  write<pursuit::AgentStatusPubSubType>(dir, "status", proto::Topic::kStatus, toWire(status));
  return 0;
}
