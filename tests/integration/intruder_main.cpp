// pursuit_intruder: a participant that should not be part of a secure run (tests/integration/secure.sh). It
// reads the map and the states, and writes blindly, every 20 ms, forged world states (every agent moved to
// the corner) and intents for every agent of the paper scenario for the coming ticks; as `world` (of a
// foreign CA) it reads what the world reads and forges states only. Without --secure it
// must receive nothing and move nobody in a secure run; with the certificate of an agent (--secure DIR
// --identity agent-0), whose permissions do not grant pursuit/world/state, DDS must refuse its writer.
// usage: pursuit_intruder --domain D --seconds S [--secure DIR --identity NAME]
// Prints "pursuit_intruder: received N samples, sent M" at the end (S seconds, or SIGTERM); exit 0, or 3
// with the vendor's refusal when the participant or its writers cannot be created.
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

#include "pursuit/dds/dds_bus.hpp"

namespace proto = pursuit::protocol;
namespace d = pursuit::dds;

namespace {
volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  int domain = 0, seconds = 60;
  std::string secure, identity;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--domain"))
      domain = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--seconds"))
      seconds = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--secure"))
      secure = argv[i + 1];
    else if (!std::strcmp(argv[i], "--identity"))
      identity = argv[i + 1];
  }
  std::signal(SIGTERM, onSignal);
  std::signal(SIGINT, onSignal);
  d::DdsOptions options;
  options.domain = domain;
  options.name = "pursuit intruder";
  // An impostor world (a foreign CA's `world`) reads what a world reads and forges states; anyone else
  // reads the world's topics and forges states and intents.
  const bool world = identity == "world";
  if (world)
    for (proto::Topic t : {proto::Topic::kIntent, proto::Topic::kStatus, proto::Topic::kAdvert,
                           proto::Topic::kProposal, proto::Topic::kCommit})
      options.topics.add(t);
  else
    options.topics.add(proto::Topic::kMap).add(proto::Topic::kState);
  options.writes = d::TopicSet{}.add(proto::Topic::kState);
  if (!world) options.writes.add(proto::Topic::kIntent);
  if (!secure.empty()) {
    auto files = d::resolveSecurity(secure, identity);
    if (!files) {
      std::cerr << "pursuit_intruder: " << files.error().message << "\n";
      return 2;
    }
    options.security = files.value();
  }
  auto bus = d::makeDdsBus(options);
  if (!bus) {
    std::cout << "pursuit_intruder: refused: " << bus.error().message << std::endl;
    return 3;
  }
  const std::uint32_t ids[] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 100, 101};
  const auto end = d::Clock::now() + std::chrono::seconds(seconds);
  std::uint64_t received = 0, sent = 0;
  for (std::uint32_t round = 0; d::Clock::now() < end && !g_stop; ++round) {
    std::vector<d::Delivery> batch;
    received += bus.value()->receiveAll(d::Clock::now() + std::chrono::milliseconds(20), batch);
    proto::WorldStateMsg forged;
    forged.episode = 1 + round % 2;
    forged.tick = round % 64;
    for (std::uint32_t id : ids)
      forged.agents.push_back({id, static_cast<std::uint8_t>(id >= 100), 0, 0, -1});
    sent += bus.value()->publish(forged) ? 1 : 0;
    for (std::uint32_t id : ids)
      for (std::uint32_t episode = 1; episode <= 2 && !world; ++episode)
        sent +=
            bus.value()->publish(proto::MoveIntentMsg{id, episode, round % 64, 1, -1, false, 0, 0}) ? 1 : 0;
  }
  std::cout << "pursuit_intruder: received " << received << " samples, sent " << sent << std::endl;
  return 0;
}
