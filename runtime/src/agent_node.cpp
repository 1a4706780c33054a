// AgentNode (agent_node.hpp): the intake common to both roles (the world's map and states, heartbeats, an
// id played twice) over its AgentRole (agent_roles.hpp), and GameCache. One thread drives a node.
#include "pursuit/runtime/agent_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cassert>
#include <cstdint>
#include <map>
#include <optional>
#include <set>

#include "agent_roles.hpp"
#include "pursuit/coordinator/agreement.hpp"
#include "pursuit/dds/validate.hpp"

namespace pursuit::runtime {

using dds::Clock;
using world::Role;

namespace {
// Heartbeats from another process under an agent's own id before the two settle who keeps it.
constexpr int kRivalHeartbeats = 3;

std::unique_ptr<AgentRole> roleOf(AgentCore& core) {
  for (const auto& p : core.scenario.pursuers)
    if (p.id == core.id) return makePursuerRole(core);
  for (const auto& e : core.scenario.evaders)
    if (e.id == core.id) return makeEvaderRole(core, e);
  assert(false && "AgentNode: the id is no agent of the scenario");
  return nullptr;
}
}  // namespace

// The intake common to both roles: the world's map and states, the intents' bookkeeping, the heartbeats
// and the settling of an id played by two processes; the role does the rest.
struct AgentNode::State {
  State(const world::Scenario& sc, std::uint32_t i, AgentNodeOptions o, dds::Bus& b)
      : core(sc, i, std::move(o), b), role(roleOf(core)), pursuer(core.isPursuer(i)) {}

  AgentCore core;
  std::unique_ptr<AgentRole> role;
  bool pursuer;  // the role's kind, for the heartbeats and the failure messages

  std::int64_t last_tick = -1;  // the last state answered (or waiting to be)
  bool done = false;
  std::string failure;  // set once: the map is not the scenario's, another process plays this id
  bool yielded_before_start = false;          // the id went to another process before any world state came
  std::map<std::uint64_t, int> rivals_heard;  // heartbeats of other processes heard under this id, by nonce
  std::optional<dds::Sender> world;           // the run's world: the writer of the first map or state read
  std::uint64_t heartbeats_sent = 0;
  Clock::time_point started_at = Clock::time_point::max();  // the first world state
  Clock::time_point last_state{};                           // the last world state received
  bool on_grid = false;                                     // in the last world state

  void onState(const protocol::WorldStateMsg& m, Clock::time_point now) {
    if (m.phase == protocol::Phase::kRefused) {
      if (failure.empty()) {
        failure =
            "the world refused to start the run: not every agent reached every other (its log names them)";
        if (pursuer)
          failure += "; this pursuer hears " + std::to_string(role->livePeers().size()) + " of its " +
                     std::to_string(core.scenario.pursuers.size() - 1) + " peers";
      }
      return;
    }
    if (started_at == Clock::time_point::max()) started_at = now;
    if (m.phase == protocol::Phase::kRunOver) {
      role->endRole();
      done = true;
      return;
    }
    if (m.episode < core.episode ||
        (m.episode == core.episode && static_cast<std::int64_t>(m.tick) <= last_tick))
      return;
    if (m.episode != core.episode)
      spdlog::info("agent {}: episode {} (tick {}, task epoch {})", core.id, m.episode, m.tick, m.task_epoch);
    const world::Game& game = core.gameOf(m);
    if (m.episode != core.episode) {  // a new episode: skills, learning and Tying carry over
      core.episode = m.episode;
      core.acted = false;
      role->startEpisode(core.episode);
    }
    const WorldReport report =
        role->observe(m, game, core.acted && static_cast<std::int64_t>(m.tick) == last_tick + 1);
    core.acted = false;
    last_tick = m.tick;
    last_state = now;
    on_grid = std::any_of(m.agents.begin(), m.agents.end(), [&](auto& a) { return a.agent_id == core.id; });
    if (!on_grid) return;  // captured, or lost by the world: nothing to answer until the next episode
    if (m.phase == protocol::Phase::kEpisodeOver) {
      role->endRole();
      core.sendIntent(m.tick, world::Action::kStay, role->group(), report, now);
      return;
    }
    role->answer(m, game, report, now);
  }

  void onMap(const protocol::GridMapMsg& m) {
    const world::Scenario& sc = core.scenario;
    if (m.width != sc.grid.width() || m.height != sc.grid.height() || m.cells != sc.grid.cells()) {
      if (failure.empty()) {
        failure = "the world's map (" + std::to_string(m.width) + "x" + std::to_string(m.height) +
                  ") is not the one of scenario '" + sc.name + "'";
        spdlog::error("agent {}: {}", core.id, failure);
      }
    }
  }

  // Another process heartbeats under this agent's id: of the two, the one with the lower nonce stays
  // (the same rule on both sides, so exactly one of them stops). A real agent has a non-zero nonce and
  // heartbeats steadily: a stray sample (or a forged one without a nonce) stops nobody.
  void onRival(const protocol::AgentStatusMsg& m) {
    const std::uint64_t nonce = core.options.nonce;
    if (m.nonce == nonce || m.stage == protocol::AgentStage::kClaiming) return;
    if (m.nonce == 0) return core.refuse("a heartbeat under this agent's id without a nonce", "nonce 0");
    if (++rivals_heard[m.nonce] != kRivalHeartbeats) return;
    if (m.nonce < nonce) {
      if (failure.empty()) {
        failure = "another process plays agent " + std::to_string(core.id) + " (nonce " +
                  std::to_string(m.nonce) + " < this one's " + std::to_string(nonce) +
                  "): agent ids must be unique, this one stops";
        yielded_before_start = started_at == Clock::time_point::max();
      }
      spdlog::error("agent {}: {}", core.id, failure);
    } else {
      spdlog::error("agent {}: another process also plays agent {} (nonce {} > this one's {}); it will stop",
                    core.id, core.id, m.nonce, nonce);
    }
  }

  // Heartbeats only after silence (DESIGN §5): when this agent wrote nothing its readers read for a
  // heartbeat period and no world state flows (before the run, while the world waits for others, or when
  // it is off the grid and so sends no intents).
  void heartbeat(Clock::time_point now) {
    const auto period = core.options.heartbeat;
    const bool state_flows = last_state != Clock::time_point{} && now - last_state < period;
    const bool quiet_to_peers = now - core.last_peer_write >= period;
    const bool quiet_to_world = now - core.last_write >= period;
    const bool due = ((pursuer && quiet_to_peers) || quiet_to_world) && (!state_flows || !on_grid);
    if (!due) return;
    const coordinator::Agreement* agreement = role->agreement();
    const std::set<std::uint32_t>& live = role->livePeers();
    protocol::AgentStatusMsg m;
    m.agent_id = core.id;
    m.role = static_cast<std::uint8_t>(pursuer ? Role::kPursuer : Role::kEvader);
    m.episode = core.episode;
    m.tick = static_cast<std::uint32_t>(std::max<std::int64_t>(0, last_tick));
    m.epoch = agreement ? agreement->epoch() : 0;
    m.committed = agreement && agreement->decision().has_value();
    m.vendor = core.bus.vendor().substr(0, protocol::bounds::kVendorName);
    m.peers = static_cast<std::uint32_t>(live.size());
    m.nonce = core.options.nonce;
    m.stage = protocol::AgentStage::kJoined;
    m.scenario_digest = core.options.scenario_digest;
    m.seed = core.options.seed;
    m.heard.assign(live.begin(), live.end());
    (void)core.bus.publish(m);
    ++heartbeats_sent;
    core.last_peer_write = core.last_write = now;
  }
};

const world::Game& GameCache::gameOf(const world::Scenario& scenario, const protocol::WorldStateMsg& m) {
  if (game_ && m.episode == episode_ && m.tick == tick_ && m.digest == digest_) return *game_;
  std::vector<world::Agent> agents;
  for (const auto& p : scenario.pursuers) agents.push_back({p.id, Role::kPursuer, {0, 0}, false});
  for (const auto& e : scenario.evaders) agents.push_back({e.id, Role::kEvader, {0, 0}, false});
  std::sort(agents.begin(), agents.end(), [](auto& a, auto& b) { return a.id < b.id; });
  for (const auto& pose : m.agents) {
    auto it = std::lower_bound(agents.begin(), agents.end(), pose.agent_id,
                               [](auto& a, std::uint32_t v) { return a.id < v; });
    if (it == agents.end() || it->id != pose.agent_id) continue;
    it->pos = {pose.x, pose.y};
    it->active = true;
  }
  game_ = std::make_unique<world::Game>(scenario.grid, std::move(agents));
  scratch_.clear();
  for (const world::Agent& a : game_->agents())
    if (a.role == Role::kPursuer && a.active) scratch_.push_back(a.id);
  if (scratch_ != pursuers_ || version_ == 0) {
    pursuers_.swap(scratch_);
    ++version_;
  }
  episode_ = m.episode;
  tick_ = m.tick;
  digest_ = m.digest;
  return *game_;
}

AgentNode::AgentNode(const world::Scenario& scenario, std::uint32_t id, AgentNodeOptions options,
                     dds::Bus& bus)
    : s_(std::make_unique<State>(scenario, id, std::move(options), bus)) {}
AgentNode::~AgentNode() = default;

void AgentNode::handle(const dds::Delivery& delivery, Clock::time_point now) {
  auto& s = *s_;
  const protocol::Message& message = delivery.message;
  s.core.from = delivery.sender;
  s.core.now = now;
  s.core.sample = delivery.message.shared();
  if (Status valid = delivery.well_formed ? Status{} : dds::wellFormed(message); !valid)
    return s.core.refuse(
        "a malformed " + std::string(protocol::topicName(protocol::topicOf(message))) + " sample",
        valid.error().message);
  const protocol::Topic topic = protocol::topicOf(message);
  if (topic == protocol::Topic::kMap || topic == protocol::Topic::kState) {
    if (!s.world) s.world = delivery.sender;
    if (delivery.sender != *s.world) {
      if (auto* other = std::get_if<protocol::GridMapMsg>(&message))
        return s.core.refuse("the map of a second world on the domain",
                             "scenario '" + other->scenario + "', run " + std::to_string(other->run_id) +
                                 "; this agent plays the run of participant " + s.world->text());
      return s.core.refuse("a world state from a participant that is not the run's world",
                           "this agent plays the run of participant " + s.world->text());
    }
  }
  auto* status = std::get_if<protocol::AgentStatusMsg>(&message);
  if (auto* st = std::get_if<protocol::WorldStateMsg>(&message))
    s.onState(*st, now);
  else if (auto* map = std::get_if<protocol::GridMapMsg>(&message))
    s.onMap(*map);
  else if (status && status->agent_id == s.core.id && s.core.options.heartbeats)
    s.onRival(*status);
  else
    s.role->onPeer(delivery.message, now);
}

void AgentNode::tick(Clock::time_point now) {
  auto& s = *s_;
  if (!s.core.options.heartbeats) return;
  s.heartbeat(now);
  s.role->tick(now);
}

bool AgentNode::finished() const { return s_->done; }
bool AgentNode::failed() const { return !s_->failure.empty(); }
const std::string& AgentNode::failure() const { return s_->failure; }
bool AgentNode::yieldedIdBeforeStart() const { return s_->yielded_before_start; }
std::uint64_t AgentNode::rejectedMessages() const { return s_->core.refusals.total(); }
const RefusalLog& AgentNode::refusals() const { return s_->core.refusals; }
void AgentNode::flushRefusals() { s_->core.refusals.flush(); }
std::optional<dds::Sender> AgentNode::world() const { return s_->world; }
bool AgentNode::fromRunsWorld(const dds::Delivery& d) const {
  const protocol::Topic t = protocol::topicOf(d.message);
  return (t == protocol::Topic::kMap || t == protocol::Topic::kState) &&
         (!s_->world || d.sender == *s_->world) && dds::wellFormed(d.message).ok();
}
coordinator::AgreementPhase AgentNode::agreementPhase() const {
  const auto* agreement = s_->role->agreement();
  return agreement ? agreement->phase() : coordinator::AgreementPhase::kIdle;
}
std::uint32_t AgentNode::agreementEpoch() const {
  const auto* agreement = s_->role->agreement();
  return agreement ? agreement->epoch() : 0;
}
std::uint64_t AgentNode::heartbeatsSent() const { return s_->heartbeats_sent; }
std::uint32_t AgentNode::agreementRound() const {
  const auto* agreement = s_->role->agreement();
  return agreement ? agreement->round() : 0;
}
bool AgentNode::hears(std::uint32_t peer) const { return s_->role->livePeers().count(peer) > 0; }

}  // namespace pursuit::runtime
