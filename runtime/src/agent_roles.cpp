// The common part of an AgentNode and its two roles (agent_roles.hpp). One thread drives them.
#include "agent_roles.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cassert>
#include <climits>
#include <optional>
#include <tuple>

#include "pursuit/agents/agents.hpp"
#include "pursuit/coordinator/agreement.hpp"
#include "pursuit/coordinator/tying_table.hpp"

namespace pursuit::runtime {

using dds::Clock;
using world::Role;

AgentCore::AgentCore(const world::Scenario& sc, std::uint32_t i, AgentNodeOptions o, dds::Bus& b)
    : scenario(sc), id(i), options(std::move(o)), bus(b), refusals("agent " + std::to_string(i)) {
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
  for (const auto& p : sc.pursuers) roles.emplace_back(p.id, Role::kPursuer);
  for (const auto& e : sc.evaders) {
    roles.emplace_back(e.id, Role::kEvader);
    required.emplace_back(e.id, e.required);
  }
  std::sort(roles.begin(), roles.end());
  std::sort(required.begin(), required.end());
}

namespace {
template <typename Table>
auto findId(const Table& table, std::uint32_t id) {
  auto it = std::lower_bound(table.begin(), table.end(), id,
                             [](const auto& e, std::uint32_t v) { return e.first < v; });
  return it != table.end() && it->first == id ? it : table.end();
}
}  // namespace

bool AgentCore::isPursuer(std::uint32_t agent) const {
  auto r = findId(roles, agent);
  return r != roles.end() && r->second == Role::kPursuer;
}

bool AgentCore::isAgent(std::uint32_t agent) const { return findId(roles, agent) != roles.end(); }

std::uint32_t AgentCore::requiredOf(std::uint32_t evader) const {
  auto r = findId(required, evader);
  assert(r != required.end());
  return r->second;
}

void AgentCore::sendIntent(std::uint32_t tick, world::Action action, std::int64_t group,
                           const WorldReport& report, Clock::time_point at) {
  protocol::MoveIntentMsg m;
  m.agent_id = id;
  m.episode = episode;
  m.tick = tick;
  m.action = static_cast<std::uint8_t>(action);
  m.group = static_cast<std::int32_t>(group);
  m.played = report.played;
  m.omega = report.omega;
  m.reward = report.reward;
  m.refused = static_cast<std::uint32_t>(std::min<std::uint64_t>(refusals.total(), UINT32_MAX));
  (void)bus.publish(m);
  last_write = at;
  acted = true;
}

std::uint64_t AgentCore::ms(Clock::time_point t) {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::milliseconds>(t.time_since_epoch()).count());
}

const std::set<std::uint32_t>& AgentRole::livePeers() const {
  static const std::set<std::uint32_t> none;
  return none;
}

namespace {

class EvaderRole final : public AgentRole {
 public:
  EvaderRole(AgentCore& core, const world::EvaderSpec& spec)
      : core_(core), evader_(spec.id, spec.policy, core.options.seed) {}

  void answer(const protocol::WorldStateMsg& m, const world::Game& game, const WorldReport& report,
              Clock::time_point now) override {
    core_.sendIntent(m.tick, evader_.decide(game, *core_.distances), group(), report, now);
  }

 private:
  AgentCore& core_;
  agents::EvaderAgent evader_;
};

// A pursuer first agrees on the epoch's coalition with its peers (coordinator::Agreement) and answers a
// state only once it has committed. Liveness (DESIGN §5): any message of a peer renews its lease; the
// leases count only while the agreement is open (a new epoch, or a reopened one, grants every pursuer on the
// grid a fresh one); a decided pursuer learns of a loss from the world state.
class PursuerRole final : public AgentRole {
 public:
  explicit PursuerRole(AgentCore& core)
      : core_(core),
        pursuer_(core.id, core.scenario.planner, core.options.seed),
        agreement_(core.id,
                   coordinator::AgreementOptions{
                       static_cast<std::uint64_t>(core.options.round_timeout.count()),
                       core.options.coalition == "agr" ? "agr" : core.scenario.coalition.solver,
                       core.options.epochs}),
        tying_(core.scenario.coalition.tying_step, core.scenario.coalition.tying_first),
        peers_(core.options.lease) {
    pursuer_.shareSituations(core.options.situations);
  }

  void startEpisode(std::uint32_t episode) override {
    pursuer_.startEpisode(episode);
    role_.reset();  // startEpisode clears the role
  }
  void endRole() override { pursuer_.endRole(); }
  std::int64_t group() const override { return pursuer_.evader(); }
  const coordinator::Agreement* agreement() const override { return &agreement_; }
  const std::set<std::uint32_t>& livePeers() const override { return peers_.liveKeys(); }

  WorldReport observe(const protocol::WorldStateMsg& m, const world::Game& game, bool follows) override {
    WorldReport report;
    report.omega = pursuer_.processingDegree();
    if (!follows || pursuer_.evader() == agents::kNoGroup) return report;
    const world::TickReport tick_report{m.captured, m.refused};
    report.played = true;
    report.reward = pursuer_.observe(game, tick_report, *core_.distances);
    report.omega = pursuer_.processingDegree();
    const auto prey = static_cast<std::uint32_t>(pursuer_.evader());
    if (std::find(m.captured.begin(), m.captured.end(), prey) != m.captured.end()) {
      tying_.recordCapture(prey, pursuer_.group());  // eq. (3), on the group that captured
      pursuer_.endRole();
    }
    return report;
  }

  void answer(const protocol::WorldStateMsg& m, const world::Game&, const WorldReport& report,
              Clock::time_point now) override {
    if (!agreement_started_ || agreement_.epoch() != m.task_epoch)
      startAgreement(m, now);
    else
      loseWhoLeftTheGrid(now);
    // Kept as shared with the state's other readers when it is the sample being handled (it always is from
    // AgentNode::handle), copied otherwise.
    const auto* sample = core_.sample ? std::get_if<protocol::WorldStateMsg>(core_.sample.get()) : nullptr;
    pending_ = sample == &m ? std::shared_ptr<const protocol::WorldStateMsg>(core_.sample, sample)
                            : std::make_shared<const protocol::WorldStateMsg>(m);
    pending_report_ = report;
    tryAct(now);
  }

  void onPeer(const dds::SharedMessage& shared, Clock::time_point now) override {
    const protocol::Message& message = *shared;
    if (auto* status = std::get_if<protocol::AgentStatusMsg>(&message)) {
      // Evaders' heartbeats are for the world; they stop here, before any coalition logic. Only an agent
      // that joined the run plays it; one still claiming an id or waiting for the world does not.
      if (status->agent_id != core_.id && core_.isPursuer(status->agent_id) &&
          status->stage == protocol::AgentStage::kJoined)
        heard(status->agent_id, now);
    } else {  // the coalition topics; the agreement keeps those of an epoch it has not begun
      const std::uint32_t sender = protocol::keyOf(message);
      if (!core_.isPursuer(sender))
        return core_.refuse("a coalition message from an id that is not a pursuer of the scenario",
                            "id " + std::to_string(sender));
      if (core_.options.heartbeats && sender != core_.id) heard(sender, now);  // any message renews the lease
      const auto t = AgentCore::ms(now);
      if (auto* a = std::get_if<protocol::SkillAdvertMsg>(&message))  // kept as shared, not copied
        publish(agreement_.onAdvert(std::shared_ptr<const protocol::SkillAdvertMsg>(shared.shared(), a), t),
                now);
      else if (auto* p = std::get_if<protocol::RoleProposalMsg>(&message))
        publish(
            agreement_.onProposal(std::shared_ptr<const protocol::RoleProposalMsg>(shared.shared(), p), t),
            now);
      else if (auto* c = std::get_if<protocol::RoleCommitMsg>(&message))
        publish(agreement_.onCommit(*c, t), now);
    }
    tryAct(now);
  }

  void tick(Clock::time_point now) override {
    expireLeases(now);
    if (agreement_started_) publish(agreement_.onTimer(AgentCore::ms(now)), now);
    tryAct(now);
  }

 private:
  void publish(const coordinator::AgreementOutput& out, Clock::time_point now) {
    for (const auto& why : out.rejected)
      core_.refuse("a coalition message breaking the agreement's rules", why);
    if (out.advert) (void)core_.bus.publish(*out.advert);
    if (out.proposal) (void)core_.bus.publish(*out.proposal);
    if (out.commit) (void)core_.bus.publish(*out.commit);
    if (out.advert || out.proposal || out.commit) core_.last_peer_write = core_.last_write = now;
    if (out.decided) {
      const auto& d = *agreement_.decision();
      spdlog::info("agent {}: committed epoch {} round {} (view of {}): {}", core_.id, d.epoch, d.round,
                   d.view.size(),
                   d.evader < 0 ? std::string("no role") : "pursue evader " + std::to_string(d.evader));
    }
    const bool open = agreement_.phase() == coordinator::AgreementPhase::kAdvertised ||
                      agreement_.phase() == coordinator::AgreementPhase::kProposed;
    if (open && !agreement_open_) grantLeases(now);  // the agreement (re)opens: one lease for everyone
    agreement_open_ = open;
  }

  // Every pursuer on the grid gets a lease from now: it was silent while the coalition held, as it should.
  void grantLeases(Clock::time_point now) {
    for (std::uint32_t p : grid_pursuers_)
      if (p != core_.id) peers_.grant(p, now);
  }

  // Any message of a pursuer proves it alive; one on the grid that the agreement had given up on is back.
  void heard(std::uint32_t peer, Clock::time_point now) {
    peers_.renew(peer, now);
    if (agreement_started_ && grid_pursuers_.count(peer) && !agreement_.isLive(peer))
      publish(agreement_.onPeerAlive(peer, AgentCore::ms(now)), now);
  }

  void startAgreement(const protocol::WorldStateMsg& m, Clock::time_point now) {
    const world::Scenario& sc = core_.scenario;
    coordinator::EpochInputs in;
    in.epoch = m.task_epoch;
    in.width = sc.grid.width();
    in.height = sc.grid.height();
    in.weights = {sc.coalition.weight_omega, sc.coalition.weight_dist, sc.coalition.weight_tying};
    for (const auto& pose : m.agents) {
      if (!core_.isAgent(pose.agent_id)) continue;
      if (core_.isPursuer(pose.agent_id))
        in.pursuers[pose.agent_id] = {pose.x, pose.y};
      else
        in.evaders.push_back({pose.agent_id, {pose.x, pose.y}, core_.requiredOf(pose.agent_id)});
    }
    coordinator::OwnSkills own{pursuer_.skills().tasks_achieved, pursuer_.skills().tasks_affected, {}};
    for (const auto& t : tying_.entries())
      if (std::binary_search(t.pursuers.begin(), t.pursuers.end(), core_.id)) own.tying.push_back(t);
    agreement_started_ = true;
    agreement_open_ = false;       // so that publish() grants the leases of the new epoch
    std::set<std::uint32_t> live;  // the pursuers on the grid: the world hears them (DESIGN §5)
    for (const auto& [pid, cell] : in.pursuers) live.insert(pid);
    grid_pursuers_ = live;
    grid_version_ = core_.games->pursuersVersion();
    publish(agreement_.start(in, own, live, AgentCore::ms(now)), now);
  }

  // A pursuer of the epoch missing from the world state has been lost by the world (DESIGN §7): a decided
  // member of it reopens the epoch, so that a spare pursuer can take its place.
  // The set is compared only when it changed (GameCache::pursuersVersion): O(1) on most ticks.
  void loseWhoLeftTheGrid(Clock::time_point now) {
    if (core_.games->pursuersVersion() == grid_version_) return;
    grid_version_ = core_.games->pursuersVersion();
    const auto& on_grid = core_.games->pursuersOnGrid();
    std::set<std::uint32_t> grid(on_grid.begin(), on_grid.end());
    std::vector<std::uint32_t> left;
    for (std::uint32_t p : grid_pursuers_)
      if (!grid.count(p)) left.push_back(p);
    grid_pursuers_ = std::move(grid);
    for (std::uint32_t p : left) {
      spdlog::warn("agent {}: pursuer {} left the grid (lost by the world)", core_.id, p);
      peers_.drop(p);
      publish(agreement_.onPeerLost(p, AgentCore::ms(now)), now);
    }
  }

  // Answers the pending state once the coalition of its epoch is committed.
  void tryAct(Clock::time_point now) {
    if (!pending_ || !agreement_.decision() || agreement_.epoch() != pending_->task_epoch) return;
    const auto& d = *agreement_.decision();
    const RoleKey key{d.epoch, d.round, d.coalition_digest, d.view.size()};
    if (role_ != key) {  // the same decision as the last tick's: the role is set already
      pursuer_.setRole(d.evader, d.members, d.coalition.groups);
      role_ = key;
    }
    const world::Game& game = core_.gameOf(*pending_);
    core_.sendIntent(pending_->tick, pursuer_.decide(game, *core_.distances), group(), pending_report_, now);
    pending_.reset();
  }

  // While the agreement is open, a pursuer silent for longer than the lease is lost to it.
  void expireLeases(Clock::time_point now) {
    for (std::uint32_t peer : peers_.expire(now)) {
      if (!agreement_open_) continue;
      spdlog::warn("agent {}: pursuer {} lost (silent for longer than the {} ms lease)", core_.id, peer,
                   core_.options.lease.count());
      publish(agreement_.onPeerLost(peer, AgentCore::ms(now)), now);
    }
  }

  AgentCore& core_;
  agents::PursuerAgent pursuer_;
  coordinator::Agreement agreement_;
  coordinator::TyingTable tying_;
  LeaseTable<std::uint32_t> peers_;        // the other pursuers' leases
  std::set<std::uint32_t> grid_pursuers_;  // pursuers on the grid in the last world state answered
  std::uint64_t grid_version_ = 0;         // GameCache::pursuersVersion() of grid_pursuers_
  bool agreement_started_ = false;
  bool agreement_open_ = false;  // the agreement is not decided (leases count)
  std::shared_ptr<const protocol::WorldStateMsg>
      pending_;  // a state to answer once the coalition is committed
  // The decision the role was last set from (epoch, round, coalition digest, view size), until an episode
  // ends.
  using RoleKey = std::tuple<std::uint32_t, std::uint32_t, std::uint64_t, std::size_t>;
  std::optional<RoleKey> role_;
  WorldReport pending_report_;
};

}  // namespace

std::unique_ptr<AgentRole> makeEvaderRole(AgentCore& core, const world::EvaderSpec& evader) {
  return std::make_unique<EvaderRole>(core, evader);
}
std::unique_ptr<AgentRole> makePursuerRole(AgentCore& core) { return std::make_unique<PursuerRole>(core); }

}  // namespace pursuit::runtime
