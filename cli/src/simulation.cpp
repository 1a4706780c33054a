#include "pursuit/cli/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <ostream>
#include <sstream>

#include "pursuit/agents/agents.hpp"
#include "pursuit/coordinator/tying_table.hpp"
#include "pursuit/world/geodesic.hpp"

namespace pursuit::cli {
namespace {

using world::Agent;
using world::Cell;
using world::Role;

constexpr int kPrecomputedCells = 16384;  // up to 128×128: every distance field at start, 512 MiB at most
constexpr std::uint64_t kSpawnStream = 0x5350415700000000ULL;  // seeds of the random-spawn draws

std::vector<Agent> spawnAgents(const world::Scenario& s, bool random, std::uint64_t seed, std::uint32_t episode) {
  std::vector<Agent> agents;
  for (const auto& p : s.pursuers) agents.push_back(Agent{p.id, Role::kPursuer, p.start, true});
  for (const auto& e : s.evaders) agents.push_back(Agent{e.id, Role::kEvader, e.start, true});
  std::sort(agents.begin(), agents.end(), [](const Agent& a, const Agent& b) { return a.id < b.id; });
  if (!random) return agents;
  world::Rng rng(world::deriveSeed(seed, kSpawnStream + episode));
  std::vector<int> free_cells;
  for (int i = 0; i < s.grid.cellCount(); ++i)
    if (!s.grid.isObstacle(s.grid.cellAt(i))) free_cells.push_back(i);
  for (Agent& a : agents) {  // distinct cells, drawn in ascending agent id
    const std::uint32_t k = rng.below(static_cast<std::uint32_t>(free_cells.size()));
    a.pos = s.grid.cellAt(free_cells[k]);
    free_cells[k] = free_cells.back();
    free_cells.pop_back();
  }
  return agents;
}

double evaderUtility(const world::Game& game, Cell c) {  // share of the four neighbours that are free
  int free = 0;
  for (Cell n : world::neighbours(c)) free += game.blocked(n) ? 0 : 1;
  return free / 4.0;
}

class Episode {
 public:
  Episode(const world::Scenario& s, const SimOptions& o, std::vector<agents::PursuerAgent>& pursuers,
          std::vector<agents::EvaderAgent>& evaders, coordinator::TyingTable& tying,
          world::GeodesicDistances& distances, RunResult& run, std::ostream* trace)
      : s_(s), o_(o), pursuers_(pursuers), evaders_(evaders), tying_(tying), distances_(distances), run_(run),
        trace_(trace), solver_(coordinator::makeCoalitionSolver(o.coalition == "agr" ? "agr" : s.coalition.solver)) {}

  EpisodeRecord play(std::uint32_t number) {
    world::Game game(s_.grid, spawnAgents(s_, o_.random_spawn, o_.seed, number));
    EpisodeRecord record;
    record.episode = number;
    for (const auto& e : s_.evaders) record.capture_times[e.id] = std::nullopt;
    for (auto& p : pursuers_) p.startEpisode(number);
    std::uint32_t epoch = 1, epoch_start = 0;
    formCoalition(game, number, epoch);
    writeTrace(game, number, epoch, 0.0);
    double omega_sum = 0, reward_sum = 0, utility_sum = 0;
    std::uint32_t omega_ticks = 0, reward_count = 0, utility_count = 0;
    std::vector<world::Action> actions(game.agents().size(), world::Action::kStay);
    while (game.tick() < s_.episodes.max_ticks && game.activeEvaders() > 0) {
      std::vector<std::uint32_t> evaders_before;
      for (std::size_t k = 0; k < game.agents().size(); ++k) {
        const Agent& a = game.agents()[k];
        actions[k] = a.role == Role::kPursuer ? pursuer(a.id).decide(game, distances_)
                                              : evader(a.id).decide(game, distances_);
        if (a.role == Role::kEvader && a.active) evaders_before.push_back(static_cast<std::uint32_t>(k));
      }
      const world::TickReport report = game.applyTick(actions);
      double omega_tick = 0;
      int playing = 0;
      for (auto& p : pursuers_) {
        if (p.evader() == agents::kNoGroup) continue;
        reward_sum += p.observe(game, report, distances_);
        ++reward_count;
        omega_tick += p.processingDegree();
        ++playing;
      }
      if (playing > 0) {
        omega_sum += omega_tick / playing;
        ++omega_ticks;
      }
      for (std::uint32_t k : evaders_before) {
        utility_sum += evaderUtility(game, game.agents()[k].pos);
        ++utility_count;
      }
      record.refused_moves += static_cast<std::uint32_t>(report.refused.size());
      for (std::uint32_t id : report.captured) {
        record.capture_times[id] = game.tick();
        ++record.captured;
        recordCapture(id);
      }
      const bool expired = game.tick() - epoch_start >= s_.episodes.life;
      if ((!report.captured.empty() || expired) && game.activeEvaders() > 0) {
        ++epoch;
        epoch_start = game.tick();
        formCoalition(game, number, epoch);
      }
      writeTrace(game, number, epoch, playing > 0 ? omega_tick / playing : 0.0);
    }
    for (auto& p : pursuers_) p.endRole();
    record.ticks = game.tick();
    record.mean_omega = omega_ticks ? omega_sum / omega_ticks : 0.0;
    record.mean_reward = reward_count ? reward_sum / reward_count : 0.0;
    record.mean_evader_utility = utility_count ? utility_sum / utility_count : 0.0;
    record.digest = game.digest();
    return record;
  }

 private:
  agents::PursuerAgent& pursuer(std::uint32_t id) {
    return *std::find_if(pursuers_.begin(), pursuers_.end(), [&](auto& p) { return p.id() == id; });
  }
  agents::EvaderAgent& evader(std::uint32_t id) {
    return *std::find_if(evaders_.begin(), evaders_.end(), [&](auto& e) { return e.id() == id; });
  }

  void recordCapture(std::uint32_t evader_id) {
    std::vector<std::uint32_t> group;
    for (auto& p : pursuers_)
      if (p.evader() == static_cast<std::int64_t>(evader_id)) {
        group = p.group();
        p.endRole();
      }
    if (!group.empty()) tying_.recordCapture(evader_id, group);  // eq. (3), on the group that captured
  }

  void formCoalition(const world::Game& game, std::uint32_t episode, std::uint32_t epoch) {
    coordinator::CoalitionProblem problem;
    problem.width = s_.grid.width();
    problem.height = s_.grid.height();
    problem.weights = {s_.coalition.weight_omega, s_.coalition.weight_dist, s_.coalition.weight_tying};
    for (auto& p : pursuers_) {
      const Agent& a = game.agents()[game.indexOf(p.id())];
      problem.pursuers.push_back({p.id(), a.pos, p.skills().tasks_achieved, p.skills().tasks_affected});
    }
    for (const auto& e : s_.evaders) {
      const Agent& a = game.agents()[game.indexOf(e.id)];
      if (a.active) problem.evaders.push_back({e.id, a.pos, e.required});
    }
    problem.tying = tying_.entries();
    const coordinator::Solution solution = solver_->solve(problem);
    for (auto& p : pursuers_) p.setRole(agents::kNoGroup, {});
    for (const auto& g : solution.coalition.groups)
      for (std::uint32_t id : g.pursuers) pursuer(id).setRole(g.evader, g.pursuers);
    run_.epochs.push_back(EpochRecord{episode, epoch, game.tick(), 1, solution.coalition.tsd, solution.coalition.groups});
  }

  void writeTrace(const world::Game& game, std::uint32_t episode, std::uint32_t epoch, double omega) {
    if (!trace_) return;
    std::ostringstream line;
    line << "{\"episode\":" << episode << ",\"tick\":" << game.tick() << ",\"task_epoch\":" << epoch
         << ",\"omega\":" << omega << ",\"agents\":[";
    bool first = true;
    for (const Agent& a : game.agents()) {
      if (!a.active) continue;
      std::int64_t group = a.role == Role::kPursuer ? pursuer(a.id).evader() : -1;
      line << (first ? "" : ",") << "[" << a.id << "," << static_cast<int>(a.role) << "," << a.pos.x << ","
           << a.pos.y << "," << group << "]";
      first = false;
    }
    line << "]}\n";
    *trace_ << line.str();
  }

  const world::Scenario& s_;
  const SimOptions& o_;
  std::vector<agents::PursuerAgent>& pursuers_;
  std::vector<agents::EvaderAgent>& evaders_;
  coordinator::TyingTable& tying_;
  world::GeodesicDistances& distances_;
  RunResult& run_;
  std::ostream* trace_;
  std::unique_ptr<coordinator::CoalitionSolver> solver_;
};

std::string hex16(std::uint64_t v) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(v));
  return buffer;
}

std::vector<double> captureTimes(const RunResult& run) {
  std::vector<double> times;
  for (const auto& e : run.episodes)
    for (const auto& [id, t] : e.capture_times) times.push_back(t ? *t : run.max_ticks);
  return times;
}

}  // namespace

struct Simulator::State {
  State(const world::Scenario& s, const SimOptions& o, std::ostream* trace)
      : scenario(s), options(o),
        run{s.name, o.seed, o.coalition, s.planner.kind, o.random_spawn ? "random" : "scenario", s.episodes.max_ticks, {}, {}},
        tying(s.coalition.tying_step, s.coalition.tying_first), distances(scenario.grid) {
    for (const auto& p : s.pursuers) pursuers.emplace_back(p.id, s.planner, o.seed);
    for (const auto& e : s.evaders) evaders.emplace_back(e.id, e.policy, o.seed);
    if (scenario.grid.cellCount() <= kPrecomputedCells) distances.precomputeAll();
    episode = std::make_unique<Episode>(scenario, options, pursuers, evaders, tying, distances, run, trace);
  }
  world::Scenario scenario;
  SimOptions options;
  RunResult run;
  std::vector<agents::PursuerAgent> pursuers;
  std::vector<agents::EvaderAgent> evaders;
  coordinator::TyingTable tying;
  world::GeodesicDistances distances;
  std::unique_ptr<Episode> episode;
};

Simulator::Simulator(const world::Scenario& scenario, const SimOptions& options, std::ostream* trace)
    : state_(std::make_unique<State>(scenario, options, trace)) {}
Simulator::~Simulator() = default;

const EpisodeRecord& Simulator::playEpisode() {
  const auto number = static_cast<std::uint32_t>(state_->run.episodes.size() + 1);
  state_->run.episodes.push_back(state_->episode->play(number));
  return state_->run.episodes.back();
}

const RunResult& Simulator::result() const { return state_->run; }

RunResult runSimulation(const world::Scenario& scenario, const SimOptions& options, std::ostream* trace) {
  Simulator simulator(scenario, options, trace);
  for (std::uint32_t e = 1; e <= options.episodes; ++e) simulator.playEpisode();
  return simulator.result();
}

Summary summarize(const RunResult& run) {
  Summary s;
  s.episodes = static_cast<std::uint32_t>(run.episodes.size());
  std::vector<double> times = captureTimes(run);
  if (times.empty()) return s;
  double captured = 0;
  for (const auto& e : run.episodes) {
    captured += e.captured;
    s.mean_omega += e.mean_omega / s.episodes;
    s.mean_reward += e.mean_reward / s.episodes;
    s.mean_evader_utility += e.mean_evader_utility / s.episodes;
  }
  s.capture_rate = captured / static_cast<double>(times.size());
  s.mean_capture_time = std::accumulate(times.begin(), times.end(), 0.0) / static_cast<double>(times.size());
  double var = 0;
  for (double t : times) var += (t - s.mean_capture_time) * (t - s.mean_capture_time);
  s.stddev_capture_time = times.size() > 1 ? std::sqrt(var / static_cast<double>(times.size() - 1)) : 0.0;
  std::sort(times.begin(), times.end());
  const std::size_t n = times.size();
  s.median_capture_time = n % 2 ? times[n / 2] : (times[n / 2 - 1] + times[n / 2]) / 2.0;
  return s;
}

nlohmann::json toJson(const RunResult& run) {
  using nlohmann::json;
  json episodes = json::array();
  for (const auto& e : run.episodes) {
    json times = json::object();
    for (const auto& [id, t] : e.capture_times) times[std::to_string(id)] = t ? json(*t) : json(nullptr);
    episodes.push_back({{"episode", e.episode}, {"ticks", e.ticks}, {"capture_times", times},
                        {"captured", e.captured}, {"mean_omega", e.mean_omega}, {"mean_reward", e.mean_reward},
                        {"mean_evader_utility", e.mean_evader_utility}, {"refused_moves", e.refused_moves},
                        {"digest", hex16(e.digest)}});
  }
  json epochs = json::array();
  for (const auto& ep : run.epochs) {
    json groups = json::array();
    for (const auto& g : ep.groups) groups.push_back({{"evader", g.evader}, {"pursuers", g.pursuers}});
    epochs.push_back({{"episode", ep.episode}, {"task_epoch", ep.task_epoch}, {"start_tick", ep.start_tick},
                      {"rounds", ep.rounds}, {"tsd", ep.tsd}, {"groups", groups}});
  }
  const Summary s = summarize(run);
  return {{"scenario", run.scenario}, {"seed", run.seed}, {"coalition", run.coalition}, {"planner", run.planner},
          {"spawn", run.spawn}, {"max_ticks", run.max_ticks}, {"episodes", episodes}, {"epochs", epochs},
          {"summary",
           {{"episodes", s.episodes}, {"mean_capture_time", s.mean_capture_time},
            {"median_capture_time", s.median_capture_time}, {"stddev_capture_time", s.stddev_capture_time},
            {"capture_rate", s.capture_rate}, {"mean_omega", s.mean_omega}, {"mean_reward", s.mean_reward},
            {"mean_evader_utility", s.mean_evader_utility}}}};
}

std::string formatTable1(const std::vector<RunResult>& runs) {
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line, "%-8s %8s %22s %8s %9s %10s %14s\n", "method", "episodes",
                "capture time mean±sd", "median", "captured", "mean Ω", "evader utility");
  out << line;
  for (const RunResult& r : runs) {
    const Summary s = summarize(r);
    char cell[64];
    std::snprintf(cell, sizeof cell, "%.1f ± %.1f", s.mean_capture_time, s.stddev_capture_time);
    std::snprintf(line, sizeof line, "%-8s %8u %22s %8.1f %8.1f%% %9.3f %13.2f%%\n", r.coalition.c_str(),
                  s.episodes, cell, s.median_capture_time, 100.0 * s.capture_rate, s.mean_omega,
                  100.0 * s.mean_evader_utility);
    out << line;
  }
  return out.str();
}

}  // namespace pursuit::cli
