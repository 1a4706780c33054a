#include "pursuit/cli/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <string>
#include <vector>

#include "pursuit/agents/situation_cache.hpp"
#include "pursuit/coordinator/epoch_cache.hpp"
#include "pursuit/dds/memory_bus.hpp"
#include "pursuit/protocol/messages.hpp"
#include "pursuit/runtime/agent_node.hpp"
#include "pursuit/runtime/world_server.hpp"
#include "pursuit/world/geodesic.hpp"

namespace pursuit::cli {
namespace {
constexpr int kPrecomputedCells = 16384;  // up to 128×128: every distance field at start, 512 MiB at most
}  // namespace

struct Simulator::State {
  State(const world::Scenario& s, const SimOptions& o, std::ostream* trace)
      : scenario(s), distances(scenario.grid) {
    if (scenario.grid.cellCount() <= kPrecomputedCells) distances.precomputeAll();
    dds::TopicSet agent_topics;
    for (protocol::Topic t : {protocol::Topic::kMap, protocol::Topic::kState, protocol::Topic::kAdvert,
                              protocol::Topic::kProposal, protocol::Topic::kCommit})
      agent_topics.add(t);
    dds::TopicSet world_topics;
    world_topics.add(protocol::Topic::kIntent).add(protocol::Topic::kCommit);
    runtime::AgentNodeOptions agent_options;
    agent_options.coalition = o.coalition;
    agent_options.seed = o.seed;
    agent_options.heartbeats = false;
    agent_options.shared = &distances;
    agent_options.games = &games;
    agent_options.epochs = &epochs;
    agent_options.situations = &situations;
    for (const auto& p : scenario.pursuers) addAgent(p.id, agent_topics, agent_options);
    for (const auto& e : scenario.evaders) addAgent(e.id, agent_topics, agent_options);
    runtime::WorldOptions world_options;
    world_options.episodes = o.episodes == 0 ? std::numeric_limits<std::uint32_t>::max() : o.episodes;
    world_options.seed = o.seed;
    world_options.random_spawn = o.random_spawn;
    world_options.coalition = o.coalition;
    world_options.use_leases = false;
    world_bus = hub.connect(world_topics);
    world = std::make_unique<runtime::WorldServer>(scenario, world_options, *world_bus, trace);
    world->start(kNow);
  }

  void addAgent(std::uint32_t id, dds::TopicSet topics, const runtime::AgentNodeOptions& options) {
    buses.push_back(hub.connect(topics));
    nodes.push_back(std::make_unique<runtime::AgentNode>(scenario, id, options, *buses.back()));
  }

  // Delivers queued messages, node after node (a deterministic order), until `episodes` episodes are
  // over or nothing is left to deliver.
  void pump(std::size_t episodes) {
    bool progress = true;
    while (progress && world->result().episodes.size() < episodes) {
      progress = false;
      for (std::size_t k = 0; k < nodes.size(); ++k) {
        auto m = buses[k]->receive(kNow);
        if (!m) continue;
        // A node's batch that holds a coalition message counts as the agreement's time (two clock reads
        // per batch, not per message).
        const auto start = std::chrono::steady_clock::now();
        bool coalition = false;
        do {
          const protocol::Topic topic = protocol::topicOf(m->message);
          coalition = coalition || topic == protocol::Topic::kAdvert || topic == protocol::Topic::kProposal ||
                      topic == protocol::Topic::kCommit;
          nodes[k]->handle(*m, kNow);
        } while ((m = buses[k]->receive(kNow)));
        if (coalition) {
          const auto spent = std::chrono::steady_clock::now() - start;
          agreement += spent;
          epoch_agreement += spent;
        }
        if (world->result().epochs.size() != timing.epochs) {  // an agreement was decided
          timing.epochs = world->result().epochs.size();
          timing.max_epoch_agreement_seconds = std::max(
              timing.max_epoch_agreement_seconds, std::chrono::duration<double>(epoch_agreement).count());
          epoch_agreement = {};
        }
        progress = true;
      }
      while (world->result().episodes.size() < episodes) {
        auto m = world_bus->receive(kNow);
        if (!m) break;
        if (protocol::topicOf(m->message) == protocol::Topic::kIntent) ++timing.agent_steps;
        world->handle(*m, kNow);
        progress = true;
      }
    }
  }

  static constexpr dds::Clock::time_point kNow{};  // no wall clock in process: nothing times out

  world::Scenario scenario;
  world::GeodesicDistances distances;
  runtime::GameCache games;
  coordinator::EpochCache epochs;
  agents::SituationCache situations;
  dds::MemoryBusHub hub;
  std::vector<std::unique_ptr<dds::Bus>> buses;
  std::vector<std::unique_ptr<runtime::AgentNode>> nodes;
  std::unique_ptr<dds::Bus> world_bus;
  std::unique_ptr<runtime::WorldServer> world;
  SimTiming timing;
  std::chrono::steady_clock::duration agreement{};
  std::chrono::steady_clock::duration epoch_agreement{};  // since the last decided epoch
};

Simulator::Simulator(const world::Scenario& scenario, const SimOptions& options, std::ostream* trace)
    : state_(std::make_unique<State>(scenario, options, trace)) {}
Simulator::~Simulator() = default;

Status Simulator::playEpisode() {
  const std::size_t before = state_->world->result().episodes.size();
  const auto start = std::chrono::steady_clock::now();
  state_->pump(before + 1);
  SimTiming& t = state_->timing;
  t.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  t.agreement_seconds = std::chrono::duration<double>(state_->agreement).count();
  if (state_->world->result().episodes.size() > before)
    t.ticks += state_->world->result().episodes.back().ticks;
  if (state_->world->result().episodes.size() == before)
    return Error{
        "scenario '" + state_->scenario.name + "': episode " + std::to_string(before + 1) +
        " stalled at tick " + std::to_string(state_->world->currentTick()) +
        ": the world waits for a message no agent sends (one over a wire bound, such as a coalition of more "
        "than " +
        std::to_string(protocol::bounds::kMembers) + " pursuers, is refused)"};
  return {};
}

const RunResult& Simulator::result() const { return state_->world->result(); }
const SimTiming& Simulator::timing() const { return state_->timing; }

Result<RunResult> runSimulation(const world::Scenario& scenario, const SimOptions& options,
                                std::ostream* trace) {
  Simulator simulator(scenario, options, trace);
  for (std::uint32_t e = 1; e <= options.episodes; ++e)
    if (Status played = simulator.playEpisode(); !played) return played.error();
  return simulator.result();
}

}  // namespace pursuit::cli
