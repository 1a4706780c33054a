#include "pursuit/runtime/world_server.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>

#include "pursuit/dds/validate.hpp"
#include "pursuit/runtime/spawn.hpp"
#include "pursuit/world/scenario_description.hpp"
#include "world_presence.hpp"

namespace pursuit::runtime {

using dds::Clock;
using world::Agent;
using world::Role;

namespace {
// While it waits for its agents and some have joined, the world repeats its map, so that those hear the
// world (their --world-timeout-ms) before the first state. Nobody joined: the map goes out once (late
// observers get it from the transient-local history).
constexpr auto kMapRepeat = std::chrono::milliseconds(1000);

std::map<std::uint32_t, Role> rolesOf(const world::Scenario& sc) {
  std::map<std::uint32_t, Role> roles;
  for (const auto& p : sc.pursuers) roles[p.id] = Role::kPursuer;
  for (const auto& e : sc.evaders) roles[e.id] = Role::kEvader;
  return roles;
}

std::uint64_t millisecondsOf(std::chrono::milliseconds d) { return static_cast<std::uint64_t>(std::max<std::int64_t>(0, d.count())); }
}  // namespace

struct WorldServer::State {
  State(const world::Scenario& sc, WorldOptions o, dds::Bus& b, std::ostream* t)
      : scenario(sc), options(std::move(o)), bus(b), trace(t), roles(rolesOf(sc)),
        scenario_digest(world::scenarioDigest(sc)), presence(roles, scenario_digest, options.lease) {
    run.scenario = sc.name;
    run.seed = options.seed;
    run.coalition = options.coalition;
    run.planner = sc.planner.kind;
    run.spawn = options.random_spawn ? "random" : "scenario";
    run.max_ticks = sc.episodes.max_ticks;
  }

  const world::Scenario& scenario;
  WorldOptions options;
  dds::Bus& bus;
  std::ostream* trace;
  const std::map<std::uint32_t, Role> roles;

  const std::uint64_t scenario_digest;
  WorldPresence presence;  // who the world hears (with leases only)
  protocol::GridMapMsg map;     // as published, repeated while the world waits for its agents
  Clock::time_point next_map{};

  enum class Stage { kWaitingForAgents, kRunning, kEpisodeOver, kRunOver, kRefused } stage = Stage::kWaitingForAgents;
  std::unique_ptr<world::Game> game;
  std::uint32_t episode = 0;
  std::uint32_t task_epoch = 0;
  std::uint32_t epoch_start_tick = 0;
  world::TickReport last_report;
  std::map<std::uint32_t, protocol::MoveIntentMsg> intents;  // for the current tick
  std::map<std::uint32_t, std::int32_t> groups;         // last group each pursuer announced
  Clock::time_point deadline{};
  Clock::time_point startup_deadline{};
  Clock::time_point last_publish{};
  // The state last published, sent again while intents are missing (DESIGN §7): a reader's history can
  // lose it under a flood of other writers' samples on the same topic (keep-last), and the agent would
  // then never answer it.
  protocol::WorldStateMsg last_state;
  Clock::time_point next_repeat{};
  std::uint64_t repeats = 0;
  std::optional<Clock::time_point> held_until;  // the next state, paced (min_tick), goes out then
  std::set<std::uint32_t> duplicated_evaders;                  // two processes played them during the run
  std::set<std::pair<std::uint32_t, std::uint64_t>> reported;  // (agent, what) already logged once
  std::string refusal;  // why the run was not started
  bool evader_left = false;  // an evader on the grid was lost during this tick: a new task epoch
  std::uint64_t missing = 0;

  // Metrics of the episode being played.
  EpisodeRecord record;
  double omega_sum = 0, reward_sum = 0, utility_sum = 0;
  std::uint32_t omega_ticks = 0, reward_count = 0, utility_count = 0;
  int epoch_index = -1;  // into run.epochs
  Clock::time_point epoch_began{};
  Clock::time_point episode_began{};
  bool epoch_groups_known = false;
  struct CommitSeen {
    std::uint32_t round = 0;
    std::uint32_t deliveries = 0;
  };
  std::map<std::uint32_t, CommitSeen> epoch_commits;  // each pursuer's latest commit of the epoch
  RunResult run;

  bool live(std::uint32_t id) const { return !options.use_leases || !presence.lost(id); }
  std::string who(std::uint32_t id) const {
    return (roles.at(id) == Role::kPursuer ? "pursuer " : "evader ") + std::to_string(id);
  }
  bool onGrid(std::uint32_t id) const {
    const int k = game ? game->indexOf(id) : -1;
    return k >= 0 && game->agents()[static_cast<std::size_t>(k)].active;
  }

  RefusalLog refusals{"world"};
  dds::Sender from;         // the writer of the sample being handled
  Clock::time_point now{};  // when it was received
  std::map<dds::Sender, protocol::GridMapMsg> other_worlds;  // maps of other worlds heard on the domain

  void reject(std::string_view reason, const std::string& detail) {
    refusals.refuse(from, reason, detail, now);
    run.refused.world = refusals.byReason();
  }

  // The agents that must answer the current state.
  std::vector<std::uint32_t> expected() const {
    std::vector<std::uint32_t> ids;
    for (const Agent& a : game->agents())
      if (a.active && live(a.id)) ids.push_back(a.id);
    return ids;
  }

  void publishState(Clock::time_point now) {
    protocol::WorldStateMsg m;
    m.episode = episode;
    m.tick = game ? game->tick() : 0;
    m.task_epoch = task_epoch;
    m.digest = game ? game->digest() : 0;
    m.run_id = options.run_id;
    m.phase = stage == Stage::kRefused       ? protocol::Phase::kRefused
              : stage == Stage::kRunOver     ? protocol::Phase::kRunOver
              : stage == Stage::kEpisodeOver ? protocol::Phase::kEpisodeOver
                                             : protocol::Phase::kRunning;
    if (game)
      for (const Agent& a : game->agents()) {
        if (!a.active) continue;
        auto g = groups.find(a.id);
        m.agents.push_back({a.id, static_cast<std::uint8_t>(a.role), static_cast<std::int16_t>(a.pos.x),
                            static_cast<std::int16_t>(a.pos.y), g == groups.end() ? -1 : g->second});
      }
    m.captured = last_report.captured;
    m.refused = last_report.refused;
    m.epoch_start_tick = epoch_start_tick;
    (void)bus.publish(m);
    intents.clear();
    deadline = now + options.intent_timeout;
    last_publish = now;
    next_repeat = now + options.intent_timeout / 4;
    last_state = std::move(m);
    held_until.reset();
  }

  void beginEpoch(Clock::time_point now) {
    ++task_epoch;
    epoch_start_tick = game->tick();
    EpochRecord e;
    e.episode = episode;
    e.task_epoch = task_epoch;
    e.start_tick = game->tick();
    e.rounds = 0;
    run.epochs.push_back(e);
    epoch_index = static_cast<int>(run.epochs.size()) - 1;
    epoch_began = now;
    epoch_groups_known = false;
    epoch_commits.clear();
  }

  void beginEpisode(Clock::time_point now) {
    std::set<std::uint32_t> absent;
    if (options.use_leases) {
      if (episode > 0) expireLeases(now);
      absent = presence.beginEpisode(now);  // the lost that came back play again, the others miss it
    }
    ++episode;
    game = std::make_unique<world::Game>(scenario.grid,
                                         spawnAgents(scenario, options.random_spawn, options.seed, episode, absent));
    record = EpisodeRecord{};
    episode_began = now;
    record.episode = episode;
    record.absent.assign(absent.begin(), absent.end());
    for (std::uint32_t id : absent)
      spdlog::warn("world: episode {} begins without {}: lost, and not heard since", episode, who(id));
    for (const auto& e : scenario.evaders) record.capture_times[e.id] = std::nullopt;
    omega_sum = reward_sum = utility_sum = 0;
    omega_ticks = reward_count = utility_count = 0;
    last_report = {};
    groups.clear();
    stage = Stage::kRunning;
    beginEpoch(now);
    spdlog::info("world: episode {} begins (task epoch {})", episode, task_epoch);
    publishState(now);
  }

  // The reports that the intents of this state carry: what the previous tick did to each pursuer.
  void accumulateReports() {
    double omega_tick = 0, reward_tick = 0;
    int playing = 0;
    for (const auto& [id, in] : intents) {
      if (!in.played) continue;
      reward_sum += in.reward;
      ++reward_count;
      reward_tick += in.reward;
      omega_tick += in.omega;
      ++playing;
    }
    if (playing > 0 && game->tick() > 0) {
      omega_sum += omega_tick / playing;
      ++omega_ticks;
    }
    writeTrace(playing > 0 ? omega_tick / playing : 0.0, playing > 0 ? reward_tick / playing : 0.0);
  }

  // One line per tick: the pursuers' mean Ω and mean reward that the intents of this state report (what
  // the previous tick did), the evaders' mean utility in this state (free neighbours / 4), the agents.
  void writeTrace(double omega, double reward) {
    if (!trace) return;
    double utility = 0;
    int evaders = 0;
    for (const Agent& a : game->agents()) {
      if (!a.active || a.role != Role::kEvader) continue;
      int free = 0;
      for (world::Cell n : world::neighbours(a.pos)) free += game->blocked(n) ? 0 : 1;
      utility += free / 4.0;
      ++evaders;
    }
    std::ostringstream line;
    line << "{\"episode\":" << episode << ",\"tick\":" << game->tick() << ",\"task_epoch\":" << task_epoch
         << ",\"omega\":" << omega << ",\"reward\":" << reward
         << ",\"evader_utility\":" << (evaders > 0 ? utility / evaders : 0.0) << ",\"agents\":[";
    bool first = true;
    for (const Agent& a : game->agents()) {
      if (!a.active) continue;
      auto g = groups.find(a.id);
      line << (first ? "" : ",") << "[" << a.id << "," << static_cast<int>(a.role) << "," << a.pos.x << ","
           << a.pos.y << "," << (g == groups.end() ? -1 : g->second) << "]";
      first = false;
    }
    line << "]}\n";
    *trace << line.str();
    if (options.flush_trace) trace->flush();
  }

  // The groups of a tick in which every live pursuer on the grid answered: the epoch's first such tick
  // gives its initial groups, the last one the groups finally played (they differ after a re-coalition).
  void recordEpochGroups() {
    if (epoch_index < 0) return;
    std::map<std::uint32_t, std::vector<std::uint32_t>> members;
    bool any = false;
    for (const Agent& a : game->agents()) {
      if (!a.active || a.role != Role::kPursuer || !live(a.id)) continue;
      auto in = intents.find(a.id);
      if (in == intents.end()) return;  // not a full tick
      if (in->second.group >= 0) members[static_cast<std::uint32_t>(in->second.group)].push_back(a.id);
      any = true;
    }
    if (!any) return;  // no pursuer left on the grid: what was played stays recorded
    auto& e = run.epochs[static_cast<std::size_t>(epoch_index)];
    e.groups.clear();
    for (auto& [evader, ids] : members) e.groups.push_back({evader, ids});
    if (!epoch_groups_known) e.initial_groups = e.groups;
    epoch_groups_known = true;
  }

  void advance(Clock::time_point now) {
    for (const auto& [id, in] : intents)
      if (roles.at(id) == Role::kPursuer) groups[id] = in.group;
    accumulateReports();
    if (stage == Stage::kEpisodeOver) {
      finishEpisode(now);
      return;
    }
    recordEpochGroups();
    std::vector<world::Action> actions(game->agents().size(), world::Action::kStay);
    for (std::size_t k = 0; k < game->agents().size(); ++k) {
      const Agent& a = game->agents()[k];
      if (!a.active) continue;
      auto it = intents.find(a.id);
      if (it == intents.end()) {
        if (live(a.id)) ++missing;  // a lost agent's stay is not a missed deadline
        continue;
      }
      actions[k] = static_cast<world::Action>(it->second.action);
    }
    std::vector<std::size_t> evaders_before;
    for (std::size_t k = 0; k < game->agents().size(); ++k)
      if (game->agents()[k].role == Role::kEvader && game->agents()[k].active) evaders_before.push_back(k);
    last_report = game->applyTick(actions);
    for (std::size_t k : evaders_before) {
      int free = 0;
      for (world::Cell n : world::neighbours(game->agents()[k].pos)) free += game->blocked(n) ? 0 : 1;
      utility_sum += free / 4.0;
      ++utility_count;
    }
    record.refused_moves += static_cast<std::uint32_t>(last_report.refused.size());
    for (std::uint32_t id : last_report.captured) {
      record.capture_times[id] = game->tick();
      ++record.captured;
      spdlog::info("world: evader {} captured at tick {} of episode {}", id, game->tick(), episode);
    }
    const bool expired = game->tick() - epoch_start_tick >= scenario.episodes.life;
    const bool over = game->activeEvaders() == 0 || game->tick() >= scenario.episodes.max_ticks;
    // A lost evader's task is gone as a captured one's is: the pursuers re-form over the tasks left.
    if (!over && (!last_report.captured.empty() || expired || evader_left)) beginEpoch(now);
    evader_left = false;
    if (over) stage = Stage::kEpisodeOver;
    if (options.min_tick.count() > 0 && now < last_publish + options.min_tick) held_until = last_publish + options.min_tick;
    else publishState(now);
  }

  void finishEpisode(Clock::time_point now) {
    record.ticks = game->tick();
    record.mean_omega = omega_ticks ? omega_sum / omega_ticks : 0.0;
    record.mean_reward = reward_count ? reward_sum / reward_count : 0.0;
    record.mean_evader_utility = utility_count ? utility_sum / utility_count : 0.0;
    record.digest = game->digest();
    record.wall_us = static_cast<std::uint64_t>(
        std::chrono::duration_cast<std::chrono::microseconds>(now - episode_began).count());
    run.episodes.push_back(record);
    spdlog::info("world: episode {} over after {} ticks, {} captured", episode, record.ticks, record.captured);
    if (episode < options.episodes) {
      beginEpisode(now);
    } else {
      stage = Stage::kRunOver;
      last_report = {};
      publishState(now);
    }
  }

  void maybeAdvance(Clock::time_point now) {
    if (stage != Stage::kRunning && stage != Stage::kEpisodeOver) return;
    if (held_until) return;  // the next state is applied, waiting for its time
    for (std::uint32_t id : expected())
      if (!intents.count(id)) return;
    advance(now);
  }

  void onIntent(const protocol::MoveIntentMsg& m, Clock::time_point now) {
    auto role = roles.find(m.agent_id);
    if (role == roles.end()) return reject("an intent for an agent not in the scenario", "agent " + std::to_string(m.agent_id));
    signOfLife(m.agent_id, now);
    if (stage != Stage::kRunning && stage != Stage::kEpisodeOver) return;
    if (!live(m.agent_id)) return;  // lost: it stays put until it leaves the grid at the end of the tick
    if (m.episode != episode || m.tick != game->tick()) {
      if (m.episode > episode || (m.episode == episode && m.tick > game->tick()))
        reject("an intent for a future tick", "agent " + std::to_string(m.agent_id) + ", tick " + std::to_string(m.tick));
      else if (m.episode < episode || m.tick + 1 < game->tick())  // the last tick's may cross the new state
        reject("an intent for a past tick", "agent " + std::to_string(m.agent_id) + ", tick " + std::to_string(m.tick) +
                                                  " (now " + std::to_string(game->tick()) + ")");
      return;
    }
    const int k = game->indexOf(m.agent_id);
    if (k < 0 || !game->agents()[static_cast<std::size_t>(k)].active)
      return reject("an intent from an agent not on the grid", "agent " + std::to_string(m.agent_id));
    if (m.played && !(m.omega >= 0.1 && m.omega <= 1.0))
      return reject("an intent with omega outside [0.1, 1]", "agent " + std::to_string(m.agent_id) + ", omega " + std::to_string(m.omega));
    if (role->second == Role::kEvader && (m.played || m.group != -1))
      return reject("an evader's intent reporting a pursuer's role", "evader " + std::to_string(m.agent_id));
    auto [it, fresh] = intents.emplace(m.agent_id, m);
    if (fresh && m.refused > 0) run.refused.agents[m.agent_id] = m.refused;
    if (!fresh) {
      if (it->second.action != m.action) reject("a second, different intent for one tick", "agent " + std::to_string(m.agent_id));
      return;
    }
    maybeAdvance(now);
  }

  void onCommit(const protocol::RoleCommitMsg& m, Clock::time_point now) {
    if (!roles.count(m.agent_id) || roles.at(m.agent_id) != Role::kPursuer)
      return reject("a commit from an id that is not a pursuer of the scenario", "id " + std::to_string(m.agent_id));
    signOfLife(m.agent_id, now);
    if (epoch_index < 0 || m.epoch != task_epoch) return;
    auto& e = run.epochs[static_cast<std::size_t>(epoch_index)];
    auto [seen, fresh] = epoch_commits.try_emplace(m.agent_id, CommitSeen{m.round, m.deliveries});
    if (!fresh && m.round >= seen->second.round) seen->second = {m.round, m.deliveries};
    e.deliveries = 0;
    for (const auto& [id, c] : epoch_commits) e.deliveries += c.deliveries;
    e.rounds = std::max(e.rounds, m.round + 1);
    if (m.round + 1 == e.rounds) {  // the highest round so far
      e.tsd = m.tsd;
      e.view = m.view;
    }
    e.agreement_us = static_cast<std::uint64_t>(
        std::chrono::duration_cast<std::chrono::microseconds>(now - epoch_began).count());
  }

  // A map on the domain that this world did not write: another world runs there (a second run on the
  // same domain id, or a forgery). Its agents and ours refuse each other's world samples; reported once per
  // participant as an error, recorded in the results, every later map of it counted as refused.
  void onOtherWorld(const protocol::GridMapMsg& m) {
    if (other_worlds.emplace(from, m).second) {
      spdlog::error("world: another world writes on this domain: participant {}, scenario '{}', run {}; the agents of "
                    "this run follow this world (the writer of the first map they read) and refuse its samples",
                    from.text(), m.scenario, m.run_id);
      run.other_worlds.push_back({from.text(), m.scenario, m.run_id});
    }
    reject("the map of another world on the domain", "participant " + from.text());
  }

  // An advert or a proposal: the world reads them only as signs of life (DESIGN §7).
  void onCoalitionMessage(std::uint32_t sender, Clock::time_point now) {
    auto role = roles.find(sender);
    if (role != roles.end() && role->second == Role::kPursuer) signOfLife(sender, now);
  }

  // Any message of an agent that joined renews its presence; a lost one is back for the next episode.
  void signOfLife(std::uint32_t id, Clock::time_point now) {
    if (!options.use_leases) return;
    if (presence.renew(id, now)) announceBack(id);
  }

  void announceBack(std::uint32_t id) {
    spdlog::warn("world: {} is heard again: it plays again from the start of the next episode", who(id));
  }

  // Declares `id` lost (DESIGN §7): it is no longer awaited, stays put and leaves the grid at the end of
  // this tick; logged once and recorded in the results.
  void declareLost(std::uint32_t id, std::chrono::milliseconds silent, const std::string& reason,
                   std::uint64_t new_nonce = 0) {
    const bool was_on_grid = onGrid(id);
    presence.markLost(id, reason == "replaced");
    intents.erase(id);
    if (game) game->leave(id);
    if (was_on_grid && roles.at(id) == Role::kEvader) evader_left = true;
    const std::uint32_t tick = game ? game->tick() : 0;
    run.lost.push_back({id, roles.at(id) == Role::kPursuer ? "pursuer" : "evader", episode, tick, millisecondsOf(silent), reason});
    const std::string where = was_on_grid ? "it leaves the grid at the end of tick " + std::to_string(tick) + " of episode " +
                                                std::to_string(episode)
                                          : "it was off the grid (tick " + std::to_string(tick) + " of episode " +
                                                std::to_string(episode) + ")";
    if (reason == "replaced")
      spdlog::warn("world: {} lost: another process (nonce {}) announces itself under its id, the one that played it "
                   "was silent for {} ms; {}, and the new process plays from the start of the next episode",
                   who(id), new_nonce, silent.count(), where);
    else
      spdlog::warn("world: {} lost: silent for {} ms (lease {} ms); {}", who(id), silent.count(), options.lease.count(), where);
  }

  void expireLeases(Clock::time_point now) {
    for (const auto& [id, silent] : presence.overdue(now)) declareLost(id, silent, "lease");
  }

  // Logs `what` once per agent and kind (`kind` tells the kinds apart), as an error.
  void reportOnce(std::uint32_t id, std::uint64_t kind, const std::string& what) {
    if (reported.insert({id, kind}).second) spdlog::error("world: {}", what);
  }

  void onStatus(const protocol::AgentStatusMsg& m, Clock::time_point now) {
    if (m.agent_id == protocol::kClaimKey) return;  // an agent still claiming an id (`--id auto`)
    auto role = roles.find(m.agent_id);
    if (role == roles.end()) return reject("a heartbeat from an agent not in the scenario", "agent " + std::to_string(m.agent_id));
    const std::string name = who(m.agent_id);
    if (m.nonce == 0 && options.use_leases) return reject("a heartbeat without a nonce", name);
    const auto silent = presence.silentFor(m.agent_id, now);
    const auto news = presence.onHeartbeat(m, now);
    if (news.duplicate) {
      // Pursuers settle it themselves (the higher nonce stops); evaders do not read heartbeats, so a run
      // in which two of them played one id is reported as failed.
      if (role->second == Role::kEvader && stage != Stage::kWaitingForAgents) duplicated_evaders.insert(m.agent_id);
      reportOnce(m.agent_id, m.nonce,
                 "two processes play " + name + " (nonce " + std::to_string(m.nonce) + " and another, heard in turn): "
                     "agent ids must be unique; " +
                     (role->second == Role::kPursuer ? "the one with the higher nonce stops"
                                                     : "this run's results are not to be trusted"));
    }
    if (options.use_leases && news.replaced && (stage == Stage::kRunning || stage == Stage::kEpisodeOver))
      declareLost(m.agent_id, silent, "replaced", m.nonce);
    else if (news.back)
      announceBack(m.agent_id);
    if (m.stage == protocol::AgentStage::kRefused)
      return reportOnce(m.agent_id, 1, name + " refused to join: its scenario or flags differ from the world's (its log says how)");
    if (m.stage != protocol::AgentStage::kJoined) return;
    if (m.scenario_digest != scenario_digest)
      return reportOnce(m.agent_id, 2, name + " plays a different scenario (digest " + std::to_string(m.scenario_digest) +
                                           ", the world's " + std::to_string(scenario_digest) + "): not counted");
    if (m.seed != options.seed)
      reportOnce(m.agent_id, 3, name + " plays with seed " + std::to_string(m.seed) + ", not the run's " +
                                    std::to_string(options.seed) + " (told so with --seed): this run will not "
                                    "reproduce `pursuit sim --seed " + std::to_string(options.seed) + "`");
    if (stage == Stage::kWaitingForAgents && presence.startProblems(now).empty()) {
      spdlog::info("world: all {} agents present, the pursuers hear each other", roles.size());
      beginEpisode(now);
    }
  }

  // At the start-up deadline with problems left: the run is refused, and the agents are told so.
  void refuse(Clock::time_point now) {
    const auto lines = presence.startProblems(now);
    refusal = "not every agent reached every other within " + std::to_string(options.startup.count()) + " ms:";
    for (const std::string& line : lines) refusal += "\n  " + line;
    spdlog::error("world: refusing to start the run: {}", refusal);
    stage = Stage::kRefused;
    publishState(now);
  }
};

WorldServer::WorldServer(const world::Scenario& scenario, WorldOptions options, dds::Bus& bus, std::ostream* trace)
    : s_(std::make_unique<State>(scenario, std::move(options), bus, trace)) {}
WorldServer::~WorldServer() = default;

void WorldServer::start(Clock::time_point now) {
  protocol::GridMapMsg& map = s_->map;
  map.width = static_cast<std::uint16_t>(s_->scenario.grid.width());
  map.height = static_cast<std::uint16_t>(s_->scenario.grid.height());
  map.cells = s_->scenario.grid.cells();
  map.scenario = s_->scenario.name.substr(0, 64);
  map.run_id = s_->options.run_id;
  map.seed = s_->options.seed;
  map.coalition = s_->options.coalition;
  map.planner = s_->scenario.planner.kind;
  map.scenario_text = world::scenarioText(s_->scenario);
  map.scenario_digest = s_->scenario_digest;
  (void)s_->bus.publish(map);
  s_->next_map = now + kMapRepeat;
  s_->startup_deadline = now + s_->options.startup;
  if (!s_->options.use_leases) s_->beginEpisode(now);
}

void WorldServer::handle(const dds::Delivery& delivery, Clock::time_point now) {
  const protocol::Message& message = delivery.message;
  s_->from = delivery.sender;
  s_->now = now;
  if (Status valid = dds::wellFormed(message); !valid)
    return s_->reject("a malformed " + std::string(protocol::topicName(protocol::topicOf(message))) + " sample",
                      valid.error().message);
  if (auto* other = std::get_if<protocol::GridMapMsg>(&message)) return s_->onOtherWorld(*other);
  if (auto* in = std::get_if<protocol::MoveIntentMsg>(&message)) s_->onIntent(*in, now);
  else if (auto* c = std::get_if<protocol::RoleCommitMsg>(&message)) s_->onCommit(*c, now);
  else if (auto* st = std::get_if<protocol::AgentStatusMsg>(&message)) s_->onStatus(*st, now);
  else if (std::holds_alternative<protocol::SkillAdvertMsg>(message) || std::holds_alternative<protocol::RoleProposalMsg>(message))
    s_->onCoalitionMessage(protocol::keyOf(message), now);
}

void WorldServer::tick(Clock::time_point now) {
  auto& s = *s_;
  if (s.stage == State::Stage::kWaitingForAgents) {
    if (now >= s.startup_deadline) return s.refuse(now);
    if (now >= s.next_map && s.presence.anyJoined()) {
      (void)s.bus.publish(s.map);
      s.next_map = now + kMapRepeat;
    }
    return;
  }
  if (s.stage == State::Stage::kRefused) return;
  if (s.options.use_leases && (s.stage == State::Stage::kRunning || s.stage == State::Stage::kEpisodeOver))
    s.expireLeases(now);
  if (s.held_until) {
    if (now >= *s.held_until) s.publishState(now);
    return;
  }
  if ((s.stage == State::Stage::kRunning || s.stage == State::Stage::kEpisodeOver) && now >= s.next_repeat &&
      now < s.deadline && s.options.use_leases) {
    (void)s.bus.publish(s.last_state);  // the agents that answered ignore it; one that never read it answers now
    s.next_repeat = now + s.options.intent_timeout / 4;
    ++s.repeats;
    spdlog::info("world: tick {} of episode {}: state sent again, intents still missing", s.game->tick(), s.episode);
  }
  if ((s.stage == State::Stage::kRunning || s.stage == State::Stage::kEpisodeOver) && now >= s.deadline) {
    spdlog::warn("world: tick {} of episode {}: intents missing after the deadline; they count as stay",
                 s.game->tick(), s.episode);
    s.advance(now);
    return;
  }
  s.maybeAdvance(now);  // a lost agent may have been the last one awaited
}

bool WorldServer::finished() const {
  return s_->stage == State::Stage::kRunOver || s_->stage == State::Stage::kRefused;
}
const std::string& WorldServer::refusal() const { return s_->refusal; }
std::vector<std::uint32_t> WorldServer::duplicatedEvaders() const {
  return {s_->duplicated_evaders.begin(), s_->duplicated_evaders.end()};
}
const RunResult& WorldServer::result() const { return s_->run; }
std::uint32_t WorldServer::episode() const { return s_->episode; }
std::uint32_t WorldServer::currentTick() const { return s_->game ? s_->game->tick() : 0; }
std::uint64_t WorldServer::missingIntents() const { return s_->missing; }
std::uint64_t WorldServer::rejectedMessages() const { return s_->refusals.total(); }
const RefusalLog& WorldServer::refusals() const { return s_->refusals; }
void WorldServer::flushRefusals() { s_->refusals.flush(); }
Clock::time_point WorldServer::nextDeadline() const {
  if (s_->held_until) return *s_->held_until;
  if (s_->stage == State::Stage::kWaitingForAgents) return s_->startup_deadline;
  return s_->options.use_leases ? std::min(s_->deadline, s_->next_repeat) : s_->deadline;
}

}  // namespace pursuit::runtime
