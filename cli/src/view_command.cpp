// `pursuit view`: a read-only observer of a running domain — the map, then one line per world state.
#include <iostream>
#include <map>
#include <optional>

#include "pursuit/cli/process_commands.hpp"
#include "pursuit/dds/dds_bus.hpp"
#include "pursuit/dds/validate.hpp"
#include "pursuit/runtime/refusal_log.hpp"

namespace pursuit::cli {

int runView(const ViewArgs& args) {
  auto network = resolveNetworkOrSay(args.network, "view");
  if (!network) return 2;
  auto security = securityOrSay(args.secure, "view", "view");
  if (!security) return 2;
  dds::DdsOptions options{args.domain, "pursuit view", {}, *network, *security};
  options.topics.add(protocol::Topic::kMap).add(protocol::Topic::kState);
  options.writes = {};  // an observer writes nothing
  auto bus = dds::makeDdsBus(options);
  if (!bus) {
    std::cerr << "pursuit view: " << bus.error().message << "\n";
    return 1;
  }
  const auto deadline = dds::Clock::now() + std::chrono::seconds(args.timeout_s == 0 ? 1u << 30 : args.timeout_s);
  // The run's world is the writer of the first well-formed map (as for the agents); samples of any other
  // participant are refused, logged a line a second at most.
  std::optional<dds::Sender> world;
  bool have_map = false;
  std::map<dds::Sender, protocol::WorldStateMsg> before_map;  // each writer's latest state before the map
  runtime::RefusalLog refusals("view");
  // Prints a state; an exit code when it ends the view (the run is over, or was refused).
  auto show = [&](const protocol::WorldStateMsg& st) -> std::optional<int> {
    std::cout << "episode " << st.episode << " tick " << st.tick << " task_epoch " << st.task_epoch << " agents "
              << st.agents.size() << " phase " << static_cast<int>(st.phase) << std::endl;
    if (st.phase == protocol::Phase::kRunOver && !args.once) return 0;
    if (st.phase == protocol::Phase::kRefused) {
      std::cerr << "pursuit view: the world refused to start the run (its log says which agents cannot reach which)\n";
      return 1;
    }
    return std::nullopt;
  };
  while (!stopRequested() && dds::Clock::now() < deadline) {
    auto d = bus.value()->receive(std::min(deadline, dds::Clock::now() + std::chrono::milliseconds(100)));
    if (!d) continue;
    const protocol::Message* m = &d->message;
    if (Status valid = dds::wellFormed(*m); !valid) {
      refusals.refuse(d->sender, "a malformed " + std::string(protocol::topicName(protocol::topicOf(*m))) + " sample",
                      valid.error().message, dds::Clock::now());
      continue;
    }
    if (std::holds_alternative<protocol::GridMapMsg>(*m) && !world) world = d->sender;
    if (world && d->sender != *world) {
      if (have_map || std::holds_alternative<protocol::GridMapMsg>(*m))
        refusals.refuse(d->sender, "a sample of a participant that is not the run's world",
                        "the view follows participant " + world->text(), dds::Clock::now());
      else if (auto* early = std::get_if<protocol::WorldStateMsg>(m))
        before_map[d->sender] = *early;
      continue;
    }
    if (auto* map = std::get_if<protocol::GridMapMsg>(m)) {
      int obstacles = 0;
      for (auto c : map->cells) obstacles += c;
      std::cout << "map " << map->width << "x" << map->height << " scenario '" << map->scenario << "' obstacles "
                << obstacles << std::endl;
      std::cout << "run seed " << map->seed << " coalition " << map->coalition << " scenario digest " << std::hex
                << map->scenario_digest << std::dec << std::endl;
      have_map = true;
      if (args.once) return 0;
      if (auto early = before_map.find(*world); early != before_map.end())
        if (auto code = show(early->second)) return *code;
      before_map.clear();
    } else if (auto* st = std::get_if<protocol::WorldStateMsg>(m)) {  // the map first, then the states
      if (!have_map) {
        before_map[d->sender] = *st;
        continue;
      }
      if (auto code = show(*st)) return *code;
    }
  }
  if (stopRequested()) return 130;
  std::cerr << "pursuit view: " << (have_map ? "timeout" : "no map received on domain " + std::to_string(args.domain))
            << " after " << args.timeout_s << " s"
            << (have_map ? "" : args.secure.empty() ? " (a secure run shows nothing to a viewer without --secure)"
                                                    : " (with --secure: or the run's participants refused this viewer's "
                                                      "certificate; docs/security.md)")
            << "\n";
  return 1;
}

}  // namespace pursuit::cli
