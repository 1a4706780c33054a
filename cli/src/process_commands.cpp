#include "pursuit/cli/process_commands.hpp"

#include <spdlog/spdlog.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "pursuit/cli/files.hpp"
#include "pursuit/dds/dds_bus.hpp"
#include "pursuit/runtime/agent_node.hpp"
#include "pursuit/runtime/world_server.hpp"
#include "pursuit/world/scenario.hpp"

namespace pursuit::cli {
namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

constexpr int kUsageError = 2;
constexpr auto kPoll = std::chrono::milliseconds(20);

std::optional<world::Scenario> load(const std::string& path, const char* command) {
  auto s = world::loadScenarioFile(path);
  if (!s) {
    std::cerr << "pursuit " << command << ": " << s.error().message << "\n";
    return std::nullopt;
  }
  return std::move(s).value();
}

}  // namespace

std::optional<std::string> checkLiveness(const Liveness& l) {
  if (l.lease_ms <= l.heartbeat_ms)
    return "--lease-ms " + std::to_string(l.lease_ms) + " must be longer than --heartbeat-ms " +
           std::to_string(l.heartbeat_ms) + " (every peer would be lost between two heartbeats)";
  return std::nullopt;
}

bool stopRequested() { return g_stop != 0; }
void installStopHandlers() {
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
}

int runWorld(const WorldArgs& args) {
  auto scenario = load(args.scenario, "world");
  if (!scenario) return kUsageError;
  runtime::WorldOptions options;
  options.episodes = args.episodes;
  options.seed = args.seed.value_or(scenario->seed);
  options.random_spawn = args.spawn == "random";
  options.coalition = args.coalition.empty() ? scenario->coalition.method : args.coalition;
  options.intent_timeout = std::chrono::milliseconds(args.intent_timeout_ms);
  options.startup = std::chrono::milliseconds(args.startup_ms);
  options.lease = std::chrono::milliseconds(args.liveness.lease_ms);
  options.run_id = static_cast<std::uint64_t>(dds::Clock::now().time_since_epoch().count());
  OutputFiles files(args.out);
  if (auto error = files.open()) {
    std::cerr << "pursuit world: " << *error << "\n";
    return kUsageError;
  }
  dds::DdsOptions dds_options{args.domain, "pursuit world", {}};
  dds_options.topics.add(dds::Topic::kIntent).add(dds::Topic::kCommit).add(dds::Topic::kStatus);
  auto bus = dds::makeDdsBus(dds_options);
  if (!bus) {
    std::cerr << "pursuit world: " << bus.error().message << "\n";
    return 1;
  }
  runtime::WorldServer world(*scenario, options, *bus.value(), files.trace());
  world.start(dds::Clock::now());
  spdlog::info("world: scenario '{}' on domain {} ({}), waiting for {} agents", scenario->name, args.domain,
               bus.value()->vendor(), scenario->pursuers.size() + scenario->evaders.size());
  auto last_report = dds::Clock::now();
  std::uint32_t last_episode = 0, ticks_at_report = 0;
  while (!world.finished() && !stopRequested()) {
    const auto now = dds::Clock::now();
    if (auto m = bus.value()->receive(std::min(now + kPoll, std::max(now, world.nextDeadline()))))
      world.handle(*m, dds::Clock::now());
    world.tick(dds::Clock::now());
    if (dds::Clock::now() - last_report > std::chrono::seconds(1) || world.episode() != last_episode) {
      const double seconds = std::chrono::duration<double>(dds::Clock::now() - last_report).count();
      const auto done = world.result().episodes.size();
      std::cerr << "world: episode " << world.episode() << "/" << options.episodes << ", tick "
                << world.currentTick() << ", " << done << " done";
      if (world.episode() == last_episode && seconds > 0)
        std::cerr << ", " << static_cast<int>((world.currentTick() - ticks_at_report) / seconds) << " ticks/s";
      std::cerr << "\n";
      last_report = dds::Clock::now();
      last_episode = world.episode();
      ticks_at_report = world.currentTick();
    }
  }
  bus.value()->flush(std::chrono::milliseconds(2000));
  if (auto error = files.finish(runtime::toJson(world.result()))) {
    std::cerr << "pursuit world: " << *error << "\n";
    return 1;
  }
  std::cout << runtime::formatTable1({world.result()});
  if (world.missingIntents() > 0) std::cerr << "world: " << world.missingIntents() << " intents missed their deadline\n";
  return stopRequested() ? 130 : 0;
}

int runAgent(const AgentArgs& args) {
  auto scenario = load(args.scenario, "agent");
  if (!scenario) return kUsageError;
  const bool pursuer = std::any_of(scenario->pursuers.begin(), scenario->pursuers.end(), [&](auto& p) { return p.id == args.id; });
  const bool evader = std::any_of(scenario->evaders.begin(), scenario->evaders.end(), [&](auto& e) { return e.id == args.id; });
  if (!pursuer && !evader) {
    std::cerr << "pursuit agent: --id " << args.id << ": no agent with that id in " << args.scenario << "\n";
    return kUsageError;
  }
  if ((args.role == "pursuer") != pursuer) {
    std::cerr << "pursuit agent: --role " << args.role << ": agent " << args.id << " is "
              << (pursuer ? "a pursuer" : "an evader") << " in " << args.scenario << "\n";
    return kUsageError;
  }
  if (auto error = checkLiveness(args.liveness)) {
    std::cerr << "pursuit agent: " << *error << "\n";
    return kUsageError;
  }
  runtime::AgentNodeOptions options;
  options.heartbeat = std::chrono::milliseconds(args.liveness.heartbeat_ms);
  options.lease = std::chrono::milliseconds(args.liveness.lease_ms);
  options.coalition = args.coalition.empty() ? scenario->coalition.method : args.coalition;
  options.seed = args.seed.value_or(scenario->seed);
  dds::DdsOptions dds_options{args.domain, "pursuit agent " + std::to_string(args.id), {}};
  // Evaders read the map and the state only; the coalition topics and the peers' heartbeats concern the
  // pursuers, and every sample read costs this process a wake-up.
  dds_options.topics.add(dds::Topic::kMap).add(dds::Topic::kState);
  if (pursuer)
    for (dds::Topic t : {dds::Topic::kAdvert, dds::Topic::kProposal, dds::Topic::kCommit, dds::Topic::kStatus})
      dds_options.topics.add(t);
  auto bus = dds::makeDdsBus(dds_options);
  if (!bus) {
    std::cerr << "pursuit agent: " << bus.error().message << "\n";
    return 1;
  }
  runtime::AgentNode node(*scenario, args.id, options, *bus.value());
  while (!node.finished() && !node.failed() && !stopRequested()) {
    if (auto m = bus.value()->receive(dds::Clock::now() + kPoll)) node.handle(*m, dds::Clock::now());
    node.tick(dds::Clock::now());
  }
  bus.value()->flush(std::chrono::milliseconds(1000));
  if (node.failed()) return 1;
  return stopRequested() ? 130 : 0;
}

}  // namespace pursuit::cli
