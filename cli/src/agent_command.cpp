// `pursuit agent` (DESIGN §7): one agent as a DDS process. Its steps: take an id (given, or claimed with
// `--id auto`), wait for the world's map, take the run's settings from it, play until the run is over; an
// `--id auto` id found held by another process before the run starts is given up and another one claimed.
// Main thread.
#include <spdlog/spdlog.h>

#include <csignal>
#include <cstdlib>
#include <deque>
#include <iostream>
#include <random>

#include "command_support.hpp"
#include "pursuit/cli/process_commands.hpp"
#include "pursuit/dds/dds_bus.hpp"
#include "pursuit/dds/validate.hpp"
#include "pursuit/runtime/agent_node.hpp"
#include "pursuit/runtime/joining.hpp"
#include "pursuit/world/scenario_description.hpp"

namespace pursuit::cli {
namespace {

// The exit status of a step that ends the process; nullopt: the process goes on.
using Exit = std::optional<int>;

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

// The agent's id from `--id` (a number of the scenario with that role), nullopt for `auto`; an Error
// saying why the option is wrong (exit 2).
Result<std::optional<std::uint32_t>> agentIdOf(const AgentArgs& args, const world::Scenario& scenario) {
  const bool want_pursuer = args.role == "pursuer";
  if (args.id == "auto") {
    if ((want_pursuer ? scenario.pursuers.size() : scenario.evaders.size()) == 0)
      return Error{"--id auto: " + args.scenario + " has no " + args.role};
    return std::optional<std::uint32_t>{};
  }
  if (args.id.empty() || args.id.size() > 10 ||
      args.id.find_first_not_of("0123456789") != std::string::npos || std::stoull(args.id) > 0xfffffffeULL)
    return Error{"--id '" + args.id + "': expected an agent id of the scenario or 'auto'"};
  const auto id = static_cast<std::uint32_t>(std::stoul(args.id));
  const bool pursuer =
      std::any_of(scenario.pursuers.begin(), scenario.pursuers.end(), [&](auto& p) { return p.id == id; });
  const bool evader =
      std::any_of(scenario.evaders.begin(), scenario.evaders.end(), [&](auto& e) { return e.id == id; });
  if (!pursuer && !evader)
    return Error{"--id " + std::to_string(id) + ": no agent with that id in " + args.scenario};
  if (want_pursuer != pursuer)
    return Error{"--role " + args.role + ": agent " + std::to_string(id) + " is " +
                 (pursuer ? "a pursuer" : "an evader") + " in " + args.scenario};
  return std::optional<std::uint32_t>{id};
}

// The agent's participant: it writes the agent topics, a pursuer the coalition topics too, never the world's
// (DESIGN §7). An evader reads the map and the state only (and the heartbeats while it claims an id); the
// coalition topics and the peers' heartbeats concern the pursuers, and every sample read costs a wake-up.
dds::DdsOptions agentDdsOptions(const AgentArgs& args, std::optional<std::uint32_t> fixed_id,
                                const dds::NetworkConfig& network, const dds::SecurityFiles& security) {
  const bool pursuer = args.role == "pursuer";
  const std::string label = fixed_id ? std::to_string(*fixed_id) : std::string("auto");
  dds::DdsOptions dds_options{args.domain, "pursuit agent " + label, {}, network, security};
  dds_options.writes = dds::TopicSet{}.add(protocol::Topic::kIntent).add(protocol::Topic::kStatus);
  if (pursuer)
    dds_options.writes.add(protocol::Topic::kAdvert)
        .add(protocol::Topic::kProposal)
        .add(protocol::Topic::kCommit);
  dds_options.topics.add(protocol::Topic::kMap).add(protocol::Topic::kState);
  if (pursuer)
    for (protocol::Topic t : {protocol::Topic::kAdvert, protocol::Topic::kProposal, protocol::Topic::kCommit,
                              protocol::Topic::kStatus})
      dds_options.topics.add(t);
  if (!fixed_id) dds_options.topics.add(protocol::Topic::kStatus);
  return dds_options;
}

// Test-only fault injection, see crashInAgreementEpoch(): read once per node, checked after every step of it.
class CrashInjection {
 public:
  explicit CrashInjection(bool pursuer) : epoch_(pursuer ? crashInAgreementEpoch() : std::nullopt) {}

  void crashIfDue(const runtime::AgentNode& node, dds::Bus& bus, std::uint32_t id) const {
    if (!epoch_ || node.agreementPhase() != coordinator::AgreementPhase::kAdvertised ||
        node.agreementEpoch() != *epoch_)
      return;
    std::cerr << "pursuit agent " << id << ": PURSUIT_FAULT_CRASH_IN_AGREEMENT=" << *epoch_
              << ": advertised, killing itself before its proposal (test-only fault injection)" << std::endl;
    bus.flush(std::chrono::milliseconds(500));  // the advert is out, the proposal never will be
    std::raise(SIGKILL);
  }

 private:
  std::optional<std::uint32_t> epoch_;
};

// The agent process once its participant exists: the steps of `pursuit agent`, with its messages and exit
// statuses (README "Commands").
class AgentProcess {
 public:
  AgentProcess(const AgentArgs& args, world::Scenario& scenario, std::optional<std::uint32_t> fixed_id,
               dds::Bus& bus, std::uint64_t nonce)
      : args_(args),
        scenario_(scenario),
        fixed_id_(fixed_id),
        bus_(bus),
        nonce_(nonce),
        digest_(world::scenarioDigest(scenario)),
        role_(args.role == "pursuer" ? world::Role::kPursuer : world::Role::kEvader),
        heartbeat_(args.liveness.heartbeat_ms) {}

  int run() {
    // Once, unless an `--id auto` id turns out to be held by another process before the run starts.
    for (;;) {
      if (Exit exit = takeId()) return *exit;
      if (Exit exit = awaitMap()) return *exit;
      const auto& world_map = std::get<protocol::GridMapMsg>(*map_->message);
      auto settings =
          runtime::settingsFromWorld(scenario_, world_map, args_.seed, args_.coalition, args_.planner);
      if (!settings) return refuseToJoin(settings.error());
      if (Exit exit = play(settings.value())) return *exit;
      yielded_.push_back(id_);
    }
  }

 private:
  // Messages read before the node exists, for it: the world's map (the first well-formed one; its writer is
  // the run's world for this agent, a map of another participant goes to the node, which refuses it as a
  // second world's, and so does a malformed one), then the coalition topics and the states, not the
  // heartbeats (the next one comes soon), and at most a bounded number.
  void keep(dds::Delivery d) {
    const bool is_map = std::holds_alternative<protocol::GridMapMsg>(*d.message);
    if (is_map && dds::wellFormed(d.message).ok() && (!map_ || map_->sender == d.sender)) {
      map_ = std::move(d);
      return;
    }
    if (std::holds_alternative<protocol::AgentStatusMsg>(*d.message)) return;
    if (early_.size() >= 4096) early_.pop_front();
    early_.push_back(std::move(d));
  }

  // The id: the one given, or with `--id auto` a free one of the role (IdClaim), none of those yielded.
  Exit takeId() {
    if (fixed_id_) {
      id_ = *fixed_id_;
      return std::nullopt;
    }
    runtime::IdClaimOptions claim_options;
    claim_options.heartbeat = heartbeat_;
    claim_options.lease = std::chrono::milliseconds(args_.liveness.lease_ms);
    claim_options.settle = 2 * claim_options.lease;
    runtime::IdClaim claim(scenario_, role_, nonce_, claim_options, dds::Clock::now());
    for (std::uint32_t given_up : yielded_) claim.exclude(given_up);
    std::vector<dds::Delivery> batch;
    while (!claim.id() && claim.error().empty() && !stopRequested()) {
      batch.clear();
      bus_.receiveAll(dds::Clock::now() + kPoll, batch);
      const auto now = dds::Clock::now();
      for (dds::Delivery& d : batch) {
        if (auto* st = std::get_if<protocol::AgentStatusMsg>(&*d.message);
            st && dds::wellFormed(d.message).ok())
          claim.handle(*st, now);
        if (auto* ws = std::get_if<protocol::WorldStateMsg>(&*d.message);
            ws && dds::wellFormed(d.message).ok())
          claim.handle(*ws);
        keep(std::move(d));
      }
      if (auto announcement = claim.poll(dds::Clock::now())) (void)bus_.publish(*announcement);
    }
    if (stopRequested()) return 130;
    if (!claim.error().empty()) {
      std::cerr << "pursuit agent: " << claim.error() << "\n";
      return kUsageError;
    }
    id_ = *claim.id();
    spdlog::info("agent: --id auto: took {} id {} (nonce {})", args_.role, id_, nonce_);
    std::cerr << "pursuit agent: --id auto: this process is " << args_.role << " " << id_ << "\n";
    return std::nullopt;
  }

  // What this agent says of itself before it joins the run.
  protocol::AgentStatusMsg status(protocol::AgentStage stage) const {
    protocol::AgentStatusMsg m;
    m.agent_id = id_;
    m.role = static_cast<std::uint8_t>(role_);
    m.vendor = bus_.vendor().substr(0, protocol::bounds::kVendorName);
    m.nonce = nonce_;
    m.stage = stage;
    m.scenario_digest = digest_;
    return m;
  }

  // The world's map carries the run's configuration; until it comes, heartbeats say so to the world.
  // DESIGN §7: no map within --startup-ms: the agent exits 3, so that a supervisor restarts it. The start-up
  // allowance is the world's own: discovering 50 peers takes a 2-core host longer than the world's death is
  // allowed to go unnoticed.
  Exit awaitMap() {
    const protocol::AgentStatusMsg waiting = status(protocol::AgentStage::kWaitingForWorld);
    const auto began = dds::Clock::now();
    auto next_heartbeat = began, next_note = began + std::chrono::seconds(10);
    const auto startup = std::chrono::milliseconds(args_.startup_ms);
    std::vector<dds::Delivery> batch;  // every sample pending at a wake-up
    while (!map_ && !stopRequested()) {
      batch.clear();
      bus_.receiveAll(dds::Clock::now() + kPoll, batch);
      for (dds::Delivery& d : batch) keep(std::move(d));
      const auto now = dds::Clock::now();
      if (!map_ && startup.count() > 0 && now - began > startup) {
        std::cerr << "pursuit agent " << id_ << ": no world map for " << secondsText(args_.startup_ms)
                  << " on domain " << args_.domain
                  << " (no world runs there, or this host cannot reach it; see the "
                  << "README, 'Run across machines'"
                  << (args_.secure.empty()
                          ? ""
                          : "; with --secure, also a world that refuses this agent's certificate, "
                            "one of another identity CA, or of the other DDS vendor: "
                            "docs/security.md")
                  << "): exiting with status " << kExitNoWorld << " so that a supervisor can restart it\n";
        return kExitNoWorld;
      }
      if (now >= next_heartbeat) {
        (void)bus_.publish(waiting);
        next_heartbeat = now + heartbeat_;
      }
      if (now >= next_note) {
        spdlog::warn(
            "agent {}: no world heard on domain {} for {} s (is it started? can this host reach it? see the "
            "README, 'Run across machines')",
            id_, args_.domain, std::chrono::duration_cast<std::chrono::seconds>(now - began).count());
        next_note = now + std::chrono::seconds(10);
      }
    }
    if (stopRequested()) return 130;
    return std::nullopt;
  }

  // The world runs another scenario or other settings: say why, here and (best effort: five heartbeats, a
  // heartbeat apart) to the world, so that its report names this agent and why.
  int refuseToJoin(const Error& why) {
    std::cerr << "pursuit agent " << id_ << ": refusing to join the run: " << why.message << "\n";
    const protocol::AgentStatusMsg refused = status(protocol::AgentStage::kRefused);
    for (int i = 0; i < 5 && !stopRequested(); ++i) {
      (void)bus_.publish(refused);
      const auto next = dds::Clock::now() + heartbeat_;
      while (dds::Clock::now() < next) bus_.receive(next);
    }
    return kUsageError;
  }

  // Plays the run with the world's settings; nullopt when the id turned out to be another process's before
  // the run started (`--id auto`: claim another one).
  Exit play(const runtime::RunSettings& settings) {
    for (const std::string& note : settings.notes) spdlog::warn("agent {}: {}", id_, note);
    scenario_.planner.kind = settings.planner;
    runtime::AgentNodeOptions options;
    options.heartbeat = heartbeat_;
    options.lease = std::chrono::milliseconds(args_.liveness.lease_ms);
    options.coalition = settings.coalition;
    options.seed = settings.seed;
    options.nonce = nonce_;
    options.scenario_digest = digest_;
    runtime::AgentNode node(scenario_, id_, options, bus_);
    const CrashInjection crash(role_ == world::Role::kPursuer);
    const auto joined = dds::Clock::now();
    node.handle(*map_, joined);
    for (const dds::Delivery& m : early_) {
      node.handle(m, dds::Clock::now());
      crash.crashIfDue(node, bus_, id_);
    }
    early_.clear();
    if (Exit exit = drive(node, crash, joined)) return exit;
    return finish(node);
  }

  // The node's loop until the run is over, the node fails or a stop is requested. DESIGN §7: no world state
  // for --world-timeout-ms: the agent exits 3, so that a supervisor restarts it.
  Exit drive(runtime::AgentNode& node, const CrashInjection& crash, dds::Clock::time_point joined) {
    const auto world_timeout = std::chrono::milliseconds(args_.world_timeout_ms);
    auto last_world = joined;
    std::vector<dds::Delivery> batch;  // every sample pending at a wake-up
    while (!node.finished() && !node.failed() && !stopRequested()) {
      batch.clear();
      bus_.receiveAll(dds::Clock::now() + kPoll, batch);
      const auto now = dds::Clock::now();
      for (const dds::Delivery& m : batch) {
        if (node.fromRunsWorld(m)) last_world = now;  // a stranger's states do not keep a dead world alive
        node.handle(m, now);
        crash.crashIfDue(node, bus_,
                         id_);  // after each message: the next one might be the last advert awaited
      }
      node.tick(dds::Clock::now());
      crash.crashIfDue(node, bus_, id_);
      if (!node.finished() && world_timeout.count() > 0 && dds::Clock::now() - last_world > world_timeout) {
        std::cerr << "pursuit agent " << id_ << ": no world state for " << secondsText(args_.world_timeout_ms)
                  << " (the world stopped, or this host lost its way to it): exiting with status "
                  << kExitNoWorld << " so that a supervisor can restart it\n";
        return kExitNoWorld;
      }
    }
    return std::nullopt;
  }

  // The exit policy once the node's loop ended; nullopt: claim another id (see play()).
  Exit finish(runtime::AgentNode& node) {
    if (node.failed() && !fixed_id_ && node.yieldedIdBeforeStart()) {
      // Two claimers that had not yet discovered each other took the same id; the lower nonce keeps it.
      spdlog::warn("agent: --id auto: {} id {} is held by another process (a lower nonce): claiming another",
                   args_.role, id_);
      std::cerr << "pursuit agent: --id auto: " << args_.role << " " << id_
                << " is held by another process (found after the claim): claiming another id\n";
      return std::nullopt;
    }
    bus_.flush(std::chrono::milliseconds(1000));
    node.flushRefusals();
    if (node.failed()) {
      std::cerr << "pursuit agent " << id_ << ": " << node.failure() << "\n";
      return 1;
    }
    return stopRequested() ? 130 : 0;
  }

  const AgentArgs& args_;
  world::Scenario& scenario_;  // its planner becomes the world's
  const std::optional<std::uint32_t> fixed_id_;
  dds::Bus& bus_;
  const std::uint64_t nonce_;
  const std::uint64_t digest_;  // world::scenarioDigest of the scenario as read
  const world::Role role_;
  const std::chrono::milliseconds heartbeat_;
  std::deque<dds::Delivery> early_;
  std::optional<dds::Delivery> map_;
  std::uint32_t id_ = 0;
  std::vector<std::uint32_t> yielded_;  // `--id auto` ids this process gave up to the process that holds them
};

}  // namespace

int runAgent(const AgentArgs& args) {
  auto scenario = scenarioOrSay(args.scenario, "agent");
  if (!scenario) return kUsageError;
  auto fixed_id = agentIdOf(args, *scenario);
  if (!fixed_id) {
    std::cerr << "pursuit agent: " << fixed_id.error().message << "\n";
    return kUsageError;
  }
  if (auto liveness = checkLiveness(args.liveness); !liveness) {
    std::cerr << "pursuit agent: " << liveness.error().message << "\n";
    return kUsageError;
  }
  auto network = resolveNetworkOrSay(args.network, "agent");
  if (!network) return kUsageError;
  const std::optional<std::uint32_t> id = fixed_id.value();
  if (!args.secure.empty() && !id) {
    std::cerr
        << "pursuit agent: --secure needs a fixed --id: the certificate names the agent (DIR/agent-ID), and "
           "--id auto learns its id only after DDS has started\n";
    return kUsageError;
  }
  auto security = securityOrSay(args.secure, id ? "agent-" + std::to_string(*id) : "", "agent");
  if (!security) return kUsageError;
  const std::uint64_t nonce = processNonce();
  auto made = dds::makeDdsBus(agentDdsOptions(args, id, *network, *security));
  if (!made) {
    std::cerr << "pursuit agent: " << made.error().message << "\n";
    return 1;
  }
  return AgentProcess(args, *scenario, id, *made.value(), nonce).run();
}

}  // namespace pursuit::cli
