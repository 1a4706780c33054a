#include "pursuit/runtime/world_server.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <ostream>
#include <set>
#include <sstream>

#include "pursuit/runtime/spawn.hpp"
#include "pursuit/world/scenario_description.hpp"

namespace pursuit::runtime {

using dds::Clock;
using world::Agent;
using world::Role;

struct WorldServer::State {
  State(const world::Scenario& sc, WorldOptions o, dds::Bus& b, std::ostream* t)
      : scenario(sc), options(std::move(o)), bus(b), trace(t), scenario_digest(world::scenarioDigest(sc)) {
    run.scenario = sc.name;
    run.seed = options.seed;
    run.coalition = options.coalition;
    run.planner = sc.planner.kind;
    run.spawn = options.random_spawn ? "random" : "scenario";
    run.max_ticks = sc.episodes.max_ticks;
    for (const auto& p : sc.pursuers) roles[p.id] = Role::kPursuer;
    for (const auto& e : sc.evaders) roles[e.id] = Role::kEvader;
  }

  const world::Scenario& scenario;
  WorldOptions options;
  dds::Bus& bus;
  std::ostream* trace;
  std::map<std::uint32_t, Role> roles;

  std::uint64_t scenario_digest;

  enum class Stage { kWaitingForAgents, kRunning, kEpisodeOver, kRunOver, kRefused } stage = Stage::kWaitingForAgents;
  std::unique_ptr<world::Game> game;
  std::uint32_t episode = 0;
  std::uint32_t task_epoch = 0;
  std::uint32_t epoch_start_tick = 0;
  world::TickReport last_report;
  std::map<std::uint32_t, dds::MoveIntentMsg> intents;  // for the current tick
  std::map<std::uint32_t, std::int32_t> groups;         // last group each pursuer announced
  Clock::time_point deadline{};
  Clock::time_point startup_deadline{};
  std::map<std::uint32_t, Clock::time_point> last_seen;  // agents that joined the run, by their heartbeats
  // What each agent said of itself in its last heartbeat, joined or not: for the start and its report.
  struct Presence {
    std::uint64_t nonce = 0;
    dds::AgentStage stage = dds::AgentStage::kWaitingForWorld;
    std::uint64_t scenario_digest = 0;
    std::vector<std::uint32_t> heard;  // pursuers it hears
    Clock::time_point seen{};
  };
  std::map<std::uint32_t, Presence> presence;
  std::map<std::uint32_t, Clock::time_point> duplicate_until;  // two processes heard under one id
  std::set<std::uint32_t> duplicated_evaders;                  // ... and, for evaders, during the run
  std::set<std::pair<std::uint32_t, std::uint64_t>> reported;  // (agent, what) already logged once
  std::string refusal;  // why the run was not started
  std::set<std::uint32_t> lost;
  std::uint64_t missing = 0, rejected = 0;

  // Metrics of the episode being played.
  EpisodeRecord record;
  double omega_sum = 0, reward_sum = 0, utility_sum = 0;
  std::uint32_t omega_ticks = 0, reward_count = 0, utility_count = 0;
  int epoch_index = -1;  // into run.epochs
  Clock::time_point epoch_began{};
  Clock::time_point episode_began{};
  bool epoch_groups_known = false;
  RunResult run;

  bool live(std::uint32_t id) const { return !options.use_leases || !lost.count(id); }

  void reject(const std::string& what) {
    ++rejected;
    spdlog::warn("world: {}", what);
  }

  // The agents that must answer the current state.
  std::vector<std::uint32_t> expected() const {
    std::vector<std::uint32_t> ids;
    for (const Agent& a : game->agents())
      if (a.active && live(a.id)) ids.push_back(a.id);
    return ids;
  }

  void publishState(Clock::time_point now) {
    dds::WorldStateMsg m;
    m.episode = episode;
    m.tick = game ? game->tick() : 0;
    m.task_epoch = task_epoch;
    m.digest = game ? game->digest() : 0;
    m.run_id = options.run_id;
    m.phase = stage == Stage::kRefused       ? dds::Phase::kRefused
              : stage == Stage::kRunOver     ? dds::Phase::kRunOver
              : stage == Stage::kEpisodeOver ? dds::Phase::kEpisodeOver
                                             : dds::Phase::kRunning;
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
    bus.publish(m);
    intents.clear();
    deadline = now + options.intent_timeout;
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
  }

  void beginEpisode(Clock::time_point now) {
    ++episode;
    game = std::make_unique<world::Game>(scenario.grid, spawnAgents(scenario, options.random_spawn, options.seed, episode));
    record = EpisodeRecord{};
    episode_began = now;
    record.episode = episode;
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
    double omega_tick = 0;
    int playing = 0;
    for (const auto& [id, in] : intents) {
      if (!in.played) continue;
      reward_sum += in.reward;
      ++reward_count;
      omega_tick += in.omega;
      ++playing;
    }
    if (playing > 0 && game->tick() > 0) {
      omega_sum += omega_tick / playing;
      ++omega_ticks;
    }
    writeTrace(playing > 0 ? omega_tick / playing : 0.0);
  }

  void writeTrace(double omega) {
    if (!trace) return;
    std::ostringstream line;
    line << "{\"episode\":" << episode << ",\"tick\":" << game->tick() << ",\"task_epoch\":" << task_epoch
         << ",\"omega\":" << omega << ",\"agents\":[";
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
  }

  void recordEpochGroups() {
    if (epoch_groups_known || epoch_index < 0) return;
    epoch_groups_known = true;
    std::map<std::uint32_t, std::vector<std::uint32_t>> members;
    for (const auto& [id, in] : intents)
      if (roles.at(id) == Role::kPursuer && in.group >= 0) members[static_cast<std::uint32_t>(in.group)].push_back(id);
    auto& e = run.epochs[static_cast<std::size_t>(epoch_index)];
    e.groups.clear();
    for (auto& [evader, ids] : members) e.groups.push_back({evader, ids});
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
    if (!over && (!last_report.captured.empty() || expired)) beginEpoch(now);
    if (over) stage = Stage::kEpisodeOver;
    publishState(now);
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
    for (std::uint32_t id : expected())
      if (!intents.count(id)) return;
    advance(now);
  }

  void onIntent(const dds::MoveIntentMsg& m, Clock::time_point now) {
    auto role = roles.find(m.agent_id);
    if (role == roles.end()) return reject("intent for unknown agent " + std::to_string(m.agent_id) + " refused");
    if (stage != Stage::kRunning && stage != Stage::kEpisodeOver) return;
    if (m.episode != episode || m.tick != game->tick()) {
      if (m.episode > episode || (m.episode == episode && m.tick > game->tick()))
        reject("intent from agent " + std::to_string(m.agent_id) + " for a future tick refused");
      else if (m.episode < episode || m.tick + 1 < game->tick())  // the last tick's may cross the new state
        reject("intent from agent " + std::to_string(m.agent_id) + " for past tick " + std::to_string(m.tick) +
               " refused (now " + std::to_string(game->tick()) + ")");
      return;
    }
    const int k = game->indexOf(m.agent_id);
    if (k < 0 || !game->agents()[static_cast<std::size_t>(k)].active)
      return reject("intent from agent " + std::to_string(m.agent_id) + " refused: it is not on the grid");
    if (m.action > static_cast<std::uint8_t>(world::Action::kWest))
      return reject("intent from agent " + std::to_string(m.agent_id) + " refused: action " +
                    std::to_string(m.action) + " is not a move");
    if (m.played && !(m.omega >= 0.1 && m.omega <= 1.0))
      return reject("intent from agent " + std::to_string(m.agent_id) + " refused: omega outside [0.1, 1]");
    if (role->second == Role::kEvader && (m.played || m.group != -1))
      return reject("intent from evader " + std::to_string(m.agent_id) + " refused: it reports a pursuer role");
    auto [it, fresh] = intents.emplace(m.agent_id, m);
    if (!fresh) {
      if (it->second.action != m.action) reject("a second, different intent from agent " + std::to_string(m.agent_id) + " refused");
      return;
    }
    maybeAdvance(now);
  }

  void onCommit(const dds::RoleCommitMsg& m, Clock::time_point now) {
    if (epoch_index < 0 || m.epoch != task_epoch) return;
    if (!roles.count(m.agent_id) || roles.at(m.agent_id) != Role::kPursuer)
      return reject("commit from unknown pursuer " + std::to_string(m.agent_id) + " ignored");
    auto& e = run.epochs[static_cast<std::size_t>(epoch_index)];
    e.rounds = std::max(e.rounds, m.round + 1);
    e.tsd = m.tsd;
    e.agreement_us = static_cast<std::uint64_t>(
        std::chrono::duration_cast<std::chrono::microseconds>(now - epoch_began).count());
  }

  // Logs `what` once per agent and kind (`kind` tells the kinds apart), as an error.
  void reportOnce(std::uint32_t id, std::uint64_t kind, const std::string& what) {
    if (reported.insert({id, kind}).second) spdlog::error("world: {}", what);
  }

  void onStatus(const dds::AgentStatusMsg& m, Clock::time_point now) {
    if (m.agent_id == dds::kClaimKey) return;  // an agent still claiming an id (`--id auto`)
    auto role = roles.find(m.agent_id);
    if (role == roles.end()) return reject("heartbeat from unknown agent " + std::to_string(m.agent_id) + " ignored");
    if (!dds::knownStage(static_cast<std::uint8_t>(m.stage)))
      return reject("heartbeat from agent " + std::to_string(m.agent_id) + " with unknown stage " +
                    std::to_string(static_cast<int>(m.stage)) + " refused");
    const std::string who = (role->second == Role::kPursuer ? "pursuer " : "evader ") + std::to_string(m.agent_id);
    if (m.nonce == 0 && options.use_leases) return reject("heartbeat from " + who + " without a nonce refused");
    Presence& p = presence[m.agent_id];
    if (p.nonce != 0 && p.nonce != m.nonce && now - p.seen < options.lease && m.stage != dds::AgentStage::kClaiming) {
      duplicate_until[m.agent_id] = now + options.lease;
      // Pursuers settle it themselves (the higher nonce stops); evaders do not read heartbeats, so a run
      // in which two of them played one id is reported as failed.
      if (role->second == Role::kEvader && stage != Stage::kWaitingForAgents) duplicated_evaders.insert(m.agent_id);
      reportOnce(m.agent_id, m.nonce ^ p.nonce,
                 "two processes play " + who + " (nonces " + std::to_string(p.nonce) + " and " + std::to_string(m.nonce) +
                     "): agent ids must be unique; " +
                     (role->second == Role::kPursuer ? "the one with the higher nonce stops"
                                                     : "this run's results are not to be trusted"));
    }
    p.nonce = m.nonce;
    p.stage = m.stage;
    p.scenario_digest = m.scenario_digest;
    p.heard = m.heard;
    p.seen = now;
    if (m.stage == dds::AgentStage::kRefused)
      return reportOnce(m.agent_id, 1, who + " refused to join: its scenario or flags differ from the world's (its log says how)");
    if (m.stage != dds::AgentStage::kJoined) return;
    if (m.scenario_digest != scenario_digest)
      return reportOnce(m.agent_id, 2, who + " plays a different scenario (digest " + std::to_string(m.scenario_digest) +
                                           ", the world's " + std::to_string(scenario_digest) + "): not counted");
    if (m.seed != options.seed)
      reportOnce(m.agent_id, 3, who + " plays with seed " + std::to_string(m.seed) + ", not the run's " +
                                    std::to_string(options.seed) + " (told so with --seed): this run will not "
                                    "reproduce `pursuit sim --seed " + std::to_string(options.seed) + "`");
    last_seen[m.agent_id] = now;
    if (lost.erase(m.agent_id)) spdlog::warn("world: agent {} is back", m.agent_id);
    if (stage == Stage::kWaitingForAgents && problems(now).empty()) {
      spdlog::info("world: all {} agents present, the pursuers hear each other", roles.size());
      beginEpisode(now);
    }
  }

  // Why the run cannot start yet: one line per agent that the world does not hear, that does not hear the
  // world, that refused or plays another scenario, that shares its id, and per pursuer that does not hear
  // every other pursuer. Empty when every view of the first epoch will be full.
  std::vector<std::string> problems(Clock::time_point now) const {
    std::vector<std::string> lines;
    std::vector<std::uint32_t> pursuers;
    for (const auto& [id, role] : roles)
      if (role == Role::kPursuer) pursuers.push_back(id);
    for (const auto& [id, role] : roles) {
      const std::string who = (role == Role::kPursuer ? "pursuer " : "evader ") + std::to_string(id);
      auto p = presence.find(id);
      if (p == presence.end()) {
        lines.push_back(who + ": the world hears nothing from it (not started, or it cannot reach the world)");
        continue;
      }
      if (now - p->second.seen > options.lease) {
        lines.push_back(who + ": not heard for " +
                        std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(now - p->second.seen).count()) +
                        " ms (it stopped, or lost its way to the world)");
        continue;
      }
      if (auto d = duplicate_until.find(id); d != duplicate_until.end() && now < d->second)
        lines.push_back(who + ": two processes play it");
      switch (p->second.stage) {
        case dds::AgentStage::kClaiming:
          lines.push_back(who + ": its heartbeat says it is still claiming an id");
          continue;
        case dds::AgentStage::kWaitingForWorld:
          lines.push_back(who + ": it does not receive the world's map (the world hears it, it does not hear the world)");
          continue;
        case dds::AgentStage::kRefused:
          lines.push_back(who + ": it refused to join (its scenario or flags differ from the world's)");
          continue;
        case dds::AgentStage::kJoined: break;
      }
      if (p->second.scenario_digest != scenario_digest) {
        lines.push_back(who + ": it plays a different scenario");
        continue;
      }
      if (role != Role::kPursuer) continue;
      std::string unheard;
      for (std::uint32_t other : pursuers)
        if (other != id && !std::binary_search(p->second.heard.begin(), p->second.heard.end(), other))
          unheard += (unheard.empty() ? "" : ", ") + std::to_string(other);
      if (!unheard.empty()) lines.push_back(who + " does not hear pursuer(s) " + unheard);
    }
    return lines;
  }

  // At the start-up deadline with problems left: the run is refused, and the agents are told so.
  void refuse(Clock::time_point now) {
    const auto lines = problems(now);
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
  dds::GridMapMsg map;
  map.width = static_cast<std::uint16_t>(s_->scenario.grid.width());
  map.height = static_cast<std::uint16_t>(s_->scenario.grid.height());
  map.cells = s_->scenario.grid.cells();
  map.scenario = s_->scenario.name.substr(0, 64);
  map.run_id = s_->options.run_id;
  map.seed = s_->options.seed;
  map.coalition = s_->options.coalition;
  map.scenario_text = world::scenarioText(s_->scenario);
  map.scenario_digest = s_->scenario_digest;
  s_->bus.publish(map);
  s_->startup_deadline = now + s_->options.startup;
  if (!s_->options.use_leases) s_->beginEpisode(now);
}

void WorldServer::handle(const dds::Message& message, Clock::time_point now) {
  if (auto* in = std::get_if<dds::MoveIntentMsg>(&message)) s_->onIntent(*in, now);
  else if (auto* c = std::get_if<dds::RoleCommitMsg>(&message)) s_->onCommit(*c, now);
  else if (auto* st = std::get_if<dds::AgentStatusMsg>(&message)) s_->onStatus(*st, now);
}

void WorldServer::tick(Clock::time_point now) {
  auto& s = *s_;
  if (s.stage == State::Stage::kWaitingForAgents) {
    if (now >= s.startup_deadline) s.refuse(now);
    return;
  }
  if (s.stage == State::Stage::kRefused) return;
  if (s.options.use_leases)
    for (const auto& [id, seen] : s.last_seen)
      if (now - seen > s.options.lease && s.lost.insert(id).second) spdlog::warn("world: agent {} lost (lease)", id);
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
std::uint64_t WorldServer::rejectedMessages() const { return s_->rejected; }
Clock::time_point WorldServer::nextDeadline() const {
  return s_->stage == State::Stage::kWaitingForAgents ? s_->startup_deadline : s_->deadline;
}

}  // namespace pursuit::runtime
