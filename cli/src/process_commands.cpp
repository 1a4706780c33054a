#include "pursuit/cli/process_commands.hpp"

#include <spdlog/spdlog.h>

#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>

#include "pursuit/cli/files.hpp"
#include "pursuit/dds/dds_bus.hpp"
#include "pursuit/dds/validate.hpp"
#include "pursuit/runtime/agent_node.hpp"
#include "pursuit/cli/progress.hpp"
#include "pursuit/runtime/joining.hpp"
#include "pursuit/runtime/world_server.hpp"
#include "pursuit/world/scenario.hpp"
#include "pursuit/world/scenario_description.hpp"

namespace pursuit::cli {
namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

constexpr auto kPoll = std::chrono::milliseconds(20);

std::optional<world::Scenario> load(const std::string& path, const char* command) {
  auto s = world::loadScenarioFile(path);
  if (!s) {
    std::cerr << "pursuit " << command << ": " << s.error().message << "\n";
    return std::nullopt;
  }
  return std::move(s).value();
}

// "10 s", "2.5 s": a duration in milliseconds, as seconds.
std::string secondsText(std::uint32_t ms) {
  std::string text = std::to_string(ms / 1000);
  if (ms % 1000 != 0) {
    std::string fraction = std::to_string(1000 + ms % 1000).substr(1);
    while (fraction.back() == '0') fraction.pop_back();
    text += "." + fraction;
  }
  return text + " s";
}


// Test-only fault injection (README, "Tests"): with PURSUIT_FAULT_CRASH_IN_AGREEMENT=E in its environment,
// a pursuer kills itself with SIGKILL as soon as it has advertised for task epoch E and before it proposes:
// the crash between advert and proposal of the agreement's failure model (DESIGN §5). Nullopt when unset.
std::optional<std::uint32_t> crashInAgreementEpoch() {
  const char* value = std::getenv("PURSUIT_FAULT_CRASH_IN_AGREEMENT");
  if (value == nullptr || *value == '\0') return std::nullopt;
  const std::string text(value);
  if (text.size() > 9 || text.find_first_not_of("0123456789") != std::string::npos) {
    spdlog::warn("agent: PURSUIT_FAULT_CRASH_IN_AGREEMENT='{}' is not a task epoch: ignored", text);
    return std::nullopt;
  }
  return static_cast<std::uint32_t>(std::stoul(text));
}

// A random non-zero 64-bit number, different in every process: tells two processes of one id apart.
std::uint64_t processNonce() {
  std::random_device device;
  std::uint64_t n = 0;
  while (n == 0) n = (static_cast<std::uint64_t>(device()) << 32) ^ device();
  return n;
}

}  // namespace

std::optional<dds::NetworkConfig> resolveNetworkOrSay(const dds::NetworkOptions& options, const char* command) {
  auto resolved = dds::resolveNetwork(options);
  if (!resolved) {
    std::cerr << "pursuit " << command << ": " << resolved.error().message << "\n";
    return std::nullopt;
  }
  return resolved.value();
}

std::optional<dds::SecurityFiles> securityOrSay(const std::string& dir, const std::string& identity, const char* command) {
  if (dir.empty()) return dds::SecurityFiles{};
  auto files = dds::resolveSecurity(dir, identity);
  if (!files) {
    std::cerr << "pursuit " << command << ": " << files.error().message << "\n";
    return std::nullopt;
  }
  return files.value();
}

std::optional<std::string> checkLiveness(const Liveness& l) {
  if (l.lease_ms <= l.heartbeat_ms)
    return "--lease-ms " + std::to_string(l.lease_ms) + " must be longer than --heartbeat-ms " +
           std::to_string(l.heartbeat_ms) + " (every peer would be lost between two heartbeats)";
  return std::nullopt;
}

bool stopRequested() { return g_stop != 0; }
std::string plannerFor(const std::string& method, const std::string& scenario_planner, const std::string& planner,
                       const std::string& agr_planner) {
  if (!planner.empty()) return planner;
  if (method == "agr") return agr_planner.empty() ? "shortest" : agr_planner;
  return scenario_planner;
}

void installStopHandlers() {
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
}

int runWorld(const WorldArgs& args) {
  auto scenario = load(args.scenario, "world");
  if (!scenario) return kUsageError;
  if (!args.planner.empty()) scenario->planner.kind = args.planner;  // announced with the map
  runtime::WorldOptions options;
  options.episodes = args.episodes;
  options.seed = args.seed.value_or(scenario->seed);
  options.random_spawn = args.spawn == "random";
  options.coalition = args.coalition.empty() ? scenario->coalition.method : args.coalition;
  options.intent_timeout = std::chrono::milliseconds(args.intent_timeout_ms);
  options.startup = std::chrono::milliseconds(args.startup_ms);
  options.min_tick = std::chrono::milliseconds(args.min_tick_ms);
  options.lease = std::chrono::milliseconds(args.liveness.lease_ms);
  options.run_id = static_cast<std::uint64_t>(dds::Clock::now().time_since_epoch().count());
  options.flush_trace = true;  // DIR/trace.jsonl.tmp grows tick by tick, for whoever watches the run
  auto network = resolveNetworkOrSay(args.network, "world");
  if (!network) return kUsageError;
  auto security = securityOrSay(args.secure, "world", "world");
  if (!security) return kUsageError;
  OutputFiles files(args.out);
  if (auto error = files.open()) {
    std::cerr << "pursuit world: " << *error << "\n";
    return kUsageError;
  }
  dds::DdsOptions dds_options{args.domain, "pursuit world", {}, *network, *security};
  dds_options.writes = dds::TopicSet{}.add(protocol::Topic::kMap).add(protocol::Topic::kState);  // the world's alone
  // Adverts and proposals only as signs of life: during an agreement they are all a pursuer writes (DESIGN §7).
  // The map topic: any map read is another world's (its own are not delivered back), reported and refused.
  for (protocol::Topic t : {protocol::Topic::kIntent, protocol::Topic::kAdvert, protocol::Topic::kProposal, protocol::Topic::kCommit,
                       protocol::Topic::kStatus, protocol::Topic::kMap})
    dds_options.topics.add(t);
  auto bus = dds::makeDdsBus(dds_options);
  if (!bus) {
    std::cerr << "pursuit world: " << bus.error().message << "\n";
    return 1;
  }
  runtime::WorldServer world(*scenario, options, *bus.value(), files.trace());
  world.start(dds::Clock::now());
  spdlog::info("world: scenario '{}' on domain {} ({}), waiting for {} agents", scenario->name, args.domain,
               bus.value()->vendor(), scenario->pursuers.size() + scenario->evaders.size());
  Progress progress("world", options.episodes, std::cerr, {args.quiet, stderrIsTerminal()},
                    std::chrono::steady_clock::now());
  std::uint64_t finished_ticks = 0;  // of the episodes in the results so far
  std::size_t finished_episodes = 0;
  const auto ticksPlayed = [&] {
    const auto& episodes = world.result().episodes;
    for (; finished_episodes < episodes.size(); ++finished_episodes) finished_ticks += episodes[finished_episodes].ticks;
    return finished_ticks + world.currentTick();
  };
  std::vector<dds::Delivery> batch;  // every sample pending at a wake-up, handled before one tick()
  int begun_fd = args.begun_fd;
  while (!world.finished() && !stopRequested()) {
    const auto now = dds::Clock::now();
    batch.clear();
    bus.value()->receiveAll(std::min(now + kPoll, std::max(now, world.nextDeadline())), batch);
    const auto arrived = dds::Clock::now();
    for (const dds::Delivery& d : batch) world.handle(d, arrived);
    world.tick(dds::Clock::now());
    if (begun_fd >= 0 && world.episode() > 0) {  // launch's supervisor: the run has begun
      [[maybe_unused]] const auto written = write(begun_fd, "1", 1);
      close(begun_fd);
      begun_fd = -1;
    }
    progress.update(world.episode(), static_cast<std::uint32_t>(world.result().episodes.size()), world.currentTick(),
                    ticksPlayed(), std::chrono::steady_clock::now());
  }
  if (world.refusal().empty())
    progress.finish(static_cast<std::uint32_t>(world.result().episodes.size()), ticksPlayed(),
                    std::chrono::steady_clock::now());
  bus.value()->flush(std::chrono::milliseconds(2000));
  world.flushRefusals();  // the counts not yet logged (one line a second per sender and reason)
  if (!world.refusal().empty()) {
    std::cerr << "pursuit world: refusing to start the run: " << world.refusal()
              << (args.secure.empty() ? ""
                                      : " (with --secure, a participant whose certificate or permissions its peers "
                                        "refuse is never discovered: check that every process uses the same "
                                        "--secure folder and the same DDS vendor; docs/security.md)")
              << "\n";
    return 1;
  }
  if (auto error = files.finish(runtime::toJson(world.result()))) {
    std::cerr << "pursuit world: " << *error << "\n";
    return 1;
  }
  std::cout << runtime::formatTable1({world.result()});
  if (world.missingIntents() > 0) std::cerr << "world: " << world.missingIntents() << " intents missed their deadline\n";
  if (stopRequested()) return 130;
  if (const auto twice = world.duplicatedEvaders(); !twice.empty()) {
    std::cerr << "pursuit world: two processes played evader " << twice.front()
              << " during the run (agent ids must be unique): its results are not to be trusted\n";
    return 1;
  }
  return 0;
}

namespace {

// The agent's id from `--id` (a number of the scenario with that role) into `id`, left empty for `auto`;
// false after printing why the option is wrong (exit 2).
bool agentId(const AgentArgs& args, const world::Scenario& scenario, std::optional<std::uint32_t>& result) {
  const bool want_pursuer = args.role == "pursuer";
  if (args.id == "auto") {
    if ((want_pursuer ? scenario.pursuers.size() : scenario.evaders.size()) == 0) {
      std::cerr << "pursuit agent: --id auto: " << args.scenario << " has no " << args.role << "\n";
      return false;
    }
    return true;
  }
  if (args.id.empty() || args.id.size() > 10 || args.id.find_first_not_of("0123456789") != std::string::npos ||
      std::stoull(args.id) > 0xfffffffeULL) {
    std::cerr << "pursuit agent: --id '" << args.id << "': expected an agent id of the scenario or 'auto'\n";
    return false;
  }
  const auto id = static_cast<std::uint32_t>(std::stoul(args.id));
  const bool pursuer = std::any_of(scenario.pursuers.begin(), scenario.pursuers.end(), [&](auto& p) { return p.id == id; });
  const bool evader = std::any_of(scenario.evaders.begin(), scenario.evaders.end(), [&](auto& e) { return e.id == id; });
  if (!pursuer && !evader) {
    std::cerr << "pursuit agent: --id " << id << ": no agent with that id in " << args.scenario << "\n";
    return false;
  }
  if (want_pursuer != pursuer) {
    std::cerr << "pursuit agent: --role " << args.role << ": agent " << id << " is "
              << (pursuer ? "a pursuer" : "an evader") << " in " << args.scenario << "\n";
    return false;
  }
  result = id;
  return true;
}

// Messages that arrive before the agent has joined, for the node once it exists: the coalition topics and
// the states, not the heartbeats (the next one comes soon), and at most a bounded number.
void keepEarly(std::deque<dds::Delivery>& early, dds::Delivery m) {
  if (std::holds_alternative<protocol::AgentStatusMsg>(m.message)) return;
  if (early.size() >= 4096) early.pop_front();
  early.push_back(std::move(m));
}

}  // namespace

int runAgent(const AgentArgs& args) {
  auto scenario = load(args.scenario, "agent");
  if (!scenario) return kUsageError;
  std::optional<std::uint32_t> fixed_id;
  if (!agentId(args, *scenario, fixed_id)) return kUsageError;
  if (auto error = checkLiveness(args.liveness)) {
    std::cerr << "pursuit agent: " << *error << "\n";
    return kUsageError;
  }
  auto network = resolveNetworkOrSay(args.network, "agent");
  if (!network) return kUsageError;
  if (!args.secure.empty() && !fixed_id) {
    std::cerr << "pursuit agent: --secure needs a fixed --id: the certificate names the agent (DIR/agent-ID), and "
                 "--id auto learns its id only after DDS has started\n";
    return kUsageError;
  }
  auto security = securityOrSay(args.secure, fixed_id ? "agent-" + std::to_string(*fixed_id) : "", "agent");
  if (!security) return kUsageError;
  const bool pursuer = args.role == "pursuer";
  const world::Role role = pursuer ? world::Role::kPursuer : world::Role::kEvader;
  const std::uint64_t nonce = processNonce();
  const std::uint64_t digest = world::scenarioDigest(*scenario);
  const std::string label = fixed_id ? std::to_string(*fixed_id) : std::string("auto");
  dds::DdsOptions dds_options{args.domain, "pursuit agent " + label, {}, *network, *security};
  // Agents write the agent topics, pursuers the coalition topics too; never the world's (DESIGN §7).
  dds_options.writes = dds::TopicSet{}.add(protocol::Topic::kIntent).add(protocol::Topic::kStatus);
  if (pursuer)
    dds_options.writes.add(protocol::Topic::kAdvert).add(protocol::Topic::kProposal).add(protocol::Topic::kCommit);
  // Evaders read the map and the state only (and the heartbeats while they claim an id); the coalition
  // topics and the peers' heartbeats concern the pursuers, and every sample read costs a wake-up.
  dds_options.topics.add(protocol::Topic::kMap).add(protocol::Topic::kState);
  if (pursuer)
    for (protocol::Topic t : {protocol::Topic::kAdvert, protocol::Topic::kProposal, protocol::Topic::kCommit, protocol::Topic::kStatus})
      dds_options.topics.add(t);
  if (!fixed_id) dds_options.topics.add(protocol::Topic::kStatus);
  auto made = dds::makeDdsBus(dds_options);
  if (!made) {
    std::cerr << "pursuit agent: " << made.error().message << "\n";
    return 1;
  }
  dds::Bus& bus = *made.value();
  std::deque<dds::Delivery> early;
  // The world's map, with the run's configuration: the first well-formed one read. Its writer is the run's
  // world for this agent; a map of another participant goes to the node, which refuses it as a second
  // world's (and so does a malformed one).
  std::optional<dds::Delivery> map;
  auto keep = [&](dds::Delivery d) {
    const bool is_map = std::holds_alternative<protocol::GridMapMsg>(d.message);
    if (is_map && dds::wellFormed(d.message).ok() && (!map || map->sender == d.sender)) map = std::move(d);
    else keepEarly(early, std::move(d));
  };

  std::uint32_t id = 0;
  std::vector<std::uint32_t> yielded;  // `--id auto` ids this process gave up to the process that holds them
  for (;;) {  // once, unless an `--id auto` id turns out to be held by another process before the run starts
    if (fixed_id) {
      id = *fixed_id;
    } else {
      runtime::IdClaimOptions claim_options;
      claim_options.heartbeat = std::chrono::milliseconds(args.liveness.heartbeat_ms);
      claim_options.lease = std::chrono::milliseconds(args.liveness.lease_ms);
      claim_options.settle = 2 * claim_options.lease;
      runtime::IdClaim claim(*scenario, role, nonce, claim_options, dds::Clock::now());
      for (std::uint32_t given_up : yielded) claim.exclude(given_up);
      std::vector<dds::Delivery> batch;
      while (!claim.id() && claim.error().empty() && !stopRequested()) {
        batch.clear();
        bus.receiveAll(dds::Clock::now() + kPoll, batch);
        const auto now = dds::Clock::now();
        for (dds::Delivery& d : batch) {
          if (auto* st = std::get_if<protocol::AgentStatusMsg>(&d.message); st && dds::wellFormed(d.message).ok())
            claim.handle(*st, now);
          if (auto* ws = std::get_if<protocol::WorldStateMsg>(&d.message); ws && dds::wellFormed(d.message).ok())
            claim.handle(*ws);
          keep(std::move(d));
        }
        if (auto announcement = claim.poll(dds::Clock::now())) (void)bus.publish(*announcement);
      }
      if (stopRequested()) return 130;
      if (!claim.error().empty()) {
        std::cerr << "pursuit agent: " << claim.error() << "\n";
        return kUsageError;
      }
      id = *claim.id();
      spdlog::info("agent: --id auto: took {} id {} (nonce {})", args.role, id, nonce);
      std::cerr << "pursuit agent: --id auto: this process is " << args.role << " " << id << "\n";
    }

    // The world's map carries the run's configuration; until it comes, heartbeats say so to the world.
    protocol::AgentStatusMsg waiting;
    waiting.agent_id = id;
    waiting.role = static_cast<std::uint8_t>(role);
    waiting.vendor = bus.vendor().substr(0, protocol::bounds::kVendorName);
    waiting.nonce = nonce;
    waiting.stage = protocol::AgentStage::kWaitingForWorld;
    waiting.scenario_digest = digest;
    const auto heartbeat = std::chrono::milliseconds(args.liveness.heartbeat_ms);
    const auto began = dds::Clock::now();
    auto next_heartbeat = began, next_note = began + std::chrono::seconds(10);
    // DESIGN §7: no map within --startup-ms, or then no world state for --world-timeout-ms: the agent exits
    // 3, so that a supervisor restarts it. The start-up allowance is the world's own: discovering 50 peers
    // takes a 2-core host longer than the world's death is allowed to go unnoticed.
    const auto world_timeout = std::chrono::milliseconds(args.world_timeout_ms);
    const auto startup = std::chrono::milliseconds(args.startup_ms);
    auto last_world = began;
    const auto worldGone = [&](dds::Clock::time_point now) {
      return world_timeout.count() > 0 && now - last_world > world_timeout;
    };
    std::vector<dds::Delivery> batch;  // every sample pending at a wake-up
    while (!map && !stopRequested()) {
      batch.clear();
      bus.receiveAll(dds::Clock::now() + kPoll, batch);
      for (dds::Delivery& d : batch) keep(std::move(d));
      const auto now = dds::Clock::now();
      if (!map && startup.count() > 0 && now - began > startup) {
        std::cerr << "pursuit agent " << id << ": no world map for " << secondsText(args.startup_ms)
                  << " on domain " << args.domain << " (no world runs there, or this host cannot reach it; see the "
                  << "README, 'Run across machines'"
                  << (args.secure.empty() ? ""
                                          : "; with --secure, also a world that refuses this agent's certificate, "
                                            "one of another identity CA, or of the other DDS vendor: "
                                            "docs/security.md")
                  << "): exiting with status " << kExitNoWorld
                  << " so that a supervisor can restart it\n";
        return kExitNoWorld;
      }
      if (now >= next_heartbeat) {
        (void)bus.publish(waiting);
        next_heartbeat = now + heartbeat;
      }
      if (now >= next_note) {
        spdlog::warn("agent {}: no world heard on domain {} for {} s (is it started? can this host reach it? see the "
                     "README, 'Run across machines')", id, args.domain,
                     std::chrono::duration_cast<std::chrono::seconds>(now - began).count());
        next_note = now + std::chrono::seconds(10);
      }
    }
    if (stopRequested()) return 130;
    const auto& world_map = std::get<protocol::GridMapMsg>(map->message);
    auto settings = runtime::settingsFromWorld(*scenario, world_map, args.seed, args.coalition, args.planner);
    if (!settings) {
      std::cerr << "pursuit agent " << id << ": refusing to join the run: " << settings.error().message << "\n";
      waiting.stage = protocol::AgentStage::kRefused;  // so that the world's report names this agent and why
      for (int i = 0; i < 5 && !stopRequested(); ++i) {  // best effort: five heartbeats, a heartbeat apart
        (void)bus.publish(waiting);
        const auto next = dds::Clock::now() + heartbeat;
        while (dds::Clock::now() < next) bus.receive(next);
      }
      return kUsageError;
    }
    for (const std::string& note : settings.value().notes) spdlog::warn("agent {}: {}", id, note);
    scenario->planner.kind = settings.value().planner;

    runtime::AgentNodeOptions options;
    options.heartbeat = heartbeat;
    options.lease = std::chrono::milliseconds(args.liveness.lease_ms);
    options.coalition = settings.value().coalition;
    options.seed = settings.value().seed;
    options.nonce = nonce;
    options.scenario_digest = digest;
    runtime::AgentNode node(*scenario, id, options, bus);
    const auto crash_epoch = pursuer ? crashInAgreementEpoch() : std::nullopt;
    const auto crashIfDue = [&] {  // test-only fault injection, see crashInAgreementEpoch()
      if (!crash_epoch || node.agreementPhase() != coordinator::AgreementPhase::kAdvertised ||
          node.agreementEpoch() != *crash_epoch)
        return;
      std::cerr << "pursuit agent " << id << ": PURSUIT_FAULT_CRASH_IN_AGREEMENT=" << *crash_epoch
                << ": advertised, killing itself before its proposal (test-only fault injection)" << std::endl;
      bus.flush(std::chrono::milliseconds(500));  // the advert is out, the proposal never will be
      std::raise(SIGKILL);
    };
    last_world = dds::Clock::now();
    node.handle(*map, last_world);
    for (const dds::Delivery& m : early) {
      node.handle(m, dds::Clock::now());
      crashIfDue();
    }
    early.clear();
    while (!node.finished() && !node.failed() && !stopRequested()) {
      batch.clear();
      bus.receiveAll(dds::Clock::now() + kPoll, batch);
      const auto now = dds::Clock::now();
      for (const dds::Delivery& m : batch) {
        if (node.fromRunsWorld(m)) last_world = now;  // a stranger's states do not keep a dead world alive
        node.handle(m, now);
        crashIfDue();  // after each message: the next one might be the last advert the proposal waits for
      }
      node.tick(dds::Clock::now());
      crashIfDue();
      if (!node.finished() && worldGone(dds::Clock::now())) {
        std::cerr << "pursuit agent " << id << ": no world state for " << secondsText(args.world_timeout_ms)
                  << " (the world stopped, or this host lost its way to it): exiting with status " << kExitNoWorld
                  << " so that a supervisor can restart it\n";
        return kExitNoWorld;
      }
    }
    if (node.failed() && !fixed_id && node.yieldedIdBeforeStart()) {
      // Two claimers that had not yet discovered each other took the same id; the lower nonce keeps it.
      spdlog::warn("agent: --id auto: {} id {} is held by another process (a lower nonce): claiming another",
                   args.role, id);
      std::cerr << "pursuit agent: --id auto: " << args.role << " " << id
                << " is held by another process (found after the claim): claiming another id\n";
      yielded.push_back(id);
      continue;
    }
    bus.flush(std::chrono::milliseconds(1000));
    node.flushRefusals();
    if (node.failed()) {
      std::cerr << "pursuit agent " << id << ": " << node.failure() << "\n";
      return 1;
    }
    return stopRequested() ? 130 : 0;
  }
}

}  // namespace pursuit::cli
