#include "pursuit/runtime/agent_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <climits>
#include <cstdint>
#include <map>
#include <optional>
#include <set>

#include "pursuit/agents/agents.hpp"
#include "pursuit/coordinator/agreement.hpp"
#include "pursuit/coordinator/tying_table.hpp"
#include "pursuit/dds/validate.hpp"

namespace pursuit::runtime {

using dds::Clock;
using world::Role;

struct WorldReport {
  bool played = false;
  double omega = 0;
  double reward = 0;
};

// Heartbeats from another process under an agent's own id before the two settle who keeps it.
constexpr int kRivalHeartbeats = 3;

struct AgentNode::State {
  State(const world::Scenario& sc, std::uint32_t i, AgentNodeOptions o, dds::Bus& b)
      : scenario(sc), id(i), options(std::move(o)), bus(b),
        agreement(i, coordinator::AgreementOptions{static_cast<std::uint64_t>(options.round_timeout.count()),
                                                   options.coalition == "agr" ? "agr" : sc.coalition.solver}),
        tying(sc.coalition.tying_step, sc.coalition.tying_first), refusals("agent " + std::to_string(i)) {
    if (!options.games) {
      own_games = std::make_unique<GameCache>();
      games = own_games.get();
    } else {
      games = options.games;
    }
    if (!options.shared) {
      own_distances = std::make_unique<world::GeodesicDistances>(sc.grid, options.distance_fields);
      distances = own_distances.get();
    } else {
      distances = options.shared;
    }
    for (const auto& p : sc.pursuers) {
      roles[p.id] = Role::kPursuer;
      if (p.id == id) pursuer.emplace(p.id, sc.planner, options.seed);
    }
    for (const auto& e : sc.evaders) {
      roles[e.id] = Role::kEvader;
      required[e.id] = e.required;
      if (e.id == id) evader.emplace(e.id, e.policy, options.seed);
    }
  }

  const world::Scenario& scenario;
  std::uint32_t id;
  AgentNodeOptions options;
  dds::Bus& bus;
  std::map<std::uint32_t, Role> roles;
  std::map<std::uint32_t, std::uint32_t> required;
  std::unique_ptr<world::GeodesicDistances> own_distances;
  world::GeodesicDistances* distances = nullptr;
  std::unique_ptr<GameCache> own_games;
  GameCache* games = nullptr;
  std::optional<agents::PursuerAgent> pursuer;
  std::optional<agents::EvaderAgent> evader;
  coordinator::Agreement agreement;
  coordinator::TyingTable tying;
  bool agreement_started = false;

  std::uint32_t episode = 0;
  std::int64_t last_tick = -1;  // the last state answered (or waiting to be)
  bool acted = false;           // an intent was sent for last_tick
  std::optional<protocol::WorldStateMsg> pending;  // a state to answer once the coalition is committed
  WorldReport pending_report;
  bool done = false;
  std::string failure;  // set once: the map is not the scenario's, another process plays this id
  bool yielded_before_start = false;  // the id went to another process before any world state came
  std::map<std::uint64_t, int> rivals_heard;  // heartbeats of other processes heard under this id, by nonce
  RefusalLog refusals;
  std::optional<dds::Sender> world;  // the run's world: the writer of the first map or state read
  dds::Sender from;                  // the writer of the sample being handled
  Clock::time_point now{};           // when it was received
  std::uint64_t heartbeats_sent = 0;

  void refuse(std::string_view reason, std::string_view detail) { refusals.refuse(from, reason, detail, now); }

  // Liveness (DESIGN §5): any message of a peer renews its lease; the leases count only while the
  // agreement is open (a new epoch, or a reopened one, grants every pursuer on the grid a fresh one); a
  // decided pursuer learns of a loss from the world state. Heartbeats go out only after silence.
  Clock::time_point started_at = Clock::time_point::max();  // the first world state
  Clock::time_point last_state{};                           // the last world state received
  Clock::time_point last_peer_write{};  // the last sample the pursuers read (coalition topics, heartbeat)
  Clock::time_point last_write{};       // the last sample of any kind (the world reads intents too)
  bool on_grid = false;                 // in the last world state
  std::map<std::uint32_t, Clock::time_point> last_seen;  // each peer's last message
  std::set<std::uint32_t> live_peers;                    // pursuers heard within a lease
  std::set<std::uint32_t> grid_pursuers;                 // pursuers on the grid in the last world state
  bool agreement_open = false;                           // the agreement is not decided (leases count)

  const world::Game& gameOf(const protocol::WorldStateMsg& m) { return games->gameOf(scenario, m); }

  void publish(const coordinator::AgreementOutput& out, Clock::time_point now) {
    for (const auto& why : out.rejected) refuse("a coalition message breaking the agreement's rules", why);
    if (out.advert) (void)bus.publish(*out.advert);
    if (out.proposal) (void)bus.publish(*out.proposal);
    if (out.commit) (void)bus.publish(*out.commit);
    if (out.advert || out.proposal || out.commit) last_peer_write = last_write = now;
    if (out.decided) {
      const auto& d = *agreement.decision();
      spdlog::info("agent {}: committed epoch {} round {} (view of {}): {}", id, d.epoch, d.round, d.view.size(),
                   d.evader < 0 ? std::string("no role") : "pursue evader " + std::to_string(d.evader));
    }
    const bool open = agreement.phase() == coordinator::AgreementPhase::kAdvertised ||
                      agreement.phase() == coordinator::AgreementPhase::kProposed;
    if (open && !agreement_open) grantLeases(now);  // the agreement (re)opens: one lease for everyone
    agreement_open = open;
  }

  // Every pursuer on the grid gets a lease from now: it was silent while the coalition held, as it should.
  void grantLeases(Clock::time_point now) {
    for (std::uint32_t p : grid_pursuers)
      if (p != id) {
        last_seen[p] = std::max(last_seen[p], now);
        live_peers.insert(p);
      }
  }

  // Any message of a pursuer proves it alive; one on the grid that the agreement had given up on is back.
  void heard(std::uint32_t peer, Clock::time_point now) {
    last_seen[peer] = now;
    live_peers.insert(peer);
    if (agreement_started && grid_pursuers.count(peer) && !agreement.isLive(peer))
      publish(agreement.onPeerAlive(peer, ms(now)), now);
  }

  void sendIntent(std::uint32_t tick, world::Action action, const WorldReport& report, Clock::time_point now) {
    protocol::MoveIntentMsg m;
    m.agent_id = id;
    m.episode = episode;
    m.tick = tick;
    m.action = static_cast<std::uint8_t>(action);
    m.group = pursuer ? static_cast<std::int32_t>(pursuer->evader()) : -1;
    m.played = report.played;
    m.omega = report.omega;
    m.reward = report.reward;
    m.refused = static_cast<std::uint32_t>(std::min<std::uint64_t>(refusals.total(), UINT32_MAX));
    (void)bus.publish(m);
    last_write = now;
  }

  void startAgreement(const protocol::WorldStateMsg& m, Clock::time_point now) {
    coordinator::EpochInputs in;
    in.epoch = m.task_epoch;
    in.width = scenario.grid.width();
    in.height = scenario.grid.height();
    in.weights = {scenario.coalition.weight_omega, scenario.coalition.weight_dist, scenario.coalition.weight_tying};
    for (const auto& pose : m.agents) {
      if (!roles.count(pose.agent_id)) continue;
      if (roles.at(pose.agent_id) == Role::kPursuer) in.pursuers[pose.agent_id] = {pose.x, pose.y};
      else in.evaders.push_back({pose.agent_id, {pose.x, pose.y}, required.at(pose.agent_id)});
    }
    coordinator::OwnSkills own{pursuer->skills().tasks_achieved, pursuer->skills().tasks_affected, {}};
    for (const auto& t : tying.entries())
      if (std::binary_search(t.pursuers.begin(), t.pursuers.end(), id)) own.tying.push_back(t);
    agreement_started = true;
    agreement_open = false;  // so that publish() grants the leases of the new epoch
    std::set<std::uint32_t> live;  // the pursuers on the grid: the world hears them (DESIGN §5)
    for (const auto& [pid, cell] : in.pursuers) live.insert(pid);
    grid_pursuers = live;
    publish(agreement.start(in, own, live, ms(now)), now);
  }

  static std::uint64_t ms(Clock::time_point t) {
    return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::milliseconds>(t.time_since_epoch()).count());
  }

  void onState(const protocol::WorldStateMsg& m, Clock::time_point now) {
    if (m.phase == protocol::Phase::kRefused) {
      if (failure.empty()) {
        failure = "the world refused to start the run: not every agent reached every other (its log names them)";
        if (pursuer)
          failure += "; this pursuer hears " + std::to_string(live_peers.size()) + " of its " +
                     std::to_string(scenario.pursuers.size() - 1) + " peers";
      }
      return;
    }
    if (started_at == Clock::time_point::max()) started_at = now;
    if (m.phase == protocol::Phase::kRunOver) {
      if (pursuer) pursuer->endRole();
      done = true;
      return;
    }
    if (m.episode < episode || (m.episode == episode && static_cast<std::int64_t>(m.tick) <= last_tick)) return;
    if (m.episode != episode) spdlog::info("agent {}: episode {} (tick {}, task epoch {})", id, m.episode, m.tick, m.task_epoch);
    const world::Game& game = gameOf(m);
    WorldReport report;
    if (m.episode != episode) {  // a new episode: skills, learning and Tying carry over
      episode = m.episode;
      acted = false;
      if (pursuer) pursuer->startEpisode(episode);
    }
    if (pursuer) {
      report.omega = pursuer->processingDegree();
      if (acted && static_cast<std::int64_t>(m.tick) == last_tick + 1 && pursuer->evader() != agents::kNoGroup) {
        const world::TickReport tick_report{m.captured, m.refused};
        report.played = true;
        report.reward = pursuer->observe(game, tick_report, *distances);
        report.omega = pursuer->processingDegree();
        const auto prey = static_cast<std::uint32_t>(pursuer->evader());
        if (std::find(m.captured.begin(), m.captured.end(), prey) != m.captured.end()) {
          tying.recordCapture(prey, pursuer->group());  // eq. (3), on the group that captured
          pursuer->endRole();
        }
      }
    }
    acted = false;
    last_tick = m.tick;
    last_state = now;
    on_grid = std::any_of(m.agents.begin(), m.agents.end(), [&](auto& a) { return a.agent_id == id; });
    if (!on_grid) return;  // captured, or lost by the world: nothing to answer until the next episode
    if (m.phase == protocol::Phase::kEpisodeOver) {
      if (pursuer) pursuer->endRole();
      sendIntent(m.tick, world::Action::kStay, report, now);
      acted = true;
      return;
    }
    if (evader) {
      sendIntent(m.tick, evader->decide(game, *distances), report, now);
      acted = true;
      return;
    }
    if (!agreement_started || agreement.epoch() != m.task_epoch) startAgreement(m, now);
    else loseWhoLeftTheGrid(m, now);
    pending = m;
    pending_report = report;
    tryAct(now);
  }

  // A pursuer of the epoch missing from the world state has been lost by the world (DESIGN §7): a decided
  // member of it reopens the epoch, so that a spare pursuer can take its place.
  void loseWhoLeftTheGrid(const protocol::WorldStateMsg& m, Clock::time_point now) {
    std::set<std::uint32_t> grid;
    for (const auto& pose : m.agents)
      if (auto r = roles.find(pose.agent_id); r != roles.end() && r->second == Role::kPursuer) grid.insert(pose.agent_id);
    std::vector<std::uint32_t> left;
    for (std::uint32_t p : grid_pursuers)
      if (!grid.count(p)) left.push_back(p);
    grid_pursuers = std::move(grid);
    for (std::uint32_t p : left) {
      spdlog::warn("agent {}: pursuer {} left the grid (lost by the world)", id, p);
      live_peers.erase(p);
      publish(agreement.onPeerLost(p, ms(now)), now);
    }
  }

  // Answers the pending state once the coalition of its epoch is committed.
  void tryAct(Clock::time_point now) {
    if (!pending || !agreement.decision() || agreement.epoch() != pending->task_epoch) return;
    const auto& d = *agreement.decision();
    pursuer->setRole(d.evader, d.members, d.coalition.groups);
    const world::Game& game = gameOf(*pending);
    sendIntent(pending->tick, pursuer->decide(game, *distances), pending_report, now);
    acted = true;
    pending.reset();
  }

  void onMap(const protocol::GridMapMsg& m) {
    if (m.width != scenario.grid.width() || m.height != scenario.grid.height() || m.cells != scenario.grid.cells()) {
      if (failure.empty()) {
        failure = "the world's map (" + std::to_string(m.width) + "x" + std::to_string(m.height) +
                  ") is not the one of scenario '" + scenario.name + "'";
        spdlog::error("agent {}: {}", id, failure);
      }
    }
  }

  // Another process heartbeats under this agent's id: of the two, the one with the lower nonce stays
  // (the same rule on both sides, so exactly one of them stops). A real agent has a non-zero nonce and
  // heartbeats steadily: a stray sample (or a forged one without a nonce) stops nobody.
  void onRival(const protocol::AgentStatusMsg& m) {
    if (m.nonce == options.nonce || m.stage == protocol::AgentStage::kClaiming) return;
    if (m.nonce == 0) return refuse("a heartbeat under this agent's id without a nonce", "nonce 0");
    if (++rivals_heard[m.nonce] != kRivalHeartbeats) return;
    if (m.nonce < options.nonce) {
      if (failure.empty()) {
        failure = "another process plays agent " + std::to_string(id) + " (nonce " + std::to_string(m.nonce) +
                  " < this one's " + std::to_string(options.nonce) + "): agent ids must be unique, this one stops";
        yielded_before_start = started_at == Clock::time_point::max();
      }
      spdlog::error("agent {}: {}", id, failure);
    } else {
      spdlog::error("agent {}: another process also plays agent {} (nonce {} > this one's {}); it will stop", id, id,
                    m.nonce, options.nonce);
    }
  }

  void onStatus(const protocol::AgentStatusMsg& m, Clock::time_point now) {
    if (m.agent_id == id && options.heartbeats) return onRival(m);
    // Evaders' heartbeats are for the world; they stop here, before any coalition logic.
    auto role = roles.find(m.agent_id);
    if (role == roles.end() || role->second != Role::kPursuer || m.agent_id == id || !pursuer) return;
    // Only an agent that joined the run plays it; one still claiming an id or waiting for the world does not.
    if (m.stage != protocol::AgentStage::kJoined) return;
    heard(m.agent_id, now);
  }

  // Heartbeats only after silence (DESIGN §5): when this agent wrote nothing its readers read for a
  // heartbeat period and no world state flows (before the run, while the world waits for others, or when
  // it is off the grid and so sends no intents).
  void heartbeat(Clock::time_point now) {
    const bool state_flows = last_state != Clock::time_point{} && now - last_state < options.heartbeat;
    const bool quiet_to_peers = now - last_peer_write >= options.heartbeat;
    const bool quiet_to_world = now - last_write >= options.heartbeat;
    const bool due = ((pursuer && quiet_to_peers) || quiet_to_world) && (!state_flows || !on_grid);
    if (!due) return;
    protocol::AgentStatusMsg m;
    m.agent_id = id;
    m.role = static_cast<std::uint8_t>(pursuer ? Role::kPursuer : Role::kEvader);
    m.episode = episode;
    m.tick = static_cast<std::uint32_t>(std::max<std::int64_t>(0, last_tick));
    m.epoch = agreement.epoch();
    m.committed = agreement.decision().has_value();
    m.vendor = bus.vendor().substr(0, protocol::bounds::kVendorName);
    m.peers = pursuer ? static_cast<std::uint32_t>(live_peers.size()) : 0;
    m.nonce = options.nonce;
    m.stage = protocol::AgentStage::kJoined;
    m.scenario_digest = options.scenario_digest;
    m.seed = options.seed;
    if (pursuer) m.heard.assign(live_peers.begin(), live_peers.end());
    (void)bus.publish(m);
    ++heartbeats_sent;
    last_peer_write = last_write = now;
  }

  // While the agreement is open, a pursuer silent for longer than the lease is lost to it.
  void expireLeases(Clock::time_point now) {
    for (auto it = live_peers.begin(); it != live_peers.end();) {
      const std::uint32_t peer = *it;
      if (now - last_seen[peer] <= options.lease) {
        ++it;
        continue;
      }
      it = live_peers.erase(it);
      if (!agreement_open) continue;
      spdlog::warn("agent {}: pursuer {} lost (silent for longer than the {} ms lease)", id, peer, options.lease.count());
      publish(agreement.onPeerLost(peer, ms(now)), now);
    }
  }
};

const world::Game& GameCache::gameOf(const world::Scenario& scenario, const protocol::WorldStateMsg& m) {
  if (game_ && m.episode == episode_ && m.tick == tick_ && m.digest == digest_) return *game_;
  std::vector<world::Agent> agents;
  for (const auto& p : scenario.pursuers) agents.push_back({p.id, Role::kPursuer, {0, 0}, false});
  for (const auto& e : scenario.evaders) agents.push_back({e.id, Role::kEvader, {0, 0}, false});
  std::sort(agents.begin(), agents.end(), [](auto& a, auto& b) { return a.id < b.id; });
  for (const auto& pose : m.agents) {
    auto it = std::lower_bound(agents.begin(), agents.end(), pose.agent_id, [](auto& a, std::uint32_t v) { return a.id < v; });
    if (it == agents.end() || it->id != pose.agent_id) continue;
    it->pos = {pose.x, pose.y};
    it->active = true;
  }
  game_ = std::make_unique<world::Game>(scenario.grid, std::move(agents));
  episode_ = m.episode;
  tick_ = m.tick;
  digest_ = m.digest;
  return *game_;
}

AgentNode::AgentNode(const world::Scenario& scenario, std::uint32_t id, AgentNodeOptions options, dds::Bus& bus)
    : s_(std::make_unique<State>(scenario, id, std::move(options), bus)) {}
AgentNode::~AgentNode() = default;

void AgentNode::handle(const dds::Delivery& delivery, Clock::time_point now) {
  auto& s = *s_;
  const protocol::Message& message = delivery.message;
  s.from = delivery.sender;
  s.now = now;
  if (Status valid = dds::wellFormed(message); !valid)
    return s.refuse("a malformed " + std::string(protocol::topicName(protocol::topicOf(message))) + " sample",
                    valid.error().message);
  const protocol::Topic topic = protocol::topicOf(message);
  if (topic == protocol::Topic::kMap || topic == protocol::Topic::kState) {
    if (!s.world) s.world = delivery.sender;
    if (delivery.sender != *s.world) {
      if (auto* other = std::get_if<protocol::GridMapMsg>(&message))
        return s.refuse("the map of a second world on the domain",
                        "scenario '" + other->scenario + "', run " + std::to_string(other->run_id) +
                            "; this agent plays the run of participant " + s.world->text());
      return s.refuse("a world state from a participant that is not the run's world",
                      "this agent plays the run of participant " + s.world->text());
    }
  }
  if (auto* st = std::get_if<protocol::WorldStateMsg>(&message)) {
    s.onState(*st, now);
  } else if (auto* map = std::get_if<protocol::GridMapMsg>(&message)) {
    s.onMap(*map);
  } else if (auto* status = std::get_if<protocol::AgentStatusMsg>(&message)) {
    s.onStatus(*status, now);
  } else if (s.pursuer) {  // the coalition topics; the agreement keeps those of an epoch it has not begun
    const std::uint32_t sender = protocol::keyOf(message);
    if (auto r = s.roles.find(sender); r == s.roles.end() || r->second != Role::kPursuer)
      return s.refuse("a coalition message from an id that is not a pursuer of the scenario", "id " + std::to_string(sender));
    if (s.options.heartbeats && sender != s.id) s.heard(sender, now);  // any message renews the lease
    const auto t = State::ms(now);
    if (auto* a = std::get_if<protocol::SkillAdvertMsg>(&message)) s.publish(s.agreement.onAdvert(*a, t), now);
    else if (auto* p = std::get_if<protocol::RoleProposalMsg>(&message)) s.publish(s.agreement.onProposal(*p, t), now);
    else if (auto* c = std::get_if<protocol::RoleCommitMsg>(&message)) s.publish(s.agreement.onCommit(*c, t), now);
  }
  s.tryAct(now);
}

void AgentNode::tick(Clock::time_point now) {
  auto& s = *s_;
  if (!s.options.heartbeats) return;
  s.heartbeat(now);
  s.expireLeases(now);
  if (s.pursuer && s.agreement_started) s.publish(s.agreement.onTimer(State::ms(now)), now);
  s.tryAct(now);
}

bool AgentNode::finished() const { return s_->done; }
bool AgentNode::failed() const { return !s_->failure.empty(); }
const std::string& AgentNode::failure() const { return s_->failure; }
bool AgentNode::yieldedIdBeforeStart() const { return s_->yielded_before_start; }
std::uint64_t AgentNode::rejectedMessages() const { return s_->refusals.total(); }
const RefusalLog& AgentNode::refusals() const { return s_->refusals; }
void AgentNode::flushRefusals() { s_->refusals.flush(); }
std::optional<dds::Sender> AgentNode::world() const { return s_->world; }
bool AgentNode::fromRunsWorld(const dds::Delivery& d) const {
  const protocol::Topic t = protocol::topicOf(d.message);
  return (t == protocol::Topic::kMap || t == protocol::Topic::kState) && (!s_->world || d.sender == *s_->world) &&
         dds::wellFormed(d.message).ok();
}
coordinator::AgreementPhase AgentNode::agreementPhase() const {
  return s_->pursuer ? s_->agreement.phase() : coordinator::AgreementPhase::kIdle;
}
std::uint32_t AgentNode::agreementEpoch() const { return s_->agreement.epoch(); }
std::uint64_t AgentNode::heartbeatsSent() const { return s_->heartbeats_sent; }
std::uint32_t AgentNode::agreementRound() const { return s_->agreement.round(); }
bool AgentNode::hears(std::uint32_t peer) const { return s_->live_peers.count(peer) > 0; }

}  // namespace pursuit::runtime
