// The world as referee (see world_server.hpp): it owns the game and composes the parts that keep the rest —
// the roster (who is live), the state sender (deadlines, re-sending, pacing), the task epochs, the episode
// metrics and the trace writer — and decides, from the messages and the clock, when a tick is played.
#include "pursuit/runtime/world_server.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <optional>
#include <set>

#include "episode_metrics.hpp"
#include "intent_check.hpp"
#include "observer_wait.hpp"
#include "pursuit/dds/validate.hpp"
#include "pursuit/runtime/spawn.hpp"
#include "pursuit/world/scenario_description.hpp"
#include "state_sender.hpp"
#include "task_epochs.hpp"
#include "tick_intents.hpp"
#include "world_roster.hpp"
#include "world_setup.hpp"
#include "world_stage.hpp"
#include "world_trace.hpp"

namespace pursuit::runtime {

using dds::Clock;
using world::Agent;
using world::Role;

namespace {
// While it waits for its agents and some have joined, the world repeats its map, so that those hear the
// world (their --world-timeout-ms) before the first state. Nobody joined: the map goes out once (late
// observers get it from the transient-local history).
constexpr auto kMapRepeat = std::chrono::milliseconds(1000);
// How long the world waits for its observers (and agents) to acknowledge the run's first state.
constexpr auto kObserverAck = std::chrono::milliseconds(2000);

std::string agentText(std::uint32_t id) { return "agent " + std::to_string(id); }
}  // namespace

struct WorldServer::State {
  State(const world::Scenario& sc, WorldOptions o, dds::Bus& b, std::ostream* t)
      : scenario(sc),
        options(std::move(o)),
        bus(b),
        scenario_digest(world::scenarioDigest(sc)),
        roster(rolesOf(sc), scenario_digest, options.use_leases, options.lease),
        sender(b, options.intent_timeout, options.min_tick),
        trace(t, options.flush_trace),
        run(runOf(sc, options)),
        epochs(run.epochs),
        observers(b, options.observers) {}

  const world::Scenario& scenario;
  WorldOptions options;
  dds::Bus& bus;
  const std::uint64_t scenario_digest;
  WorldRoster roster;
  StateSender sender;
  TraceWriter trace;
  RunResult run;
  TaskEpochs epochs;  // into run.epochs
  EpisodeMetrics metrics;
  RefusalLog refusals{"world"};
  ObserverWait observers;  // declared after options, which it is made from

  protocol::GridMapMsg map;  // as published, repeated while the world waits for its agents
  Clock::time_point next_map{};
  Clock::time_point startup_deadline{};
  Stage stage = Stage::kWaitingForAgents;
  std::string refusal;       // why the run was not started
  bool agents_said = false;  // "all agents present" was logged
  std::unique_ptr<world::Game> game;
  std::uint32_t episode = 0;
  world::TickReport last_report;
  double last_omega = 0;  // the mean Ω of the tick played last (its trace line's), for the next state
  TickIntents intents;    // for the tick awaited
  std::map<std::uint32_t, std::int32_t> groups;  // last group each pursuer announced
  bool evader_left = false;  // an evader on the grid was lost during this tick: a new task epoch
  std::uint64_t missing = 0;
  dds::Sender from;                                          // the writer of the sample being handled
  Clock::time_point now{};                                   // when it was received
  std::map<dds::Sender, protocol::GridMapMsg> other_worlds;  // maps of other worlds heard on the domain

  bool onGrid(std::uint32_t id) const {
    const int k = game ? game->indexOf(id) : -1;
    return k >= 0 && game->agents()[static_cast<std::size_t>(k)].active;
  }

  void reject(std::string_view reason, const std::string& detail) {
    refusals.refuse(from, reason, detail, now);
    run.refused.world = refusals.byReason();
  }

  void publishState(Clock::time_point now) {
    protocol::WorldStateMsg m;
    m.episode = episode;
    m.tick = game ? game->tick() : 0;
    m.task_epoch = epochs.number();
    m.digest = game ? game->digest() : 0;
    m.run_id = options.run_id;
    m.phase = phaseOf(stage);
    if (game)
      for (const Agent& a : game->agents())
        if (a.active)
          m.agents.push_back({a.id, static_cast<std::uint8_t>(a.role), static_cast<std::int16_t>(a.pos.x),
                              static_cast<std::int16_t>(a.pos.y), groupOf(groups, a.id)});
    m.captured = last_report.captured;
    m.refused = last_report.refused;
    m.epoch_start_tick = epochs.startTick();
    m.omega = last_omega;
    sender.publish(std::move(m), now);
    intents.clear();
  }

  void beginEpisode(Clock::time_point now) {
    std::set<std::uint32_t> absent;
    if (options.use_leases) {
      if (episode > 0) expireLeases(now);
      absent = roster.presence().beginEpisode(now);  // the lost that came back play again, the others miss it
    }
    ++episode;
    game = std::make_unique<world::Game>(
        scenario.grid, spawnAgents(scenario, options.random_spawn, options.seed, episode, absent));
    metrics.begin(episode, absent, evaderIds(scenario), now);
    for (std::uint32_t id : absent)
      spdlog::warn("world: episode {} begins without {}: lost, and not heard since", episode, roster.who(id));
    last_report = {};
    last_omega = 0;
    groups.clear();
    stage = Stage::kRunning;
    epochs.begin(episode, game->tick(), now);
    spdlog::info("world: episode {} begins (task epoch {})", episode, epochs.number());
    publishState(now);
  }

  // Plays the tick with the intents in (a missing one counts as stay) and sends the next state.
  void advance(Clock::time_point now) {
    for (const auto& [id, in] : intents.all())
      if (roster.role(id) == Role::kPursuer) groups[id] = in.group;
    const auto means = metrics.addReports(intents.all(), game->tick());
    trace.write(*game, episode, epochs.number(), groups, means.omega, means.reward);
    last_omega = means.omega;
    if (stage == Stage::kEpisodeOver) return finishEpisode(now);
    if (auto members = intents.fullTickGroups(*game, roster)) epochs.recordGroups(*members);
    const TickIntents::Moves moves = intents.moves(*game, roster);
    missing += moves.missing;
    const std::vector<std::size_t> evaders = evadersOnGrid(*game);
    last_report = game->applyTick(moves.actions);
    metrics.addTick(*game, evaders, last_report);
    const bool expired = game->tick() - epochs.startTick() >= scenario.episodes.life;
    const bool over = game->activeEvaders() == 0 || game->tick() >= scenario.episodes.max_ticks;
    // A lost evader's task is gone as a captured one's is: the pursuers re-form over the tasks left.
    if (!over && (!last_report.captured.empty() || expired || evader_left))
      epochs.begin(episode, game->tick(), now);
    evader_left = false;
    if (over) stage = Stage::kEpisodeOver;
    if (!sender.hold(now)) publishState(now);
  }

  void finishEpisode(Clock::time_point now) {
    const EpisodeRecord& record = metrics.finish(*game, now);
    run.episodes.push_back(record);
    spdlog::info("world: episode {} over after {} ticks, {} captured", episode, record.ticks,
                 record.captured);
    if (episode < options.episodes) return beginEpisode(now);
    stage = Stage::kRunOver;
    last_report = {};
    publishState(now);
  }

  void maybeAdvance(Clock::time_point now) {
    if (!playing(stage) || sender.heldUntil()) return;  // held: the next state waits for its time
    if (intents.complete(*game, roster)) advance(now);
  }

  void onIntent(const protocol::MoveIntentMsg& m, Clock::time_point now) {
    if (!roster.inScenario(m.agent_id))
      return reject("an intent for an agent not in the scenario", agentText(m.agent_id));
    roster.signOfLife(m.agent_id, now);
    if (!playing(stage)) return;
    if (!roster.live(m.agent_id))
      return;  // lost: it stays put until it leaves the grid at the end of the tick
    const IntentCheck check = checkIntent(m, episode, *game, roster.role(m.agent_id));
    if (check.verdict == IntentCheck::Verdict::kRefuse) return reject(check.reason, check.detail);
    if (check.verdict == IntentCheck::Verdict::kIgnore) return;
    const TickIntents::Added added = intents.add(m);
    if (added == TickIntents::Added::kConflicting)
      reject("a second, different intent for one tick", agentText(m.agent_id));
    if (added != TickIntents::Added::kFresh) return;
    if (m.refused > 0) run.refused.agents[m.agent_id] = m.refused;
    maybeAdvance(now);
  }

  void onCommit(const protocol::RoleCommitMsg& m, Clock::time_point now) {
    if (!roster.isPursuer(m.agent_id))
      return reject("a commit from an id that is not a pursuer of the scenario",
                    "id " + std::to_string(m.agent_id));
    roster.signOfLife(m.agent_id, now);
    epochs.onCommit(m, now);
  }

  // A map on the domain that this world did not write: another world runs there (a second run on the
  // same domain id, or a forgery). Its agents and ours refuse each other's world samples; reported once per
  // participant as an error, recorded in the results, every later map of it counted as refused.
  void onOtherWorld(const protocol::GridMapMsg& m) {
    if (other_worlds.emplace(from, m).second) {
      spdlog::error(
          "world: another world writes on this domain: participant {}, scenario '{}', run {}; the agents of "
          "this run follow this world (the writer of the first map they read) and refuse its samples",
          from.text(), m.scenario, m.run_id);
      run.other_worlds.push_back({from.text(), m.scenario, m.run_id});
    }
    reject("the map of another world on the domain", "participant " + from.text());
  }

  // An advert or a proposal: the world reads them only as signs of life (DESIGN §7).
  void onCoalitionMessage(std::uint32_t sender_id, Clock::time_point now) {
    if (roster.isPursuer(sender_id)) roster.signOfLife(sender_id, now);
  }

  // Declares `id` lost (DESIGN §7): it is no longer awaited, stays put and leaves the grid at the end of
  // this tick; logged once and recorded in the results.
  void declareLost(std::uint32_t id, std::chrono::milliseconds silent, LossReason reason,
                   std::uint64_t new_nonce = 0) {
    const bool was_on_grid = onGrid(id);
    const WorldRoster::At at{episode, game ? game->tick() : 0, was_on_grid};
    intents.erase(id);
    if (game) game->leave(id);
    if (was_on_grid && roster.role(id) == Role::kEvader) evader_left = true;
    run.lost.push_back(roster.declareLost(id, reason, at, silent, new_nonce));
  }

  void expireLeases(Clock::time_point now) {
    for (const auto& [id, silent] : roster.presence().overdue(now))
      declareLost(id, silent, LossReason::kLease);
  }

  void onStatus(const protocol::AgentStatusMsg& m, Clock::time_point now) {
    if (m.agent_id == protocol::kClaimKey) return;  // an agent still claiming an id (`--id auto`)
    if (!roster.inScenario(m.agent_id))
      return reject("a heartbeat from an agent not in the scenario", agentText(m.agent_id));
    if (m.nonce == 0 && options.use_leases)
      return reject("a heartbeat without a nonce", roster.who(m.agent_id));
    const auto silent = roster.presence().silentFor(m.agent_id, now);
    const auto news = roster.presence().onHeartbeat(m, now);
    if (news.duplicate) roster.onDuplicate(m, stage != Stage::kWaitingForAgents);
    if (options.use_leases && news.replaced && playing(stage))
      declareLost(m.agent_id, silent, LossReason::kReplaced, m.nonce);
    else if (news.back)
      roster.announceBack(m.agent_id);
    if (!roster.joinedThisRun(m, options.seed)) return;
    if (stage == Stage::kWaitingForAgents) beginWhenReady(now);
  }

  // While waiting: the first episode begins once every agent joined, every pursuer hears every other and
  // the observers asked for are matched.
  void beginWhenReady(Clock::time_point now) {
    if (!roster.presence().startProblems(now).empty()) return;
    if (!agents_said)
      spdlog::info("world: all {} agents present, the pursuers hear each other", roster.size());
    agents_said = true;
    if (!observers.ready(roster.size())) return;
    beginEpisode(now);
    observers.firstStateOut(kObserverAck);
  }

  // At the start-up deadline with problems left: the run is refused, and the agents are told so.
  void refuse(Clock::time_point now) {
    const std::string within = " within " + std::to_string(options.startup.count()) + " ms";
    const auto problems = roster.presence().startProblems(now);
    const std::string unseen = observers.problem(roster.size());
    refusal = problems.empty() ? "the observers did not come" + within + ": " + unseen
                               : "not every agent reached every other" + within + ":";
    for (const std::string& line : problems) refusal += "\n  " + line;
    if (!problems.empty() && !unseen.empty()) refusal += "\n  " + unseen;
    spdlog::error("world: refusing to start the run: {}", refusal);
    stage = Stage::kRefused;
    publishState(now);
  }

  // While waiting for the agents: the start-up deadline, the observers (who send nothing), and the map
  // repeated once some agents joined.
  void waitForAgents(Clock::time_point now) {
    if (now >= startup_deadline) return refuse(now);
    if (agents_said) {
      beginWhenReady(now);
      if (stage != Stage::kWaitingForAgents) return;
    }
    if (now >= next_map && roster.presence().anyJoined()) {
      (void)bus.publish(map);
      next_map = now + kMapRepeat;
    }
  }
};

WorldServer::WorldServer(const world::Scenario& scenario, WorldOptions options, dds::Bus& bus,
                         std::ostream* trace)
    : s_(std::make_unique<State>(scenario, std::move(options), bus, trace)) {}
WorldServer::~WorldServer() = default;

void WorldServer::start(Clock::time_point now) {
  s_->map = mapOf(s_->scenario, s_->options, s_->scenario_digest);
  (void)s_->bus.publish(s_->map);
  s_->next_map = now + kMapRepeat;
  s_->startup_deadline = now + s_->options.startup;
  if (!s_->options.use_leases) s_->beginEpisode(now);
}

void WorldServer::handle(const dds::Delivery& delivery, Clock::time_point now) {
  const protocol::Message& message = delivery.message;
  s_->from = delivery.sender;
  s_->now = now;
  if (Status valid = dds::wellFormed(message); !valid)
    return s_->reject(
        "a malformed " + std::string(protocol::topicName(protocol::topicOf(message))) + " sample",
        valid.error().message);
  if (auto* other = std::get_if<protocol::GridMapMsg>(&message)) return s_->onOtherWorld(*other);
  if (auto* in = std::get_if<protocol::MoveIntentMsg>(&message))
    s_->onIntent(*in, now);
  else if (auto* c = std::get_if<protocol::RoleCommitMsg>(&message))
    s_->onCommit(*c, now);
  else if (auto* st = std::get_if<protocol::AgentStatusMsg>(&message))
    s_->onStatus(*st, now);
  else if (std::holds_alternative<protocol::SkillAdvertMsg>(message) ||
           std::holds_alternative<protocol::RoleProposalMsg>(message))
    s_->onCoalitionMessage(protocol::keyOf(message), now);
}

void WorldServer::tick(Clock::time_point now) {
  auto& s = *s_;
  if (s.stage == Stage::kWaitingForAgents) return s.waitForAgents(now);
  if (!playing(s.stage)) return;
  if (s.options.use_leases) s.expireLeases(now);
  if (const auto& held = s.sender.heldUntil()) {
    if (now >= *held) s.publishState(now);
    return;
  }
  if (s.options.use_leases && s.sender.resendIfDue(now))
    spdlog::info("world: tick {} of episode {}: state sent again, intents still missing", s.game->tick(),
                 s.episode);
  if (now >= s.sender.deadline()) {
    spdlog::warn("world: tick {} of episode {}: intents missing after the deadline; they count as stay",
                 s.game->tick(), s.episode);
    return s.advance(now);
  }
  s.maybeAdvance(now);  // a lost agent may have been the last one awaited
}

bool WorldServer::finished() const { return ended(s_->stage); }
const std::string& WorldServer::refusal() const { return s_->refusal; }
std::vector<std::uint32_t> WorldServer::duplicatedEvaders() const {
  const auto& ids = s_->roster.duplicatedEvaders();
  return {ids.begin(), ids.end()};
}
const RunResult& WorldServer::result() const { return s_->run; }
std::uint32_t WorldServer::episode() const { return s_->episode; }
std::uint32_t WorldServer::currentTick() const { return s_->game ? s_->game->tick() : 0; }
std::uint64_t WorldServer::missingIntents() const { return s_->missing; }
std::uint64_t WorldServer::rejectedMessages() const { return s_->refusals.total(); }
const RefusalLog& WorldServer::refusals() const { return s_->refusals; }
void WorldServer::flushRefusals() { s_->refusals.flush(); }
Clock::time_point WorldServer::nextDeadline() const {
  if (const auto& held = s_->sender.heldUntil()) return *held;
  if (s_->stage == Stage::kWaitingForAgents) return s_->startup_deadline;
  return s_->options.use_leases ? std::min(s_->sender.deadline(), s_->sender.nextResend())
                                : s_->sender.deadline();
}

}  // namespace pursuit::runtime
