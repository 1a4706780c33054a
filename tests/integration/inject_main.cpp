// pursuit_inject: a hostile participant for the integration tests. While a run goes on it publishes, for
// every world state it sees, messages that break the rules of DESIGN §5 and §7 — intents for unknown
// agents, for past and future ticks, with moves that are not moves, under a real evader's key; adverts
// with ts > ta, a lying Dist, Tying outside [0, 1], from unknown ids; a commit no view supports. The run
// must refuse them all and play exactly as without them.
// usage: pursuit_inject --domain D --seconds S
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

#include "pursuit/dds/dds_bus.hpp"

namespace d = pursuit::dds;

int main(int argc, char** argv) {
  int domain = 0;
  int seconds = 60;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--domain")) domain = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--seconds")) seconds = std::atoi(argv[i + 1]);
  }
  d::DdsOptions options{domain, "pursuit inject", {}, {}};
  options.topics.add(d::Topic::kState);
  auto bus = d::makeDdsBus(options);
  if (!bus) {
    std::cerr << "pursuit_inject: " << bus.error().message << "\n";
    return 1;
  }
  const auto end = d::Clock::now() + std::chrono::seconds(seconds);
  std::uint64_t sent = 0, states = 0;
  while (d::Clock::now() < end) {
    auto m = bus.value()->receive(d::Clock::now() + std::chrono::milliseconds(100));
    if (!m) continue;
    const auto* st = std::get_if<d::WorldStateMsg>(&*m);
    if (!st) continue;
    if (st->phase == d::Phase::kRunOver) break;
    if (++states % 5) continue;
    auto& b = *bus.value();
    b.publish(d::MoveIntentMsg{4242, st->episode, st->tick, 1, -1, false, 0, 0});                 // unknown agent
    b.publish(d::MoveIntentMsg{3, st->episode, st->tick > 3 ? st->tick - 3 : 0, 2, -1, false, 0, 0});  // past tick
    b.publish(d::MoveIntentMsg{3, st->episode, st->tick + 7, 2, -1, false, 0, 0});                // future tick
    b.publish(d::MoveIntentMsg{100, st->episode, st->tick, 9, -1, false, 0, 0});                  // not a move
    d::SkillAdvertMsg advert;
    advert.epoch = st->task_epoch;
    advert.agent_id = 9;
    advert.tasks_achieved = 9;
    advert.tasks_affected = 4;  // ts > ta
    advert.omega = 1.0;
    b.publish(advert);
    advert.agent_id = 4242;  // unknown
    advert.tasks_achieved = 1;
    b.publish(advert);
    advert.agent_id = 8;
    advert.tasks_achieved = advert.tasks_affected = 2;
    advert.tying = {{100, {8}, 2.0}};  // Tying outside [0, 1] (and Dist missing)
    b.publish(advert);
    b.publish(d::RoleCommitMsg{st->task_epoch, 0, 7, 1, 2, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9}, 1.0});  // no view's optimum
    sent += 8;
  }
  std::cout << "pursuit_inject: " << sent << " hostile messages over " << states << " states\n";
  return sent > 0 ? 0 : 1;
}
