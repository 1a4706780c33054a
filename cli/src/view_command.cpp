// `pursuit view`: a read-only observer of a running domain — the map, then one line per world state.
#include <iostream>
#include <map>
#include <optional>

#include "pursuit/cli/process_commands.hpp"
#include "pursuit/dds/dds_bus.hpp"
#include "pursuit/dds/validate.hpp"
#include "pursuit/runtime/refusal_log.hpp"

namespace pursuit::cli {

namespace {

// The lines a view prints; the exit code when a state ends the view (the run is over, or was refused).
void printMap(const protocol::GridMapMsg& map) {
  int obstacles = 0;
  for (auto c : map.cells) obstacles += c;
  std::cout << "map " << map.width << "x" << map.height << " scenario '" << map.scenario << "' obstacles "
            << obstacles << std::endl;
  std::cout << "run seed " << map.seed << " coalition " << map.coalition << " scenario digest " << std::hex
            << map.scenario_digest << std::dec << std::endl;
}
std::optional<int> printState(const protocol::WorldStateMsg& st, bool once) {
  std::cout << "episode " << st.episode << " tick " << st.tick << " task_epoch " << st.task_epoch
            << " agents " << st.agents.size() << " phase " << static_cast<int>(st.phase) << std::endl;
  if (st.phase == protocol::Phase::kRunOver && !once) return 0;
  if (st.phase == protocol::Phase::kRefused) {
    std::cerr << "pursuit view: the world refused to start the run (its log says which agents cannot reach "
                 "which)\n";
    return 1;
  }
  return std::nullopt;
}

// Follows the run's world: the writer of the first well-formed map (as for the agents). Samples of any other
// participant are refused, logged a line a second at most; states that come before the map wait for it.
class ViewFollower {
 public:
  explicit ViewFollower(const ViewArgs& args) : args_(args) {}
  bool haveMap() const { return have_map_; }

  // One delivery; an exit code when it ends the view.
  std::optional<int> take(const dds::Delivery& d) {
    const protocol::Message& m = d.message;
    if (Status valid = dds::wellFormed(m); !valid) {
      refusals_.refuse(d.sender,
                       "a malformed " + std::string(protocol::topicName(protocol::topicOf(m))) + " sample",
                       valid.error().message, dds::Clock::now());
      return std::nullopt;
    }
    if (std::holds_alternative<protocol::GridMapMsg>(m) && !world_) world_ = d.sender;
    if (world_ && d.sender != *world_) return stranger(d);
    if (auto* map = std::get_if<protocol::GridMapMsg>(&m)) return onMap(*map);
    if (auto* st = std::get_if<protocol::WorldStateMsg>(&m)) {  // the map first, then the states
      if (have_map_) return printState(*st, args_.once);
      before_map_[d.sender] = *st;
    }
    return std::nullopt;
  }

 private:
  std::optional<int> stranger(const dds::Delivery& d) {
    if (have_map_ || std::holds_alternative<protocol::GridMapMsg>(d.message))
      refusals_.refuse(d.sender, "a sample of a participant that is not the run's world",
                       "the view follows participant " + world_->text(), dds::Clock::now());
    else if (auto* early = std::get_if<protocol::WorldStateMsg>(&d.message))
      before_map_[d.sender] = *early;
    return std::nullopt;
  }
  std::optional<int> onMap(const protocol::GridMapMsg& map) {
    printMap(map);
    have_map_ = true;
    if (args_.once) return 0;
    std::optional<int> code;
    if (auto early = before_map_.find(*world_); early != before_map_.end())
      code = printState(early->second, args_.once);
    before_map_.clear();
    return code;
  }

  const ViewArgs& args_;
  std::optional<dds::Sender> world_;
  bool have_map_ = false;
  std::map<dds::Sender, protocol::WorldStateMsg> before_map_;  // each writer's latest state before the map
  runtime::RefusalLog refusals_{"view"};
};

// Why the view ends with nothing more to show, on stderr.
void sayNothingCame(const ViewArgs& args, bool have_map) {
  std::cerr << "pursuit view: "
            << (have_map ? "timeout" : "no map received on domain " + std::to_string(args.domain))
            << " after " << args.timeout_s << " s"
            << (have_map              ? ""
                : args.secure.empty() ? " (a secure run shows nothing to a viewer without --secure)"
                                      : " (with --secure: or the run's participants refused this viewer's "
                                        "certificate; docs/security.md)")
            << "\n";
}

}  // namespace

int runView(const ViewArgs& args) {
  auto network = resolveNetworkOrSay(args.network, "view");
  if (!network) return kUsageError;
  auto security = securityOrSay(args.secure, "view", "view");
  if (!security) return kUsageError;
  dds::DdsOptions options{args.domain, "pursuit view", {}, *network, *security};
  options.topics.add(protocol::Topic::kMap).add(protocol::Topic::kState);
  options.writes = {};  // an observer writes nothing
  auto bus = dds::makeDdsBus(options);
  if (!bus) {
    std::cerr << "pursuit view: " << bus.error().message << "\n";
    return 1;
  }
  const auto deadline =
      dds::Clock::now() + std::chrono::seconds(args.timeout_s == 0 ? 1u << 30 : args.timeout_s);
  ViewFollower view(args);
  while (!stopRequested() && dds::Clock::now() < deadline) {
    auto d = bus.value()->receive(std::min(deadline, dds::Clock::now() + std::chrono::milliseconds(100)));
    if (!d) continue;
    if (auto code = view.take(*d)) return *code;
  }
  if (stopRequested()) return 130;
  sayNothingCame(args, view.haveMap());
  return 1;
}

}  // namespace pursuit::cli
