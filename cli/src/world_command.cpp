// `pursuit world` (DESIGN §7): the run's world as a DDS process, its options from the command line, its
// loop, and the results it writes and prints. Main thread.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <iostream>

#include "command_support.hpp"
#include "pursuit/cli/files.hpp"
#include "pursuit/cli/process_commands.hpp"
#include "pursuit/cli/progress.hpp"
#include "pursuit/dds/dds_bus.hpp"
#include "pursuit/runtime/world_server.hpp"

namespace pursuit::cli {
namespace {

runtime::WorldOptions worldOptions(const WorldArgs& args, const world::Scenario& scenario) {
  runtime::WorldOptions options;
  options.episodes = args.episodes;
  options.seed = args.seed.value_or(scenario.seed);
  options.random_spawn = args.spawn == "random";
  options.coalition = args.coalition.empty() ? scenario.coalition.method : args.coalition;
  options.intent_timeout = std::chrono::milliseconds(args.intent_timeout_ms);
  options.startup = std::chrono::milliseconds(args.startup_ms);
  options.min_tick = std::chrono::milliseconds(args.min_tick_ms);
  options.observers = args.observers;
  options.lease = std::chrono::milliseconds(args.liveness.lease_ms);
  options.run_id = static_cast<std::uint64_t>(dds::Clock::now().time_since_epoch().count());
  options.flush_trace = true;  // DIR/trace.jsonl.tmp grows tick by tick, for whoever watches the run
  return options;
}

dds::DdsOptions worldDdsOptions(const WorldArgs& args, const dds::NetworkConfig& network,
                                const dds::SecurityFiles& security) {
  dds::DdsOptions dds_options{args.domain, "pursuit world", {}, network, security};
  dds_options.writes =
      dds::TopicSet{}.add(protocol::Topic::kMap).add(protocol::Topic::kState);  // the world's alone
  // Adverts and proposals only as signs of life: during an agreement they are all a pursuer writes (DESIGN
  // §7). The map topic: any map read is another world's (its own are not delivered back), reported and
  // refused.
  for (protocol::Topic t : {protocol::Topic::kIntent, protocol::Topic::kAdvert, protocol::Topic::kProposal,
                            protocol::Topic::kCommit, protocol::Topic::kStatus, protocol::Topic::kMap})
    dds_options.topics.add(t);
  return dds_options;
}

// Plays the run until it is over or a stop is requested, drawing its progress.
void serve(runtime::WorldServer& world, dds::Bus& bus, const WorldArgs& args, std::uint32_t episodes) {
  Progress progress("world", episodes, std::cerr, {args.quiet, stderrIsTerminal()},
                    std::chrono::steady_clock::now());
  std::uint64_t finished_ticks = 0;  // of the episodes in the results so far
  std::size_t finished_episodes = 0;
  const auto ticksPlayed = [&] {
    const auto& done = world.result().episodes;
    for (; finished_episodes < done.size(); ++finished_episodes)
      finished_ticks += done[finished_episodes].ticks;
    return finished_ticks + world.currentTick();
  };
  std::vector<dds::Delivery> batch;  // every sample pending at a wake-up, handled before one tick()
  int begun_fd = args.begun_fd;
  while (!world.finished() && !stopRequested()) {
    const auto now = dds::Clock::now();
    batch.clear();
    bus.receiveAll(std::min(now + kPoll, std::max(now, world.nextDeadline())), batch);
    const auto arrived = dds::Clock::now();
    for (const dds::Delivery& d : batch) world.handle(d, arrived);
    world.tick(dds::Clock::now());
    if (begun_fd >= 0 && world.episode() > 0) {  // launch's supervisor: the run has begun
      [[maybe_unused]] const auto written = write(begun_fd, "1", 1);
      close(begun_fd);
      begun_fd = -1;
    }
    progress.update(world.episode(), static_cast<std::uint32_t>(world.result().episodes.size()),
                    world.currentTick(), ticksPlayed(), std::chrono::steady_clock::now());
  }
  if (world.refusal().empty())
    progress.finish(static_cast<std::uint32_t>(world.result().episodes.size()), ticksPlayed(),
                    std::chrono::steady_clock::now());
}

// The end of the run: its refusal, or its results written and printed; the exit status.
int report(runtime::WorldServer& world, const WorldArgs& args, OutputFiles& files) {
  if (!world.refusal().empty()) {
    std::cerr << "pursuit world: refusing to start the run: " << world.refusal()
              << (args.secure.empty()
                      ? ""
                      : " (with --secure, a participant whose certificate or permissions its peers "
                        "refuse is never discovered: check that every process uses the same "
                        "--secure folder and the same DDS vendor; docs/security.md)")
              << "\n";
    return 1;
  }
  if (auto written = files.finish(runtime::toJson(world.result())); !written) {
    std::cerr << "pursuit world: " << written.error().message << "\n";
    return 1;
  }
  std::cout << runtime::formatTable1({world.result()});
  if (world.missingIntents() > 0)
    std::cerr << "world: " << world.missingIntents() << " intents missed their deadline\n";
  if (stopRequested()) return 130;
  if (const auto twice = world.duplicatedEvaders(); !twice.empty()) {
    std::cerr << "pursuit world: two processes played evader " << twice.front()
              << " during the run (agent ids must be unique): its results are not to be trusted\n";
    return 1;
  }
  return 0;
}

}  // namespace

int runWorld(const WorldArgs& args) {
  auto scenario = scenarioOrSay(args.scenario, "world");
  if (!scenario) return kUsageError;
  if (!args.planner.empty()) scenario->planner.kind = args.planner;  // announced with the map
  const runtime::WorldOptions options = worldOptions(args, *scenario);
  auto network = resolveNetworkOrSay(args.network, "world");
  if (!network) return kUsageError;
  auto security = securityOrSay(args.secure, "world", "world");
  if (!security) return kUsageError;
  OutputFiles files(args.out);
  if (auto opened = files.open(); !opened) {
    std::cerr << "pursuit world: " << opened.error().message << "\n";
    return kUsageError;
  }
  auto bus = dds::makeDdsBus(worldDdsOptions(args, *network, *security));
  if (!bus) {
    std::cerr << "pursuit world: " << bus.error().message << "\n";
    return 1;
  }
  runtime::WorldServer world(*scenario, options, *bus.value(), files.trace());
  world.start(dds::Clock::now());
  spdlog::info("world: scenario '{}' on domain {} ({}), waiting for {} agents", scenario->name, args.domain,
               bus.value()->vendor(), scenario->pursuers.size() + scenario->evaders.size());
  serve(world, *bus.value(), args, options.episodes);
  bus.value()->flush(std::chrono::milliseconds(2000));
  world.flushRefusals();  // the counts not yet logged (one line a second per sender and reason)
  return report(world, args, files);
}

}  // namespace pursuit::cli
