// pursuit_inject: a hostile participant for the integration tests. While a run goes on it publishes, for
// every fifth world state it sees, messages that break the rules of DESIGN §5 and §7 — intents for unknown
// agents, for past and future ticks, under a real evader's key; adverts with ts > ta, a lying Dist, Tying
// outside [0, 1], from unknown ids; a commit no view supports — and world samples that only the run's
// world may write: a forged state (the pursuers moved), a forged "run over", the map and states of a
// second world, samples the IDL does not allow (an unknown phase, sequences over their bounds, a move
// that is not a move). With --flood N, it then writes N bad world states as fast as it can. Its writes
// are not checked against the IDL (DdsOptions::check_writes), as a stranger's need not be. The run must
// refuse them all and play exactly as without them.
// usage: pursuit_inject --domain D --seconds S [--flood N]
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <optional>
#include <string>

#include "pursuit/dds/dds_bus.hpp"

namespace proto = pursuit::protocol;
namespace d = pursuit::dds;

namespace {

struct Counts {
  std::uint64_t rules = 0, world = 0, malformed = 0, flood = 0, failed = 0;
};

void send(d::Bus& bus, const proto::Message& m, std::uint64_t& counter, Counts& c) {
  if (bus.publish(m))
    ++counter;
  else
    ++c.failed;  // the vendor's own serializer refused it (Cyclone checks bounds when it writes)
}

// Messages that break the agreement's and the world's rules but are well formed.
void breakRules(d::Bus& b, const proto::WorldStateMsg& st, Counts& c) {
  send(b, proto::MoveIntentMsg{4242, st.episode, st.tick, 1, -1, 0, 0, 0}, c.rules, c);  // unknown agent
  send(b, proto::MoveIntentMsg{3, st.episode, st.tick > 3 ? st.tick - 3 : 0, 2, -1, 0, 0, 0}, c.rules,
       c);                                                                                // past tick
  send(b, proto::MoveIntentMsg{3, st.episode, st.tick + 7, 2, -1, 0, 0, 0}, c.rules, c);  // future tick
  proto::SkillAdvertMsg advert;
  advert.epoch = st.task_epoch;
  advert.agent_id = 9;
  advert.tasks_achieved = 9;
  advert.tasks_affected = 4;  // ts > ta
  advert.omega = 1.0;
  send(b, advert, c.rules, c);
  advert.agent_id = 4242;  // unknown
  advert.tasks_achieved = 1;
  send(b, advert, c.rules, c);
  advert.agent_id = 8;
  advert.tasks_achieved = advert.tasks_affected = 2;
  advert.tying = {{100, {8}, 2.0}};  // Tying outside [0, 1] (and Dist missing)
  send(b, advert, c.rules, c);
  send(b, proto::RoleCommitMsg{st.task_epoch, 0, 7, 1, 2, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9}, 1.0, 0}, c.rules,
       c);  // no view's optimum
}

// World samples from a participant that is not the run's world: well formed, and followed by nobody.
void forgeWorld(d::Bus& b, const proto::WorldStateMsg& st, const std::optional<proto::GridMapMsg>& map,
                Counts& c) {
  proto::WorldStateMsg forged = st;
  forged.tick = st.tick + 1;
  for (auto& a : forged.agents)
    if (a.role == 0) a.x = static_cast<std::int16_t>(a.x > 0 ? a.x - 1 : a.x + 1);  // every pursuer moved
  send(b, forged, c.world, c);
  proto::WorldStateMsg over = st;
  over.phase = proto::Phase::kRunOver;  // "run over": every agent would stop
  send(b, over, c.world, c);
  if (map) {  // a second world: the same map under this participant, then its own state
    proto::GridMapMsg second = *map;
    second.run_id = map->run_id + 1;
    send(b, second, c.world, c);
    proto::WorldStateMsg its = st;
    its.run_id = second.run_id;
    send(b, its, c.world, c);
  }
}

// Samples that the IDL does not allow: refused where they are read, never converted.
void malformed(d::Bus& b, const proto::WorldStateMsg& st, Counts& c) {
  proto::WorldStateMsg bad = st;
  bad.phase = static_cast<proto::Phase>(7);  // not a phase (was once read as "run over")
  send(b, bad, c.malformed, c);
  bad = st;
  bad.captured.assign(proto::bounds::kAgentIds + 1, 100);  // over the sequence's bound
  send(b, bad, c.malformed, c);
  send(b, proto::MoveIntentMsg{100, st.episode, st.tick, 9, -1, 0, 0, 0}, c.malformed, c);  // not a move
  send(b, proto::MoveIntentMsg{3, st.episode, st.tick, 1, -1, 7, 0.5, 0}, c.malformed,
       c);  // played is 0 or 1
  proto::SkillAdvertMsg advert;
  advert.agent_id = 2;
  advert.epoch = st.task_epoch;
  advert.omega = 0.5;
  advert.vote_view.assign(proto::bounds::kAgentIds + 1, 2);  // over its bound
  send(b, advert, c.malformed, c);
}

}  // namespace

int main(int argc, char** argv) {
  int domain = 0;
  int seconds = 60;
  std::uint64_t flood = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--domain"))
      domain = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--seconds"))
      seconds = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--flood"))
      flood = std::strtoull(argv[i + 1], nullptr, 10);
    else {
      std::cerr << "pursuit_inject: unknown option " << argv[i] << "\n";
      return 2;
    }
  }
  d::DdsOptions options;
  options.domain = domain;
  options.name = "pursuit inject";
  options.topics.add(proto::Topic::kState).add(proto::Topic::kMap);
  options.check_writes = false;
  auto bus = d::makeDdsBus(options);
  if (!bus) {
    std::cerr << "pursuit_inject: " << bus.error().message << "\n";
    return 1;
  }
  auto& b = *bus.value();
  std::cerr << "pursuit_inject: on domain " << domain << std::endl;  // run_dds.sh starts the run after this
  const auto end = d::Clock::now() + std::chrono::seconds(seconds);
  Counts c;
  std::uint64_t states = 0;
  std::optional<proto::GridMapMsg> map;
  std::optional<d::Sender> world;
  bool flooded = flood == 0;
  while (d::Clock::now() < end) {
    auto got = b.receive(d::Clock::now() + std::chrono::milliseconds(100));
    if (!got) continue;
    if (auto* m = std::get_if<proto::GridMapMsg>(&*got->message)) {
      if (!world) world = got->sender;
      if (got->sender == *world) map = *m;
      continue;
    }
    const auto* st = std::get_if<proto::WorldStateMsg>(&*got->message);
    if (!st || !world || got->sender != *world) continue;  // its own second world's states come back to it
    if (st->phase == proto::Phase::kRunOver) break;
    if (++states % 5) continue;
    breakRules(b, *st, c);
    forgeWorld(b, *st, map, c);
    malformed(b, *st, c);
    if (!flooded) {  // every sample a bad world state: forged (well formed) and unknown phases by turns
      proto::WorldStateMsg forged = *st;
      for (std::uint64_t k = 0; k < flood; ++k) {
        forged.tick = st->tick + 1 + static_cast<std::uint32_t>(k % 1000);
        forged.phase = k % 2 ? static_cast<proto::Phase>(9) : proto::Phase::kRunOver;
        send(b, forged, c.flood, c);
      }
      flooded = true;
    }
  }
  std::cout << "pursuit_inject: " << c.rules << " rule-breaking, " << c.world << " forged world, "
            << c.malformed << " malformed, " << c.flood << " flood samples over " << states << " states ("
            << c.failed
            << " refused by the vendor's serializer): " << (c.rules + c.world + c.malformed + c.flood)
            << " hostile messages\n";
  return c.rules > 0 && c.world > 0 && (flood == 0 || flooded) ? 0 : 1;
}
