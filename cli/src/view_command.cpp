// `pursuit view`: a read-only observer of a running domain — the map, then one line per world state.
#include <iostream>
#include <optional>

#include "pursuit/cli/process_commands.hpp"
#include "pursuit/dds/dds_bus.hpp"

namespace pursuit::cli {

int runView(const ViewArgs& args) {
  auto network = resolveNetworkOrSay(args.network, "view");
  if (!network) return 2;
  auto security = securityOrSay(args.secure, "view", "view");
  if (!security) return 2;
  dds::DdsOptions options{args.domain, "pursuit view", {}, *network, *security};
  options.topics.add(dds::Topic::kMap).add(dds::Topic::kState);
  options.writes = {};  // an observer writes nothing
  auto bus = dds::makeDdsBus(options);
  if (!bus) {
    std::cerr << "pursuit view: " << bus.error().message << "\n";
    return 1;
  }
  const auto deadline = dds::Clock::now() + std::chrono::seconds(args.timeout_s == 0 ? 1u << 30 : args.timeout_s);
  bool have_map = false;
  std::optional<dds::WorldStateMsg> before_map;  // the latest state that came before the map, shown after it
  // Prints a state; an exit code when it ends the view (the run is over, or was refused).
  auto show = [&](const dds::WorldStateMsg& st) -> std::optional<int> {
    std::cout << "episode " << st.episode << " tick " << st.tick << " task_epoch " << st.task_epoch << " agents "
              << st.agents.size() << " phase " << static_cast<int>(st.phase) << std::endl;
    if (st.phase == dds::Phase::kRunOver && !args.once) return 0;
    if (st.phase == dds::Phase::kRefused) {
      std::cerr << "pursuit view: the world refused to start the run (its log says which agents cannot reach which)\n";
      return 1;
    }
    return std::nullopt;
  };
  while (!stopRequested() && dds::Clock::now() < deadline) {
    auto m = bus.value()->receive(std::min(deadline, dds::Clock::now() + std::chrono::milliseconds(100)));
    if (!m) continue;
    if (auto* map = std::get_if<dds::GridMapMsg>(&*m)) {
      int obstacles = 0;
      for (auto c : map->cells) obstacles += c;
      std::cout << "map " << map->width << "x" << map->height << " scenario '" << map->scenario << "' obstacles "
                << obstacles << std::endl;
      std::cout << "run seed " << map->seed << " coalition " << map->coalition << " scenario digest " << std::hex
                << map->scenario_digest << std::dec << std::endl;
      have_map = true;
      if (args.once) return 0;
      if (before_map)
        if (auto code = show(*before_map)) return *code;
    } else if (auto* st = std::get_if<dds::WorldStateMsg>(&*m)) {  // the map first, then the states
      if (!have_map) {
        before_map = *st;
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
