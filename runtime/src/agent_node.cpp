#include "pursuit/runtime/agent_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <map>
#include <optional>
#include <set>

#include "pursuit/agents/agents.hpp"
#include "pursuit/coordinator/agreement.hpp"
#include "pursuit/coordinator/tying_table.hpp"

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
        tying(sc.coalition.tying_step, sc.coalition.tying_first) {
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
  std::optional<dds::WorldStateMsg> pending;  // a state to answer once the coalition is committed
  WorldReport pending_report;
  bool done = false;
  std::string failure;  // set once: the map is not the scenario's, another process plays this id
  std::map<std::uint64_t, int> rivals_heard;  // heartbeats of other processes heard under this id, by nonce
  std::uint64_t rejected = 0;

  Clock::time_point next_heartbeat{};
  Clock::time_point started_at = Clock::time_point::max();  // the first world state
  std::set<std::uint32_t> never_heard_lost;  // pursuers given up on before any heartbeat
  std::map<std::uint32_t, Clock::time_point> last_seen;  // peers' heartbeats
  std::set<std::uint32_t> live_peers;                    // pursuers whose lease holds

  const world::Game& gameOf(const dds::WorldStateMsg& m) { return games->gameOf(scenario, m); }

  void publish(const coordinator::AgreementOutput& out) {
    for (const auto& why : out.rejected) {
      ++rejected;
      spdlog::warn("agent {}: {}", id, why);
    }
    if (out.advert) bus.publish(*out.advert);
    if (out.proposal) bus.publish(*out.proposal);
    if (out.commit) bus.publish(*out.commit);
    if (out.decided) {
      const auto& d = *agreement.decision();
      spdlog::info("agent {}: committed epoch {} round {}: {}", id, d.epoch, d.round,
                   d.evader < 0 ? std::string("no role") : "pursue evader " + std::to_string(d.evader));
    }
  }

  void sendIntent(std::uint32_t tick, world::Action action, const WorldReport& report) {
    dds::MoveIntentMsg m;
    m.agent_id = id;
    m.episode = episode;
    m.tick = tick;
    m.action = static_cast<std::uint8_t>(action);
    m.group = pursuer ? static_cast<std::int32_t>(pursuer->evader()) : -1;
    m.played = report.played;
    m.omega = report.omega;
    m.reward = report.reward;
    bus.publish(m);
  }

  // Pursuers whose lease holds; one not heard from yet counts as live during its first lease, so that the
  // first epoch does not begin with a view that discovery has not completed.
  std::set<std::uint32_t> livePursuers(Clock::time_point now) const {
    std::set<std::uint32_t> live;
    for (const auto& [aid, role] : roles) {
      if (role != Role::kPursuer) continue;
      const bool unheard = !last_seen.count(aid) && (now < started_at || now - started_at < options.lease);
      if (!options.heartbeats || live_peers.count(aid) || aid == id || unheard) live.insert(aid);
    }
    return live;
  }

  void startAgreement(const dds::WorldStateMsg& m, Clock::time_point now) {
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
    publish(agreement.start(in, own, livePursuers(now), ms(now)));
  }

  static std::uint64_t ms(Clock::time_point t) {
    return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::milliseconds>(t.time_since_epoch()).count());
  }

  void onState(const dds::WorldStateMsg& m, Clock::time_point now) {
    if (!dds::knownPhase(m.phase)) {
      ++rejected;
      spdlog::warn("agent {}: world state with unknown phase {} refused", id, static_cast<int>(m.phase));
      return;
    }
    if (m.phase == dds::Phase::kRefused) {
      if (failure.empty()) {
        failure = "the world refused to start the run: not every agent reached every other (its log names them)";
        if (pursuer)
          failure += "; this pursuer hears " + std::to_string(live_peers.size()) + " of its " +
                     std::to_string(scenario.pursuers.size() - 1) + " peers";
      }
      return;
    }
    if (started_at == Clock::time_point::max()) started_at = now;
    if (m.phase == dds::Phase::kRunOver) {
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
    const bool on_grid = std::any_of(m.agents.begin(), m.agents.end(), [&](auto& a) { return a.agent_id == id; });
    if (!on_grid) return;  // captured: nothing to answer until the next episode
    if (m.phase == dds::Phase::kEpisodeOver) {
      if (pursuer) pursuer->endRole();
      sendIntent(m.tick, world::Action::kStay, report);
      acted = true;
      return;
    }
    if (evader) {
      sendIntent(m.tick, evader->decide(game, *distances), report);
      acted = true;
      return;
    }
    if (!agreement_started || agreement.epoch() != m.task_epoch) startAgreement(m, now);
    pending = m;
    pending_report = report;
    tryAct();
  }

  // Answers the pending state once the coalition of its epoch is committed.
  void tryAct() {
    if (!pending || !agreement.decision() || agreement.epoch() != pending->task_epoch) return;
    const auto& d = *agreement.decision();
    pursuer->setRole(d.evader, d.members);
    const world::Game& game = gameOf(*pending);
    sendIntent(pending->tick, pursuer->decide(game, *distances), pending_report);
    acted = true;
    pending.reset();
  }

  void onMap(const dds::GridMapMsg& m) {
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
  void onRival(const dds::AgentStatusMsg& m) {
    if (m.nonce == options.nonce || m.stage == dds::AgentStage::kClaiming) return;
    if (m.nonce == 0) {
      ++rejected;
      spdlog::warn("agent {}: heartbeat under this agent's id without a nonce refused", id);
      return;
    }
    if (++rivals_heard[m.nonce] != kRivalHeartbeats) return;
    if (m.nonce < options.nonce) {
      if (failure.empty())
        failure = "another process plays agent " + std::to_string(id) + " (nonce " + std::to_string(m.nonce) +
                  " < this one's " + std::to_string(options.nonce) + "): agent ids must be unique, this one stops";
      spdlog::error("agent {}: {}", id, failure);
    } else {
      spdlog::error("agent {}: another process also plays agent {} (nonce {} > this one's {}); it will stop", id, id,
                    m.nonce, options.nonce);
    }
  }

  void onStatus(const dds::AgentStatusMsg& m, Clock::time_point now) {
    if (m.agent_id == id && options.heartbeats) return onRival(m);
    if (!roles.count(m.agent_id) || m.agent_id == id) return;
    // Only an agent that joined the run plays it; one still claiming an id or waiting for the world does not.
    if (m.stage != dds::AgentStage::kJoined) return;
    last_seen[m.agent_id] = now;
    if (roles.at(m.agent_id) == Role::kPursuer && live_peers.insert(m.agent_id).second && pursuer)
      publish(agreement.onPeerAlive(m.agent_id, ms(now)));
  }
};

const world::Game& GameCache::gameOf(const world::Scenario& scenario, const dds::WorldStateMsg& m) {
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

void AgentNode::handle(const dds::Message& message, Clock::time_point now) {
  auto& s = *s_;
  if (auto* st = std::get_if<dds::WorldStateMsg>(&message)) {
    s.onState(*st, now);
  } else if (auto* map = std::get_if<dds::GridMapMsg>(&message)) {
    s.onMap(*map);
  } else if (auto* status = std::get_if<dds::AgentStatusMsg>(&message)) {
    s.onStatus(*status, now);
  } else if (s.pursuer) {  // the coalition topics; the agreement keeps those of an epoch it has not begun
    const std::uint32_t sender = dds::keyOf(message);
    if (!s.roles.count(sender) || s.roles.at(sender) != Role::kPursuer) {
      ++s.rejected;
      spdlog::warn("agent {}: coalition message from {} ignored: not a pursuer of the scenario", s.id, sender);
      return;
    }
    if (s.options.heartbeats && sender != s.id && !s.live_peers.count(sender)) {  // a message proves its sender alive (and joined)
      dds::AgentStatusMsg alive;
      alive.agent_id = sender;
      s.onStatus(alive, now);
    }
    const auto t = State::ms(now);
    if (auto* a = std::get_if<dds::SkillAdvertMsg>(&message)) s.publish(s.agreement.onAdvert(*a, t));
    else if (auto* p = std::get_if<dds::RoleProposalMsg>(&message)) s.publish(s.agreement.onProposal(*p, t));
    else if (auto* c = std::get_if<dds::RoleCommitMsg>(&message)) s.publish(s.agreement.onCommit(*c, t));
  }
  s.tryAct();
}

void AgentNode::tick(Clock::time_point now) {
  auto& s = *s_;
  if (!s.options.heartbeats) return;
  if (now >= s.next_heartbeat) {
    dds::AgentStatusMsg m;
    m.agent_id = s.id;
    m.role = static_cast<std::uint8_t>(s.pursuer ? Role::kPursuer : Role::kEvader);
    m.episode = s.episode;
    m.tick = static_cast<std::uint32_t>(std::max<std::int64_t>(0, s.last_tick));
    m.epoch = s.agreement.epoch();
    m.committed = s.agreement.decision().has_value();
    m.vendor = s.bus.vendor().substr(0, 32);
    m.peers = s.pursuer ? static_cast<std::uint32_t>(s.live_peers.size()) : 0;
    m.nonce = s.options.nonce;
    m.stage = dds::AgentStage::kJoined;
    m.scenario_digest = s.options.scenario_digest;
    m.seed = s.options.seed;
    if (s.pursuer) m.heard.assign(s.live_peers.begin(), s.live_peers.end());
    s.bus.publish(m);
    s.next_heartbeat = now + s.options.heartbeat;
  }
  if (s.pursuer && s.started_at != Clock::time_point::max() && now - s.started_at > s.options.lease)
    for (const auto& [aid, role] : s.roles)
      if (role == Role::kPursuer && aid != s.id && !s.last_seen.count(aid) && s.never_heard_lost.insert(aid).second) {
        spdlog::warn("agent {}: pursuer {} never heard from", s.id, aid);
        s.publish(s.agreement.onPeerLost(aid, State::ms(now)));
      }
  for (auto it = s.live_peers.begin(); it != s.live_peers.end();) {
    if (now - s.last_seen[*it] > s.options.lease) {
      spdlog::warn("agent {}: peer {} lost (lease)", s.id, *it);
      const std::uint32_t lost = *it;
      it = s.live_peers.erase(it);
      if (s.pursuer) s.publish(s.agreement.onPeerLost(lost, State::ms(now)));
    } else {
      ++it;
    }
  }
  if (s.pursuer && s.agreement_started) s.publish(s.agreement.onTimer(State::ms(now)));
  s.tryAct();
}

bool AgentNode::finished() const { return s_->done; }
bool AgentNode::failed() const { return !s_->failure.empty(); }
const std::string& AgentNode::failure() const { return s_->failure; }
std::uint64_t AgentNode::rejectedMessages() const { return s_->rejected; }
coordinator::AgreementPhase AgentNode::agreementPhase() const {
  return s_->pursuer ? s_->agreement.phase() : coordinator::AgreementPhase::kIdle;
}
std::uint32_t AgentNode::agreementEpoch() const { return s_->agreement.epoch(); }

}  // namespace pursuit::runtime
